#include "hyfcq/hybrid_planner/hybrid_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "hyfcq/common/angles.hpp"
#include "planning_checks.hpp"
#include "planning_scenes.hpp"

namespace hyfcq::hybrid_planner {
namespace {

using testing::expect_valid;
using testing::kInflationM;
using testing::kStartTimeNs;
using testing::mode_runs;

TEST(HybridPlanner, DrivesAroundAnObstacleItCanCircumvent) {
  Scenario s;
  s.bounds_min_m = {-2.0, -4.0, 0.0};
  s.bounds_max_m = {8.0, 4.0, 3.0};
  s.boxes.push_back(scenes::box(2.0, -0.5, 0.0, 3.0, 0.5, 1.0));
  const ScenarioEnvironment env(s, kInflationM);
  const PlannerConfig config;
  const HybridPlanner planner(config);
  const StartState start;
  const Eigen::Vector3d goal(5.5, 0.0, 0.0);
  const PlanResult r = planner.plan(start, goal, env, kStartTimeNs);
  expect_valid(r, env, config, start, goal);
  EXPECT_EQ(mode_runs(r.trajectory), std::vector<SegmentMode>{SegmentMode::kGround});
  EXPECT_NEAR(r.metrics.air_length_m, 0.0, 1e-9);
  double max_z = 0.0;
  for (double t = 0.0; t < r.trajectory.end_time_s(); t += 0.05) {
    max_z = std::max(max_z, r.trajectory.spline.position(t).z());
  }
  EXPECT_LT(max_z, 1e-6);  // pinned to the ground
}

TEST(HybridPlanner, FliesOverAWallItCannotDriveAround) {
  const auto scene = scenes::block_and_wall();
  const ScenarioEnvironment env(scene, kInflationM);
  const PlannerConfig config;
  const HybridPlanner planner(config);
  StartState start;
  start.position_m = scene.start.position_m;
  const Eigen::Vector3d goal = scene.goals_m.front();
  const PlanResult r = planner.plan(start, goal, env, kStartTimeNs);
  expect_valid(r, env, config, start, goal);
  const std::vector<SegmentMode> expected{SegmentMode::kGround, SegmentMode::kAir,
                                          SegmentMode::kGround};
  EXPECT_EQ(mode_runs(r.trajectory), expected);
  EXPECT_GT(r.metrics.ground_length_m, 1.0);
  EXPECT_GT(r.metrics.air_length_m, 1.0);
  EXPECT_GT(r.expansions, 0);
  EXPECT_GE(r.search_time_ms, 0.0);
  EXPECT_GE(r.optimize_time_ms, 0.0);
}

TEST(HybridPlanner, TwoChannelsLayoutIsSolvedSafely) {
  const auto scene = scenes::two_channels();
  const ScenarioEnvironment env(scene, kInflationM);
  const PlannerConfig config;
  StartState start;
  start.position_m = scene.start.position_m;
  const PlanResult r = HybridPlanner(config).plan(start, scene.goals_m.front(), env, kStartTimeNs);
  expect_valid(r, env, config, start, scene.goals_m.front());
  EXPECT_GT(r.metrics.air_length_m, 0.5);  // both channels are blocked on the ground
}

/// An empty 12 m x 12 m floor.
AnalyticBoxEnvironment open_floor() {
  AnalyticEnvironmentConfig field;
  field.bounds_min_m = {-6.0, -6.0, 0.0};
  field.bounds_max_m = {6.0, 6.0, 3.0};
  return AnalyticBoxEnvironment({}, field);
}

TEST(HybridPlanner, YawLimitedStartVersusTabvAtALateralGoal) {
  const AnalyticBoxEnvironment env = open_floor();
  const StartState start;  // yaw 0
  const Eigen::Vector3d goal(0.0, 3.0, 0.0);

  PlannerConfig hyfcq_config;
  hyfcq_config.search.min_forward_input_steps = 1;
  const PlanResult ours = HybridPlanner(hyfcq_config).plan(start, goal, env, kStartTimeNs);
  expect_valid(ours, env, hyfcq_config, start, goal);
  EXPECT_EQ(mode_runs(ours.trajectory), std::vector<SegmentMode>{SegmentMode::kGround});
  // Heading of the first ground stretch (first 0.3 m travelled): within the alpha bound of
  // eq. 16, and in fact close to the start yaw.
  const double bound = std::atan2(hyfcq_config.search.input_resolution,
                                  hyfcq_config.search.min_forward_input_steps);
  const auto& s = ours.trajectory.spline;
  for (double t = 0.0; t < s.duration_s(); t += 0.01) {
    if (s.position(t).head<2>().norm() > 0.3) break;
    const Eigen::Vector3d v = s.velocity(t);
    if (v.head<2>().norm() < 1e-3) continue;
    const double dev = std::abs(angle_diff(std::atan2(v.y(), v.x()), start.yaw_rad));
    EXPECT_LE(dev, bound) << "t " << t;
    EXPECT_LE(dev, 0.5) << "t " << t;
  }

  PlannerConfig tabv_config;
  tabv_config.search.variant = PlannerVariant::kTabv;
  const PlanResult theirs = HybridPlanner(tabv_config).plan(start, goal, env, kStartTimeNs);
  ASSERT_EQ(theirs.status, PlanStatus::kSolved) << theirs.reason;
  const auto& st = theirs.trajectory.spline;
  for (double t = 0.0; t < st.duration_s(); t += 0.01) {
    const Eigen::Vector3d p = st.position(t);
    if (p.head<2>().norm() < 0.1) continue;
    // Straight at the goal, sideways to the robot's yaw: infeasible for a crawler.
    EXPECT_NEAR(std::atan2(p.y(), p.x()), kPi / 2, 0.05);
    break;
  }
}

/// Heading of the first motion (first 0.3 m travelled) against the start yaw, worst case [rad].
double first_heading_deviation(const UniformBspline& s, const StartState& start) {
  double worst = 0.0;
  for (double t = 0.0; t < s.duration_s(); t += 0.01) {
    if ((s.position(t) - start.position_m).head<2>().norm() > 0.3) break;
    const Eigen::Vector3d v = s.velocity(t);
    if (v.head<2>().norm() < 1e-3) continue;
    worst = std::max(worst, std::abs(angle_diff(std::atan2(v.y(), v.x()), start.yaw_rad)));
  }
  return worst;
}

TEST(HybridPlanner, AblationSwitchesTurnOffOurAdditionsAtARearGoal) {
  const AnalyticBoxEnvironment env = open_floor();
  const StartState start;  // yaw 0
  const Eigen::Vector3d goal(-3.0, 0.5, 0.0);  // behind the robot

  PlannerConfig full;
  const PlanResult ours = HybridPlanner(full).plan(start, goal, env, kStartTimeNs);
  expect_valid(ours, env, full, start, goal);  // within the crawl curvature
  EXPECT_LT(first_heading_deviation(ours.trajectory.spline, start), 0.5);

  // alpha alone (R_min check, start-heading term and curvature retry off): alpha limits the
  // search's primitives, but the analytic shot from the root is then accepted as it is --
  // straight back at the goal, as tabv plans it.
  PlannerConfig alpha_only;
  alpha_only.search.crawl_limit_check = false;
  alpha_only.optimizer.start_heading_term = false;
  alpha_only.optimizer.curvature_retry = false;
  const PlanResult alone = HybridPlanner(alpha_only).plan(start, goal, env, kStartTimeNs);
  ASSERT_EQ(alone.status, PlanStatus::kSolved) << alone.reason;
  EXPECT_GT(first_heading_deviation(alone.trajectory.spline, start), kPi / 2);

  // The R_min check alone brings the crawl limit back.
  PlannerConfig with_check = alpha_only;
  with_check.search.crawl_limit_check = true;
  const PlanResult checked = HybridPlanner(with_check).plan(start, goal, env, kStartTimeNs);
  ASSERT_EQ(checked.status, PlanStatus::kSolved) << checked.reason;
  EXPECT_LT(first_heading_deviation(checked.trajectory.spline, start), kPi / 2);
}

TEST(HybridPlanner, InvalidQueriesReturnStatusWithoutTrajectory) {
  const auto scene = scenes::block_and_wall();
  const ScenarioEnvironment env(scene, kInflationM);
  const HybridPlanner planner;
  const StartState start;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(planner.plan(start, {2.5, 0.0, 0.5}, env, 0).status, PlanStatus::kGoalInvalid);
  EXPECT_EQ(planner.plan(start, {30.0, 0.0, 0.0}, env, 0).status, PlanStatus::kGoalInvalid);
  EXPECT_EQ(planner.plan(start, {nan, nan, nan}, env, 0).status, PlanStatus::kGoalInvalid);
  StartState bad;
  bad.position_m.x() = nan;
  const PlanResult r = planner.plan(bad, {9.0, 0.0, 0.0}, env, 0);
  EXPECT_EQ(r.status, PlanStatus::kStartInvalid);
  EXPECT_EQ(r.search_status, SearchStatus::kStartInvalid);
  EXPECT_TRUE(r.trajectory.spline.empty());
  EXPECT_FALSE(r.reason.empty());
  EXPECT_STREQ(to_string(r.status), "start_invalid");

  // Unreachable (goal inside a closed box) with a small budget: timeout, no trajectory.
  Scenario closed = scene;
  closed.boxes.push_back(scenes::box(8.0, -1.0, 0.0, 8.1, 1.0, 1.0));
  closed.boxes.push_back(scenes::box(9.9, -1.0, 0.0, 10.0, 1.0, 1.0));
  closed.boxes.push_back(scenes::box(8.0, -1.0, 0.0, 10.0, -0.9, 1.0));
  closed.boxes.push_back(scenes::box(8.0, 0.9, 0.0, 10.0, 1.0, 1.0));
  closed.boxes.push_back(scenes::box(8.0, -1.0, 0.9, 10.0, 1.0, 1.0));
  const ScenarioEnvironment closed_env(closed, kInflationM);
  PlannerConfig small;
  small.search.max_expansions = 2000;
  const PlanResult unreachable = HybridPlanner(small).plan(start, {9.0, 0.0, 0.0}, closed_env, 0);
  EXPECT_EQ(unreachable.status, PlanStatus::kTimeout);
  EXPECT_TRUE(unreachable.trajectory.spline.empty());
}

TEST(HybridPlanner, IsDeterministic) {
  const auto scene = scenes::random_field(11);
  const ScenarioEnvironment env(scene, kInflationM);
  const HybridPlanner planner;
  StartState start;
  start.position_m = {-8.0, -7.5, 0.0};
  start.yaw_rad = 0.7;
  const Eigen::Vector3d goal(7.5, 8.0, 0.0);
  const PlanResult a = planner.plan(start, goal, env, kStartTimeNs);
  const PlanResult b = planner.plan(start, goal, env, kStartTimeNs);
  ASSERT_EQ(a.status, b.status);
  ASSERT_EQ(a.status, PlanStatus::kSolved) << a.reason;
  EXPECT_EQ(a.expansions, b.expansions);
  const auto& qa = a.trajectory.spline.control_points();
  const auto& qb = b.trajectory.spline.control_points();
  ASSERT_EQ(qa.size(), qb.size());
  EXPECT_EQ(std::memcmp(qa.data(), qb.data(), qa.size() * sizeof(Eigen::Vector3d)), 0);
  const double dta = a.trajectory.spline.knot_span_s();
  const double dtb = b.trajectory.spline.knot_span_s();
  EXPECT_EQ(std::memcmp(&dta, &dtb, sizeof(double)), 0);
  EXPECT_EQ(a.trajectory.segment_modes, b.trajectory.segment_modes);
}

TEST(BsplineOptimizer, AnalyticGradientMatchesFiniteDifferences) {
  const auto scene = scenes::block_and_wall();
  const ScenarioEnvironment env(scene, kInflationM);
  const PlannerConfig config;
  const HybridPlanner planner(config);
  const KinodynamicHybridSearch search(config.search);
  StartState start;
  start.yaw_rad = 0.3;
  const SearchResult path = search.search(start, scene.goals_m.front(), env);
  ASSERT_EQ(path.status, SearchStatus::kSolved);
  const OptimizationProblem problem = planner.make_problem(path.path, start, scene.goals_m.front());
  const BsplineOptimizer optimizer(config.optimizer, config.search);
  auto q = problem.control_points;
  for (size_t i = 0; i < q.size(); ++i) {
    if (problem.ground[i]) q[i].z() = 0.0;
    q[i] += 0.03 * Eigen::Vector3d(std::sin(3.0 * i), std::cos(5.0 * i), 0.0);  // off-optimum
  }
  std::vector<Eigen::Vector3d> gradient;
  optimizer.cost(problem, env, q, problem.knot_span_s, &gradient);
  constexpr double kStep = 1e-6;
  for (size_t i = 3; i + 3 < q.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      auto qp = q;
      auto qm = q;
      qp[i][axis] += kStep;
      qm[i][axis] -= kStep;
      const double fd = (optimizer.cost(problem, env, qp, problem.knot_span_s, nullptr) -
                         optimizer.cost(problem, env, qm, problem.knot_span_s, nullptr)) /
                        (2.0 * kStep);
      EXPECT_NEAR(gradient[i][axis], fd, 1e-3 * std::max(1.0, std::abs(fd)))
          << "control point " << i << " axis " << axis;
    }
  }
}

}  // namespace
}  // namespace hyfcq::hybrid_planner

namespace hyfcq::hybrid_planner {
namespace {
TEST(ProjectGroundStart, DropsLateralBackwardAndVerticalVelocityOnTheGround) {
  SearchConfig config;
  StartState s;
  s.position_m = Eigen::Vector3d(1.0, 2.0, -0.01);
  s.velocity_mps = Eigen::Vector3d(0.3, 0.04, 0.02);
  s.yaw_rad = 0.0;
  const StartState p = project_ground_start(s, config, 0.0);
  EXPECT_NEAR(p.velocity_mps.x(), 0.3, 1e-12);
  EXPECT_NEAR(p.velocity_mps.y(), 0.0, 1e-12);
  EXPECT_NEAR(p.velocity_mps.z(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.position_m.z(), 0.0);
  s.velocity_mps = Eigen::Vector3d(-0.1, 0.0, 0.0);
  EXPECT_NEAR(project_ground_start(s, config, 0.0).velocity_mps.norm(), 0.0, 1e-12);
  s.position_m.z() = 1.0;  // airborne: unchanged
  s.velocity_mps = Eigen::Vector3d(0.1, 0.2, 0.3);
  EXPECT_EQ(project_ground_start(s, config, 0.0).velocity_mps, s.velocity_mps);
}
}  // namespace
}  // namespace hyfcq::hybrid_planner
