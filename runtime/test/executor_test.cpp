#include "hyfcq/runtime/executor.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

namespace hyfcq::runtime {
namespace {

TEST(LockstepExecutor, TimersFireAtExactSimTimesInCreationOrder) {
  LockstepExecutor ex;
  auto a = std::make_shared<CallbackGroup>("a");
  auto b = std::make_shared<CallbackGroup>("b");
  std::vector<std::pair<int64_t, char>> log;
  auto ta = ex.add_timer(a, 10 * kNsPerMs, [&] { log.emplace_back(ex.now_ns(), 'a'); });
  auto tb = ex.add_timer(b, 20 * kNsPerMs, [&] { log.emplace_back(ex.now_ns(), 'b'); });
  EXPECT_TRUE(ex.run_until(40 * kNsPerMs));
  const std::vector<std::pair<int64_t, char>> expected = {
      {10 * kNsPerMs, 'a'}, {20 * kNsPerMs, 'a'}, {20 * kNsPerMs, 'b'},
      {30 * kNsPerMs, 'a'}, {40 * kNsPerMs, 'a'}, {40 * kNsPerMs, 'b'}};
  EXPECT_EQ(log, expected);
  EXPECT_EQ(ex.now_ns(), 40 * kNsPerMs);
}

TEST(LockstepExecutor, PostedWorkRunsBeforeTimeAdvancesAndPostAfterUsesSimTime) {
  LockstepExecutor ex;
  auto g = std::make_shared<CallbackGroup>("g");
  std::vector<std::string> log;
  auto t = ex.add_timer(g, 100 * kNsPerMs, [&] {
    log.push_back("timer@" + std::to_string(ex.now_ns() / kNsPerMs));
    ex.post(g, [&] { log.push_back("posted@" + std::to_string(ex.now_ns() / kNsPerMs)); });
    ex.post_after(g, 30 * kNsPerMs,
                  [&] { log.push_back("later@" + std::to_string(ex.now_ns() / kNsPerMs)); });
  });
  ex.run_until(150 * kNsPerMs);
  EXPECT_EQ(log, (std::vector<std::string>{"timer@100", "posted@100", "later@130"}));
}

TEST(LockstepExecutor, CancelledTimerStopsAndFrozenGroupDrops) {
  LockstepExecutor ex;
  auto g = std::make_shared<CallbackGroup>("g");
  int fired = 0;
  TimerHandle t = ex.add_timer(g, kNsPerMs, [&] { ++fired; });
  ex.run_until(5 * kNsPerMs);
  EXPECT_EQ(fired, 5);
  g->set_frozen(true);
  ex.run_until(10 * kNsPerMs);
  EXPECT_EQ(fired, 5);
  EXPECT_EQ(g->dropped_while_frozen(), 5u);
  g->set_frozen(false);
  t.cancel();
  ex.run_until(20 * kNsPerMs);
  EXPECT_EQ(fired, 5);
}

TEST(LockstepExecutor, StopEndsRunUntil) {
  LockstepExecutor ex;
  auto g = std::make_shared<CallbackGroup>("g");
  auto t = ex.add_timer(g, kNsPerMs, [&] {
    if (ex.now_ns() >= 3 * kNsPerMs) ex.stop();
  });
  EXPECT_FALSE(ex.run_until(kNsPerS));
  EXPECT_EQ(ex.now_ns(), 3 * kNsPerMs);
}

TEST(ThreadedExecutor, CallbacksOfOneGroupNeverOverlap) {
  for (auto mode : {ThreadedExecutor::Mode::kIsolated, ThreadedExecutor::Mode::kSingle}) {
    ThreadedExecutor ex(mode);
    auto g = std::make_shared<CallbackGroup>("g");
    auto other = std::make_shared<CallbackGroup>("other");
    ex.add_group(g);
    ex.add_group(other);
    std::atomic<int> inside{0}, max_inside{0}, done{0};
    auto work = [&] {
      const int now = ++inside;
      int prev = max_inside.load();
      while (now > prev && !max_inside.compare_exchange_weak(prev, now)) {
      }
      std::this_thread::sleep_for(std::chrono::microseconds(50));
      --inside;
      ++done;
    };
    std::vector<std::thread> posters;
    for (int i = 0; i < 4; ++i) {
      posters.emplace_back([&] {
        for (int k = 0; k < 50; ++k) ex.post(g, work);
      });
    }
    for (auto& p : posters) p.join();
    std::atomic<int> other_done{0};
    ex.post(other, [&] { ++other_done; });
    for (int i = 0; i < 1000 && (done.load() < 200 || other_done.load() < 1); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    EXPECT_EQ(done.load(), 200);
    EXPECT_EQ(other_done.load(), 1);
    EXPECT_EQ(max_inside.load(), 1);
  }
}

TEST(ThreadedExecutor, PeriodicTimerFiresRepeatedly) {
  ThreadedExecutor ex(ThreadedExecutor::Mode::kIsolated);
  auto g = std::make_shared<CallbackGroup>("g");
  ex.add_group(g);
  std::atomic<int> fired{0};
  auto t = ex.add_timer(g, 5 * kNsPerMs, [&] { ++fired; });
  for (int i = 0; i < 400 && fired.load() < 5; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_GE(fired.load(), 5);
  t.cancel();
  const int after_cancel = fired.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_LE(fired.load(), after_cancel + 1);  // at most one already dequeued
}

}  // namespace
}  // namespace hyfcq::runtime
