// Composed lockstep missions of the full stack (vehicle_sim + bridge + mapper + planner + mode
// manager + trackers), judged on vehicle_sim's ground truth by the mission monitor.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "hyfcq/runtime/container.hpp"

namespace hyfcq {
namespace {

namespace fs = std::filesystem;
namespace rt = hyfcq::runtime;

struct MissionResult {
  int exit_code{-1};
  YAML::Node metrics;
  std::string log;
};

/// Runs config/systems/sim.yaml with every scenario_file replaced by `scenario`.
MissionResult run_mission(const std::string& scenario, const std::string& name) {
  const char* src = std::getenv("HYFCQ_SOURCE_DIR");
  EXPECT_NE(src, nullptr);
  EXPECT_EQ(chdir(src), 0);  // parameter files use paths relative to the repository root
  rt::SystemConfig sys = rt::load_system_file("config/systems/sim.yaml");
  const fs::path out = fs::temp_directory_path() / ("hyfcq_mission_" + name + "_" + std::to_string(getpid()));
  fs::create_directories(out);
  for (auto& c : sys.components) {
    if (c.params && c.params["scenario_file"]) c.params["scenario_file"] = scenario;
    if (c.plugin == "mission_monitor") {
      c.params["out_dir"] = out.string();
      c.params["prefix"] = name;
      c.params["progress_period_s"] = 10.0;
    }
    c.log_level = "warn";
  }
  MissionResult r;
  {
    rt::Container container(sys);
    r.exit_code = container.run();
  }
  const fs::path json = out / (name + "_metrics.json");
  EXPECT_TRUE(fs::exists(json)) << json;
  if (fs::exists(json)) r.metrics = YAML::LoadFile(json.string());
  fs::remove_all(out);
  return r;
}

TEST(Mission, Scene1CrawlsAroundTheBlockFliesOverTheWallAndLands) {
  const MissionResult r = run_mission("config/scenarios/scene1_block_wall.yaml", "scene1");
  EXPECT_EQ(r.exit_code, 0);  // the goal sequencer ends the run when the goal is reached
  ASSERT_TRUE(r.metrics);
  EXPECT_TRUE(r.metrics["success"].as<bool>());
  EXPECT_EQ(r.metrics["final_state"].as<std::string>(), "GOAL_REACHED");
  EXPECT_EQ(r.metrics["collisions"].as<int>(), 0);
  EXPECT_GE(r.metrics["trajectories"].as<int>(), 2);  // the first plan, then a replan after take-off
  EXPECT_GE(r.metrics["transitions"].as<int>(), 10);  // ... TAKEOFF, HOVER, REPLAN, FLY, LAND, FLY_TO_CRAWL ...
  EXPECT_GT(r.metrics["samples"].as<int>(), 100);
  EXPECT_LT(r.metrics["E_ap"].as<double>(), 0.15);  // measured 0.069 m
  EXPECT_LT(r.metrics["E_mp"].as<double>(), 0.5);
  EXPECT_LT(r.metrics["time_s"].as<double>(), 120.0);
}

TEST(Mission, OpenFloorGoalIsReachedOnTheGround) {
  const MissionResult r = run_mission("config/scenarios/open_floor.yaml", "open_floor");
  EXPECT_EQ(r.exit_code, 0);
  ASSERT_TRUE(r.metrics);
  EXPECT_TRUE(r.metrics["success"].as<bool>());
  EXPECT_EQ(r.metrics["collisions"].as<int>(), 0);
  EXPECT_EQ(r.metrics["trajectories"].as<int>(), 1);  // no take-off: one ground plan
  EXPECT_LE(r.metrics["transitions"].as<int>(), 3);   // IDLE -> PLANNING -> CRAWL_TRACKING -> GOAL_REACHED
  EXPECT_LT(r.metrics["E_ap"].as<double>(), 0.15);
}

}  // namespace
}  // namespace hyfcq
