// ChildProcess: exec, environment, output lines, exit codes, signals, timeouts, RAII kill.
#include "hyfcq/runtime/child_process.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>

namespace hyfcq::runtime {
namespace {

/// True when `pid` is gone or a zombie (killed, not reaped by whoever adopted it).
bool dead(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;
  const size_t paren = line.rfind(')');
  return paren != std::string::npos && line.size() > paren + 2 && line[paren + 2] == 'Z';
}

SpawnOptions piped() {
  SpawnOptions o;
  o.output = SpawnOptions::Output::kPipe;
  return o;
}

/// All output lines of a child that has been waited for.
std::vector<std::string> all_lines(ChildProcess& child) {
  std::vector<std::string> lines = child.read_lines();
  for (auto& l : child.read_lines(true)) lines.push_back(l);
  return lines;
}

TEST(ChildProcess, RunsArgvWithEnvironmentAndCapturesLines) {
  SpawnOptions o = piped();
  o.env = {{"HYFCQ_CHILD_TEST", "value 1"}};
  ChildProcess child =
      ChildProcess::spawn({"/bin/sh", "-c", "echo \"$HYFCQ_CHILD_TEST\"; echo err >&2; printf tail; exit 3"}, o);
  EXPECT_GT(child.pid(), 0);
  ASSERT_TRUE(child.wait(-1));
  EXPECT_FALSE(child.running());
  EXPECT_EQ(child.exit_code(), 3);
  EXPECT_EQ(describe_wait_status(child.status()), "exited with code 3");
  EXPECT_EQ(all_lines(child), (std::vector<std::string>{"value 1", "err", "tail"}));
  EXPECT_EQ(child.output_fd(), -1);  // closed at the end of the output
}

TEST(ChildProcess, ExecFailureIsExitCode127WithAMessage) {
  ChildProcess child = ChildProcess::spawn({"/nonexistent/hyfcq-nothing"}, piped());
  ASSERT_TRUE(child.wait(-1));
  EXPECT_EQ(child.exit_code(), 127);
  const auto lines = all_lines(child);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("cannot exec /nonexistent/hyfcq-nothing"), std::string::npos) << lines[0];
  EXPECT_THROW(ChildProcess::spawn({}), std::runtime_error);
}

TEST(ChildProcess, SignalWaitTimeoutAndFinish) {
  ChildProcess child = ChildProcess::spawn({"/bin/sleep", "30"});
  EXPECT_FALSE(child.poll());
  EXPECT_FALSE(child.wait(0.1));  // still sleeping
  EXPECT_TRUE(child.running());
  child.signal(SIGTERM);
  ASSERT_TRUE(child.wait(-1));
  EXPECT_EQ(child.exit_code(), 128 + SIGTERM);

  ChildProcess stuck = ChildProcess::spawn({"/bin/sleep", "30"});
  stuck.finish(0.05);  // does not end by itself: SIGKILL
  EXPECT_TRUE(stuck.exited());
  EXPECT_EQ(stuck.exit_code(), 128 + SIGKILL);
}

TEST(ChildProcess, ProcessGroupSignalsReachGrandchildren) {
  SpawnOptions o = piped();
  o.own_process_group = true;
  // The shell starts a grandchild, prints its pid and waits for it.
  ChildProcess child = ChildProcess::spawn({"/bin/sh", "-c", "sleep 30 & echo $!; wait"}, o);
  std::vector<std::string> lines;
  while (lines.empty() && !child.poll()) lines = child.read_lines();
  ASSERT_EQ(lines.size(), 1u);
  const pid_t grandchild = std::stoi(lines[0]);
  child.signal_group(SIGKILL);
  ASSERT_TRUE(child.wait(-1));
  // The grandchild got the signal too: dead within a few seconds.
  bool gone = dead(grandchild);
  for (int i = 0; i < 500 && !gone; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    gone = dead(grandchild);
  }
  EXPECT_TRUE(gone);
}

TEST(ChildProcess, DestructorKillsARunningChild) {
  pid_t pid = -1;
  {
    ChildProcess child = ChildProcess::spawn({"/bin/sleep", "30"});
    pid = child.pid();
    ChildProcess moved = std::move(child);  // ownership moves; the first one is empty
    EXPECT_EQ(child.pid(), -1);
    EXPECT_EQ(moved.pid(), pid);
  }
  EXPECT_TRUE(dead(pid));  // killed and reaped
}

}  // namespace
}  // namespace hyfcq::runtime
