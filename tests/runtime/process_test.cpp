// Multi-process tests: standalone executables, the launcher and QoS events across processes.
// CTest runs this inside a private network namespace.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "hyfcq/runtime/container.hpp"
#include "hyfcq/topics/topics.hpp"
#include "support/child_process.hpp"

namespace hyfcq::runtime {
namespace {

using hyfcq::testing::bin;
using hyfcq::testing::Child;

std::string write_file(const std::string& name, const std::string& text) {
  return hyfcq::testing::write_temp_file("hyfcq_process_test", name, text);
}

TEST(Processes, TwoStandaloneProcessesDiscoverEachOtherAndExchangeData) {
  const std::string params = write_file("listener.yaml", "expect: 20\n");
  Child listener({bin("hyfcq-listener"), "--params", params, "--duration", "60"});
  Child talker({bin("hyfcq-talker"), "--duration", "60"});
  const int code = listener.wait_exit(45000);
  ASSERT_NE(code, -1) << "listener did not receive 20 messages:\n" << listener.output;
  EXPECT_EQ(code, 0) << listener.output;
  EXPECT_NE(listener.output.find("received 20 messages"), std::string::npos) << listener.output;
}

TEST(Processes, RunComposesTwoPluginsThatTalk) {
  const std::string sys = write_file("sys.yaml", R"(
executor: isolated
duration_s: 60
components:
  - {plugin: talker, params: {rate_hz: 50}}
  - {plugin: listener, params: {expect: 25}}
)");
  Child run({bin("hyfcq"), "run", sys});
  const int status = run.wait_exit(45000);
  ASSERT_NE(status, -1) << run.output;
  EXPECT_EQ(status, 0) << run.output;
  EXPECT_NE(run.output.find("received 25 messages"), std::string::npos) << run.output;
}

TEST(Processes, RunRejectsMissingPluginAndBadParameter) {
  struct Case {
    const char* file;
    const char* yaml;
    std::vector<std::string> expected;  ///< in the output
  };
  const Case cases[] = {
      {"missing.yaml", "components: [{plugin: warp_drive}]\n", {"warp_drive"}},
      {"bad.yaml", "components: [{plugin: talker, params: {rate_hz: -3}}]\n", {"'rate_hz'", "is outside"}},
      {"unknown.yaml", "components: [{plugin: talker, params: {rate: 3}}]\n", {"unknown parameter 'rate'"}},
  };
  for (const Case& c : cases) {
    Child run({bin("hyfcq"), "run", write_file(c.file, c.yaml)});
    EXPECT_NE(run.wait_exit(20000), 0) << c.file;
    for (const std::string& e : c.expected) {
      EXPECT_NE(run.output.find(e), std::string::npos) << c.file << ": " << run.output;
    }
  }
}

TEST(Launcher, RestartsACrashingProcessUpToItsLimit) {
  const std::string deploy = write_file("crash.yaml", R"(
processes:
  - name: crasher
    component: crasher
    restart: on-failure
    restart_backoff_s: 0.1
    max_restarts: 2
    args: [--log-level, warn]
)");
  Child launch({bin("hyfcq"), "launch", deploy});
  const int status = launch.wait_exit(60000);
  ASSERT_NE(status, -1) << launch.output;
  EXPECT_EQ(status, 1) << launch.output;  // the crasher never succeeds
  const std::regex started("started crasher \\(pid");
  const auto begin = std::sregex_iterator(launch.output.begin(), launch.output.end(), started);
  EXPECT_EQ(std::distance(begin, std::sregex_iterator()), 3) << launch.output;  // 1 + 2 restarts
  EXPECT_NE(launch.output.find("reached its restart limit"), std::string::npos) << launch.output;
  EXPECT_NE(launch.output.find("[crasher]"), std::string::npos) << "log prefix missing:\n" << launch.output;
}

TEST(Launcher, SigtermStopsEveryProcessWithoutOrphans) {
  const std::string deploy = write_file("pair.yaml", R"(
stop_timeout_s: 5
processes:
  - {name: listener, component: listener}
  - {name: talker, component: talker, start_delay_s: 0.2}
)");
  Child launch({bin("hyfcq"), "launch", deploy});
  ASSERT_TRUE(launch.wait_output("started talker", 20000)) << launch.output;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::vector<pid_t> pids;
  const std::regex pid_re("started \\w+ \\(pid (\\d+)\\)");
  for (auto it = std::sregex_iterator(launch.output.begin(), launch.output.end(), pid_re);
       it != std::sregex_iterator(); ++it) {
    pids.push_back(std::stoi((*it)[1]));
  }
  ASSERT_EQ(pids.size(), 2u) << launch.output;
  for (pid_t p : pids) EXPECT_EQ(kill(p, 0), 0);
  kill(launch.pid, SIGTERM);
  const int status = launch.wait_exit(20000);
  ASSERT_NE(status, -1) << launch.output;
  EXPECT_EQ(status, 0) << launch.output;
  for (pid_t p : pids) {
    errno = 0;
    EXPECT_EQ(kill(p, 0), -1) << "process " << p << " survived the launcher";
    EXPECT_EQ(errno, ESRCH);
  }
}

std::atomic<int> g_alive_events{0};
std::atomic<int> g_lost_events{0};
std::atomic<int64_t> g_lost_at_ns{0};

class Watcher final : public Component {
 public:
  explicit Watcher(Node& node)
      : sub_(node.create_subscription(topics::kPlannerStatus, [](const hyfcq_msgs::msg::PlannerStatus&) {},
                                      SubscriptionOptions{{}, 0, [](bool alive) {
                                                            if (alive) {
                                                              ++g_alive_events;
                                                            } else {
                                                              g_lost_at_ns = steady_now_ns();
                                                              ++g_lost_events;
                                                            }
                                                          }})) {}

 private:
  SubscriptionPtr<hyfcq_msgs::msg::PlannerStatus> sub_;
};
HYFCQ_REGISTER_COMPONENT(Watcher, "test_process_watcher")

TEST(QosEvents, KillingAWriterProcessLosesLivelinessWithinTheLease) {
  SystemConfig sys = parse_system(YAML::Load("components: [{plugin: test_process_watcher}]\n"), "test", ".");
  Container watcher(sys);
  std::thread spin([&] { watcher.run(); });
  Child beat({bin("hyfcq-heartbeat")});
  for (int i = 0; i < 3000 && g_alive_events.load() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GE(g_alive_events.load(), 1) << beat.output;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const int64_t killed_at = steady_now_ns();
  kill(beat.pid, SIGKILL);
  for (int i = 0; i < 500 && g_lost_events.load() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  watcher.stop();
  spin.join();
  ASSERT_GE(g_lost_events.load(), 1) << "liveliness never reported lost";
  const double detect_s = (g_lost_at_ns.load() - killed_at) / 1e9;
  std::cout << "liveliness lost " << detect_s << " s after SIGKILL (lease 0.5 s)\n";
  EXPECT_LT(detect_s, 2.0);  // lease 0.5 s; generous bound for a loaded 2-core machine
}

}  // namespace
}  // namespace hyfcq::runtime
