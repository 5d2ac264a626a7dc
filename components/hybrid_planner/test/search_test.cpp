#include "hyfcq/hybrid_planner/kinodynamic_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hyfcq/common/angles.hpp"
#include "planning_scenes.hpp"

namespace hyfcq::hybrid_planner {
namespace {

AnalyticEnvironmentConfig open_field() {
  AnalyticEnvironmentConfig c;
  c.bounds_min_m = {-6.0, -6.0, 0.0};
  c.bounds_max_m = {6.0, 6.0, 3.0};
  return c;
}

/// Heading (eq. 16D yaw) of a primitive's horizontal displacement.
double primitive_heading(const PathPrimitive& p) {
  const Eigen::Vector3d d = p.start_velocity_mps * p.duration_s +
                            0.5 * p.input_mps2 * p.duration_s * p.duration_s;
  return std::atan2(d.y(), d.x());
}

TEST(CrawlLimit, AcceptsWideArcsAndRejectsTightTurnsAndReversing) {
  auto arc = [](double radius_m, double angle_rad) {
    std::vector<Eigen::Vector3d> pts;
    for (int k = 0; k <= 200; ++k) {
      const double a = angle_rad * k / 200.0;
      pts.emplace_back(radius_m * std::sin(a), radius_m * (1.0 - std::cos(a)), 0.0);
    }
    return pts;
  };
  std::optional<double> heading = 0.0;
  EXPECT_TRUE(crawl_limit_ok(arc(0.6, 1.5), 0.2, 0.5, heading));
  ASSERT_TRUE(heading.has_value());
  EXPECT_NEAR(*heading, 1.5, 0.05);
  heading = 0.0;
  EXPECT_FALSE(crawl_limit_ok(arc(0.3, 1.5), 0.2, 0.5, heading));
  // Sideways start against the known heading.
  heading = 0.0;
  EXPECT_FALSE(crawl_limit_ok({{0, 0, 0}, {0, 0.1, 0}, {0, 0.2, 0}}, 0.2, 0.5, heading));
  // Driving forward, then backing up along the same line.
  heading = 0.0;
  EXPECT_FALSE(crawl_limit_ok({{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}, {0.1, 0, 0}}, 0.2, 0.5, heading));
  // An airborne part resets the heading: landing in any direction is allowed.
  heading = 0.0;
  EXPECT_TRUE(crawl_limit_ok({{0, 0, 0.5}, {0, 0.1, 0.1}, {0, 0.2, 0.0}}, 0.2, 0.5, heading));
}

TEST(KinodynamicHybridSearch, RejectsInvalidConfiguration) {
  SearchConfig c;
  c.min_forward_input_steps = c.input_resolution + 1;
  EXPECT_THROW(KinodynamicHybridSearch{c}, std::invalid_argument);
  c = SearchConfig{};
  c.primitive_duration_s = 0.0;
  EXPECT_THROW(KinodynamicHybridSearch{c}, std::invalid_argument);
}

TEST(KinodynamicHybridSearch, InvalidQueriesGiveTheRightStatus) {
  const auto scene = scenes::block_and_wall();
  const ScenarioEnvironment env(scene, 0.2);
  const KinodynamicHybridSearch search{SearchConfig{}};
  StartState start;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(search.search(start, {2.5, 0.0, 0.0}, env).status, SearchStatus::kGoalInvalid);
  EXPECT_EQ(search.search(start, {20.0, 0.0, 0.0}, env).status, SearchStatus::kGoalInvalid);
  EXPECT_EQ(search.search(start, {nan, 0.0, 0.0}, env).status, SearchStatus::kGoalInvalid);
  EXPECT_EQ(search.search(start, {5.0, 0.0, -0.5}, env).status, SearchStatus::kGoalInvalid);
  StartState bad = start;
  bad.velocity_mps.y() = nan;
  EXPECT_EQ(search.search(bad, {9.0, 0.0, 0.0}, env).status, SearchStatus::kStartInvalid);
  bad = start;
  bad.yaw_rad = std::numeric_limits<double>::infinity();
  EXPECT_EQ(search.search(bad, {9.0, 0.0, 0.0}, env).status, SearchStatus::kStartInvalid);
  bad = start;
  bad.position_m = {2.5, 0.0, 0.0};
  EXPECT_EQ(search.search(bad, {9.0, 0.0, 0.0}, env).status, SearchStatus::kStartInvalid);
  bad.position_m = {-3.0, 0.0, 0.0};
  const SearchResult outside = search.search(bad, {9.0, 0.0, 0.0}, env);
  EXPECT_EQ(outside.status, SearchStatus::kStartInvalid);
  EXPECT_FALSE(outside.reason.empty());
}

TEST(KinodynamicHybridSearch, EnclosedGoalIsUnreachableAndBudgetGivesTimeout) {
  // A closed room (four walls and a roof) around the goal in a small map.
  Scenario s;
  s.bounds_min_m = {-1.0, -1.5, 0.0};
  s.bounds_max_m = {4.0, 1.5, 1.5};
  s.boxes.push_back(scenes::box(2.0, -1.0, 0.0, 2.1, 1.0, 1.0));
  s.boxes.push_back(scenes::box(3.4, -1.0, 0.0, 3.5, 1.0, 1.0));
  s.boxes.push_back(scenes::box(2.0, -1.0, 0.0, 3.5, -0.9, 1.0));
  s.boxes.push_back(scenes::box(2.0, 0.9, 0.0, 3.5, 1.0, 1.0));
  s.boxes.push_back(scenes::box(2.0, -1.0, 0.9, 3.5, 1.0, 1.0));
  const ScenarioEnvironment env(s, 0.15);
  SearchConfig config;
  config.max_expansions = 400000;
  const KinodynamicHybridSearch search{config};
  const SearchResult r = search.search(StartState{}, {2.75, 0.0, 0.0}, env);
  EXPECT_EQ(r.status, SearchStatus::kNoPath) << r.reason;
  EXPECT_TRUE(r.path.empty());

  config.max_expansions = 50;
  const SearchResult budget = KinodynamicHybridSearch{config}.search(StartState{}, {2.75, 0.0, 0.0}, env);
  EXPECT_EQ(budget.status, SearchStatus::kTimeout);
  EXPECT_EQ(budget.expansions, 50);
}

TEST(KinodynamicHybridSearch, BodyFrameGroundPrimitivesRespectTheYawBound) {
  const AnalyticBoxEnvironment env({}, open_field());
  for (const double start_yaw : {0.0, 2.0, -2.5}) {
    SearchConfig config;
    config.min_forward_input_steps = 1;
    const KinodynamicHybridSearch search{config};
    StartState start;
    start.yaw_rad = start_yaw;
    // A lateral goal (90 degrees to the left of the robot).
    const Eigen::Vector3d goal(3.0 * std::cos(start_yaw + kPi / 2), 3.0 * std::sin(start_yaw + kPi / 2), 0.0);
    const SearchResult r = search.search(start, goal, env);
    ASSERT_EQ(r.status, SearchStatus::kSolved) << r.reason;
    ASSERT_FALSE(r.path.primitives.empty());
    // eq. 16: from rest the first primitive's direction is atan(u_y / u_x) <= atan(r / alpha)
    // off the start yaw; with the crawl limit it leaves straight ahead.
    const double bound = std::atan2(config.input_resolution, config.min_forward_input_steps);
    const double first = std::abs(angle_diff(primitive_heading(r.path.primitives.front()), start_yaw));
    EXPECT_LE(first, bound);
    EXPECT_LT(first, 0.05);
    // The whole path stays on the ground (a lateral goal is reachable by a curve).
    for (const auto& p : r.path.primitives) EXPECT_LT(p.start_position_m.z(), config.z_threshold_m);
  }
}

TEST(KinodynamicHybridSearch, TabvGoesStraightToALateralGoal) {
  const AnalyticBoxEnvironment env({}, open_field());
  SearchConfig config;
  config.variant = PlannerVariant::kTabv;
  const SearchResult r = KinodynamicHybridSearch{config}.search(StartState{}, {0.0, 3.0, 0.0}, env);
  ASSERT_EQ(r.status, SearchStatus::kSolved) << r.reason;
  Eigen::Vector3d p;
  r.path.state_at(0.3 * r.path.duration_s(), &p, nullptr, nullptr);
  EXPECT_NEAR(std::atan2(p.y(), p.x()), kPi / 2, 0.05);
}

TEST(KinodynamicHybridSearch, PathIsDynamicallyConsistentAndEndsAtTheGoal) {
  const auto scene = scenes::block_and_wall();
  const ScenarioEnvironment env(scene, 0.2);
  const SearchConfig config;
  const SearchResult r = KinodynamicHybridSearch{config}.search(StartState{}, scene.goals_m[0], env);
  ASSERT_EQ(r.status, SearchStatus::kSolved) << r.reason;
  EXPECT_GT(r.expansions, 0);
  Eigen::Vector3d p;
  Eigen::Vector3d v;
  r.path.state_at(r.path.duration_s(), &p, &v, nullptr);
  EXPECT_LT((p - scene.goals_m[0]).norm(), config.goal_tolerance_m + 1e-6);
  // Primitive chaining is continuous, limits hold, nothing is in collision.
  double max_z = 0.0;
  const double T = r.path.duration_s();
  for (int k = 0; k <= 2000; ++k) {
    r.path.state_at(T * k / 2000, &p, &v, nullptr);
    EXPECT_LE(v.norm(), config.max_velocity_mps + config.velocity_margin_mps + 1e-9);
    EXPECT_FALSE(env.is_occupied(p)) << "t " << T * k / 2000;
    max_z = std::max(max_z, p.z());
  }
  EXPECT_GT(max_z, 1.5 + 0.2);  // it flew over the 1.5 m wall
}

}  // namespace
}  // namespace hyfcq::hybrid_planner
