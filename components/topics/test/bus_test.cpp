// Bus-level tests of the runtime (run inside a private network namespace by CTest).
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "hyfcq/runtime/container.hpp"
#include "hyfcq/topics/topics.hpp"
#include "support/bus_component.hpp"

namespace hyfcq::runtime {
namespace {

namespace m = hyfcq_msgs::msg;

// ---- test components, registered in this executable

struct Received {
  std::mutex mutex;
  std::vector<std::pair<int64_t, uint64_t>> samples;  // (receive time, seq)
  std::atomic<int> count{0};
  std::atomic<int> liveliness_lost{0};
  std::atomic<int> liveliness_gained{0};
  std::atomic<uint64_t> deadline_missed{0};
  void clear() {
    std::lock_guard<std::mutex> lock(mutex);
    samples.clear();
    count = 0;
  }
};
Received g_received;

const ComponentRegistrar kPingRecorder = testing::register_listener(
    "test_ping_recorder", topics::kPing,
    [](Node& node, const m::Ping& p) {
      std::lock_guard<std::mutex> lock(g_received.mutex);
      g_received.samples.emplace_back(node.now_ns(), p.seq());
      ++g_received.count;
    },
    SubscriptionOptions{
        [](uint64_t total) { g_received.deadline_missed = total; }, 50 * kNsPerMs, {}});

const ComponentRegistrar kLivelinessWatcher = testing::register_listener(
    "test_liveliness_watcher", topics::kPlannerStatus, [](Node&, const m::PlannerStatus&) {},
    SubscriptionOptions{{}, 0, [](bool alive) {
                          if (alive) {
                            ++g_received.liveliness_gained;
                          } else {
                            ++g_received.liveliness_lost;
                          }
                        }});

SystemConfig system_of(const std::string& yaml) {
  return parse_system(YAML::Load(yaml), "bus_test", ".");
}

bool wait_for(const std::function<bool()>& condition, int timeout_ms = 10000) {
  for (int waited = 0; waited < timeout_ms; waited += 10) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

// ---- tests

TEST(Bus, ComposedPluginsTalkInProcess) {
  g_received.clear();
  Container c(system_of(R"(
executor: isolated
components:
  - {plugin: talker, params: {rate_hz: 200, count: 50}}
  - {plugin: test_ping_recorder}
)"));
  std::thread runner([&] { c.run(); });
  EXPECT_TRUE(wait_for([] { return g_received.count.load() >= 50; }));
  c.stop();
  runner.join();
  std::lock_guard<std::mutex> lock(g_received.mutex);
  ASSERT_EQ(g_received.samples.size(), 50u);
  for (size_t i = 0; i < g_received.samples.size(); ++i) {
    EXPECT_EQ(g_received.samples[i].second, i);  // in order, none lost, none duplicated
  }
}

TEST(Bus, TwoParticipantsDiscoverEachOtherAndExchangeOverDds) {
  g_received.clear();
  Container rx(system_of("executor: isolated\nname: rx\ncomponents: [{plugin: test_ping_recorder}]\n"));
  Container tx(system_of(
      "executor: isolated\nname: tx\ncomponents: [{plugin: talker, params: {rate_hz: 100}}]\n"));
  std::thread t1([&] { rx.run(); }), t2([&] { tx.run(); });
  EXPECT_TRUE(wait_for([] { return g_received.count.load() >= 20; }, 20000))
      << "received " << g_received.count.load();
  tx.stop();
  rx.stop();
  t1.join();
  t2.join();
  // Sequence numbers increase strictly: nothing arrived twice (local + DDS).
  std::lock_guard<std::mutex> lock(g_received.mutex);
  for (size_t i = 1; i < g_received.samples.size(); ++i) {
    EXPECT_GT(g_received.samples[i].second, g_received.samples[i - 1].second);
  }
}

/// Runs the talker (given `talker_params`) and the ping recorder in a lockstep container for
/// `duration_s` (as YAML), with the top-level keys `extra` (e.g. faults); returns the end time.
int64_t run_talker_lockstep_ns(const std::string& duration_s, const std::string& talker_params,
                               const std::string& extra = "") {
  Container c(system_of("executor: lockstep\nduration_s: " + duration_s + "\n" + extra +
                        "\ncomponents:\n  - {plugin: talker, params: " + talker_params +
                        "}\n  - {plugin: test_ping_recorder}\n"));
  c.run();
  return c.lockstep()->now_ns();
}

std::vector<std::pair<int64_t, uint64_t>> lockstep_run(const std::string& faults) {
  g_received.clear();
  EXPECT_EQ(run_talker_lockstep_ns("2.0", "{rate_hz: 100}", faults), 2 * kNsPerS);
  std::lock_guard<std::mutex> lock(g_received.mutex);
  return g_received.samples;
}

TEST(Bus, LockstepRunsAreIdentical) {
  const auto a = lockstep_run("");
  const auto b = lockstep_run("");
  ASSERT_EQ(a.size(), 200u);  // timer at 10, 20, ... 2000 ms (run_until includes its end time)
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.front().first, 10 * kNsPerMs);  // delivered at the publish instant
}

TEST(Bus, LockstepFaultsAreSeededAndReproducible) {
  const std::string faults =
      "faults: [{topic: ping, drop: 0.3, delay_ms: 5, jitter_ms: 3, duplicate: 0.1, seed: 9}]";
  const auto a = lockstep_run(faults);
  const auto b = lockstep_run(faults);
  EXPECT_EQ(a, b);
  EXPECT_LT(a.size(), 200u * 0.95);  // ~30 % dropped (+10 % duplicated)
  EXPECT_GT(a.size(), 200u * 0.5);
  for (const auto& [t, seq] : a) {
    const int64_t sent = static_cast<int64_t>(seq + 1) * 10 * kNsPerMs;
    EXPECT_GE(t - sent, 2 * kNsPerMs);  // delay 5 +- 3 ms
    EXPECT_LE(t - sent, 8 * kNsPerMs);
  }
}

TEST(Bus, DeadlineMissedFiresWhenThePublisherStops) {
  g_received.clear();
  g_received.deadline_missed = 0;
  run_talker_lockstep_ns("1.0", "{rate_hz: 100, count: 20}");
  EXPECT_EQ(g_received.count.load(), 20);
  // Talker stops at 200 ms; deadline 50 ms checked every 50 ms until 1 s.
  EXPECT_GE(g_received.deadline_missed.load(), 12u);
  EXPECT_LE(g_received.deadline_missed.load(), 17u);
}

TEST(Bus, CorruptedPayloadsAreRejectedOrDeliveredButNeverCrash) {
  g_received.clear();
  run_talker_lockstep_ns("2.0", "{rate_hz: 100, payload_bytes: 64}",
                         "faults: [{topic: ping, corrupt: 1.0, seed: 3}]");
  EXPECT_LE(g_received.count.load(), 200);
}

TEST(Bus, LivelinessLostWhenTheWriterGoesAway) {
  g_received.liveliness_lost = 0;
  g_received.liveliness_gained = 0;
  Container watcher(system_of(
      "executor: isolated\nname: watcher\ncomponents: [{plugin: test_liveliness_watcher}]\n"));
  std::thread tw([&] { watcher.run(); });
  {
    auto beat = std::make_unique<Container>(
        system_of("executor: isolated\nname: beat\ncomponents: [{plugin: heartbeat}]\n"));
    std::thread tb([&] { beat->run(); });
    EXPECT_TRUE(wait_for([] { return g_received.liveliness_gained.load() >= 1; }, 20000));
    beat->stop();
    tb.join();
    // Freeze the writer without deleting it: a stopped executor stops publishing but the
    // participant keeps asserting AUTOMATIC liveliness, so destroy it to lose liveliness.
    beat.reset();
  }
  EXPECT_TRUE(wait_for([] { return g_received.liveliness_lost.load() >= 1; }, 5000));
  watcher.stop();
  tw.join();
}

}  // namespace
}  // namespace hyfcq::runtime
