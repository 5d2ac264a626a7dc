// Process faults through the launcher (issue 8, required behaviours 1-5 and 9): each test runs
// one scenario of config/faults/process_ci.yaml with `hyfcq faults run` — a real multi-process
// deployment (deploy/faults/*.yaml) in real time, recorded, with a SIGKILL or SIGSTOP/SIGCONT
// sent to a named process when the mission reaches a state — and checks the verdict the tool
// derived from vehicle_sim's ground truth and the status topics (see components/cli/faults.cpp):
// detection time, safe state until the fault cleared, completion after the restart.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <regex>
#include <string>

#include "support/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using hyfcq::testing::bin;
using hyfcq::testing::Child;

/// Runs one scenario; returns its JSON entry (a null node on failure, with a test failure).
YAML::Node run_scenario(const std::string& name) {
  EXPECT_TRUE(hyfcq::testing::enter_source_dir()) << "HYFCQ_SOURCE_DIR unset or missing";
  const fs::path out = fs::temp_directory_path() /
                       ("hyfcq_process_fault_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(out);
  Child run({bin("hyfcq"), "faults", "run", "config/faults/process_ci.yaml", "--only", name,
             "--out", out.string()});
  const int code = run.wait_exit(240000);
  std::cout << run.output << std::endl;
  EXPECT_NE(code, -1) << "hyfcq faults run did not finish in 240 s";
  const fs::path json = out / "process_ci.json";
  if (!fs::exists(json)) {
    ADD_FAILURE() << "no " << json << "\n" << run.output;
    return YAML::Node();
  }
  const YAML::Node root = YAML::LoadFile(json.string());
  const YAML::Node r = root["runs"][0];
  EXPECT_EQ(r["name"].as<std::string>(), name);
  EXPECT_TRUE(r["triggered"].as<bool>()) << "the fault was never sent";
  EXPECT_EQ(r["collisions"].as<int>(), 0);
  EXPECT_GT(r["rates_setpoints"].as<int>(), 100) << "vehicle_sim got no commands";
  EXPECT_EQ(r["unsafe_commands"].as<int>(), 0);
  EXPECT_EQ(r["crashes"].as<int>(), 0) << r["crash_detail"].as<std::string>();
  // Keep the log for a failing case; remove the (MB-sized) recordings.
  if (!::testing::Test::HasFailure()) fs::remove_all(out);
  return r;
}

double num(const YAML::Node& r, const char* key) {
  return r[key].IsNull() ? -1.0 : r[key].as<double>();
}
std::string str(const YAML::Node& r, const char* key) { return r[key].as<std::string>(); }

/// The planner killed: HOLD on liveliness loss within the 0.5 s lease (+ one FSM tick and the
/// status write, + slack for a loaded machine), safe until the restart, then the goal.
void expect_planner_loss_handled(const YAML::Node& r) {
  EXPECT_NE(str(r, "detected_by").find("HOLD: planner lost"), std::string::npos)
      << str(r, "detected_by");
  EXPECT_GE(num(r, "time_to_detect_s"), 0.0);
  EXPECT_LE(num(r, "time_to_detect_s"), 0.5 + 0.3);
  EXPECT_TRUE(r["safe"].as<bool>()) << str(r, "safe_detail");
  EXPECT_TRUE(r["survived"].as<bool>());
  EXPECT_TRUE(r["recovered"].as<bool>()) << "the mission must complete after the restart";
  EXPECT_GE(num(r, "time_to_recover_s"), 0.0);
}

TEST(ProcessFaults, PlannerKilledWhileCrawlingStopsThenCompletes) {
  const YAML::Node r = run_scenario("planner_kill_ground");
  ASSERT_TRUE(r.IsMap());
  expect_planner_loss_handled(r);
}

TEST(ProcessFaults, PlannerKilledInFlightHoversThenCompletes) {
  const YAML::Node r = run_scenario("planner_kill_air");
  ASSERT_TRUE(r.IsMap());
  expect_planner_loss_handled(r);
}

TEST(ProcessFaults, ModeManagerKilledTrackersGoSafeThenItRebuildsAndCompletes) {
  const YAML::Node r = run_scenario("mode_manager_kill_ground");
  ASSERT_TRUE(r.IsMap());
  // Detected by the trackers' stale-setpoint status (0.2 s + the 0.5 s status period) or the
  // bridge's watchdog, whichever reports first.
  EXPECT_GE(num(r, "time_to_detect_s"), 0.0);
  EXPECT_LE(num(r, "time_to_detect_s"), 1.0) << str(r, "detected_by");
  EXPECT_TRUE(r["safe"].as<bool>()) << str(r, "safe_detail");
  EXPECT_TRUE(r["survived"].as<bool>());
  EXPECT_TRUE(r["recovered"].as<bool>()) << "the restarted mode manager must finish the mission";
}

TEST(ProcessFaults, FrozenTrackerTripsTheBridgeWatchdogThenResumes) {
  const YAML::Node r = run_scenario("ground_tracker_freeze");
  ASSERT_TRUE(r.IsMap());
  EXPECT_EQ(str(r, "detected_by"), "bridge watchdog trip");
  EXPECT_GE(num(r, "time_to_detect_s"), 0.0);
  EXPECT_LE(num(r, "time_to_detect_s"), 0.1 + 0.3);  // command_timeout_s + bridge_status period
  EXPECT_TRUE(r["safe"].as<bool>()) << str(r, "safe_detail");
  EXPECT_TRUE(r["survived"].as<bool>());
  EXPECT_TRUE(r["recovered"].as<bool>());
}

TEST(ProcessFaults, BridgeKilledInFlightTheSimFailsafeHoversThenItContinues) {
  const YAML::Node r = run_scenario("bridge_kill_air");
  ASSERT_TRUE(r.IsMap());
  EXPECT_GE(num(r, "time_to_detect_s"), 0.0);
  EXPECT_LE(num(r, "time_to_detect_s"), 1.0) << str(r, "detected_by");
  EXPECT_TRUE(r["safe"].as<bool>()) << str(r, "safe_detail");  // hovering, from ground truth
  EXPECT_TRUE(r["survived"].as<bool>());
  EXPECT_TRUE(r["recovered"].as<bool>()) << "the restarted bridge must re-handshake";
}

TEST(ProcessFaults, MapperKilledThePlannerKeepsItsMapAndTheNewMapFlows) {
  const YAML::Node r = run_scenario("mapper_kill_crawling");
  ASSERT_TRUE(r.IsMap());
  EXPECT_TRUE(r["survived"].as<bool>());
  EXPECT_TRUE(r["recovered"].as<bool>());
  EXPECT_GE(r["maps_after_clear"].as<int>(), 1) << "the restarted mapper published no map";
}

TEST(ProcessFaults, RecorderKilledTheFileIsRecoverableUpToTheKill) {
  const YAML::Node r = run_scenario("recorder_kill");
  ASSERT_TRUE(r.IsMap());
  EXPECT_TRUE(r["recorder_killed"].as<bool>());
  EXPECT_EQ(r["bag_recover_exit"].as<int>(), 0) << str(r, "bag_info");
  const std::string info = str(r, "bag_info");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(info, m, std::regex(R"(messages:\s+(\d+))"))) << info;
  EXPECT_GT(std::stol(m[1]), 1000);
  ASSERT_TRUE(std::regex_search(info, m, std::regex(R"(end:\s+(\d+) ns)"))) << info;
  // Chunks are flushed at least every second: the repaired file holds the run up to the kill,
  // less at most the last chunk interval (+ slack for a loaded machine).
  const double end_before_kill_s =
      static_cast<double>(r["fault_epoch_ns"].as<int64_t>() - std::stoll(m[1])) / 1e9;
  EXPECT_LE(end_before_kill_s, 1.0 + 0.5) << info;
  EXPECT_GE(end_before_kill_s, 0.0) << "messages after the kill?\n" << info;
  EXPECT_NE(info.find("rt/hyfcq/mission_status"), std::string::npos) << info;
  EXPECT_TRUE(r["recovered"].as<bool>()) << "the mission itself is not affected";
}

}  // namespace
