/// Plans every leg of the paper scenes in config/scenarios (loaded with hyfcq::load_scenario).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "hyfcq/common/scenario.hpp"
#include "hyfcq/hybrid_planner/hybrid_planner.hpp"
#include "planning_checks.hpp"

namespace hyfcq::hybrid_planner {
namespace {

using testing::expect_valid;
using testing::kInflationM;
using testing::kStartTimeNs;

std::string scenario_path(const std::string& file) {
  const char* root = std::getenv("HYFCQ_SOURCE_DIR");
  return std::string(root != nullptr ? root : ".") + "/config/scenarios/" + file;
}

/// Plans start -> goal 0 -> goal 1 ..., each leg from rest facing the leg's goal (leg 0: the
/// scenario's start yaw), as the mode manager would replan after each goal.
void plan_all_legs(const Scenario& scenario, double* air_length_m) {
  const ScenarioEnvironment env(scenario, kInflationM);
  const PlannerConfig config;
  const HybridPlanner planner(config);
  *air_length_m = 0.0;
  for (size_t leg = 0; leg < scenario.goals_m.size(); ++leg) {
    StartState start;
    start.position_m = leg == 0 ? scenario.start.position_m : scenario.goals_m[leg - 1];
    const Eigen::Vector3d goal = scenario.goals_m[leg];
    start.yaw_rad = leg == 0 ? scenario.start.yaw_rad
                             : std::atan2(goal.y() - start.position_m.y(), goal.x() - start.position_m.x());
    SCOPED_TRACE(scenario.name + " leg " + std::to_string(leg));
    const PlanResult r = planner.plan(start, goal, env, kStartTimeNs);
    expect_valid(r, env, config, start, goal);
    *air_length_m += r.metrics.air_length_m;
  }
}

TEST(PlanningScenarios, Scene1BlockAndWall) {
  const Scenario s = load_scenario(scenario_path("scene1_block_wall.yaml"));
  double air = 0.0;
  plan_all_legs(s, &air);
  EXPECT_GT(air, 0.5);  // the wall spans the map: flying is the only way
}

TEST(PlanningScenarios, Scene2Channels) {
  const Scenario s = load_scenario(scenario_path("scene2_channels.yaml"));
  double air = 0.0;
  plan_all_legs(s, &air);
  EXPECT_GT(air, 0.5);  // leg 1 crosses the dividing wall
}

}  // namespace
}  // namespace hyfcq::hybrid_planner
