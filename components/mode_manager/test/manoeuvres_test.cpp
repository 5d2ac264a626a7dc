#include "hyfcq/mode_manager/manoeuvres.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hyfcq/common/angles.hpp"

namespace hyfcq::mode_manager {
namespace {

constexpr double kEps = 1e-6;

Eigen::Vector2d body_frame(const Pose2d& pose, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - pose.position_m;
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

/// Checks one turn-around against the properties the FSM relies on.
void expect_valid(const TurnAroundPath& path, const Eigen::Vector2d& goal,
                  const TurnAroundConfig& c) {
  const double ds = 0.01;
  const double length = path.length_m();
  ASSERT_GT(length, 0.0);
  Pose2d previous = path.pose_at(0.0);
  EXPECT_LT((previous.position_m - path.start.position_m).norm(), kEps);
  EXPECT_NEAR(angle_diff(previous.yaw_rad, path.start.yaw_rad), 0.0, kEps);
  const double reach = std::sqrt(c.radius_m * c.radius_m +
                                 c.min_goal_distance_m * c.min_goal_distance_m);
  // Bounded area: the straight ends at most √(R² + d²) beyond the goal's forward offset (0 for
  // a goal behind), the loop stays within 2 R of the straight's end.
  EXPECT_LE(path.straight_m, std::max(0.0, body_frame(path.start, goal).x()) + reach + kEps);
  for (double s = ds; s <= length + 0.5 * ds; s += ds) {
    const Pose2d p = path.pose_at(s);
    const double step = (p.position_m - previous.position_m).norm();
    // Forward only: each step moves along the previous heading.
    const Eigen::Vector2d heading(std::cos(previous.yaw_rad), std::sin(previous.yaw_rad));
    EXPECT_GT((p.position_m - previous.position_m).dot(heading), 0.0) << "s " << s;
    // Curvature = |dψ/ds| ≤ 1/R_min everywhere (also from the sampled geometry).
    if (step > 1e-9) {
      EXPECT_LE(std::abs(angle_diff(p.yaw_rad, previous.yaw_rad)) / step,
                1.0 / c.radius_m * (1.0 + 1e-3))
          << "s " << s;
    }
    EXPECT_LE(std::abs(path.curvature_at(s)), 1.0 / c.radius_m + kEps);
    EXPECT_LE((p.position_m - path.start.position_m).norm(),
              path.straight_m + 2.0 * c.radius_m + kEps);
    previous = p;
  }
  // Ends facing the goal with enough distance for the planner.
  const Pose2d end = path.end();
  const Eigen::Vector2d g = body_frame(end, goal);
  EXPECT_GT(g.x(), 0.0);
  EXPECT_NEAR(std::atan2(g.y(), g.x()), 0.0, 1e-6);
  EXPECT_GE(g.norm(), c.min_goal_distance_m - kEps);
  EXPECT_NEAR(g.norm(), path.goal_distance_m, 1e-6);
  EXPECT_FALSE(goal_needs_turn_around(end, goal, c));
}

TEST(TurnAround, GoalBehindOrInsideATurningCircleNeedsOne) {
  const TurnAroundConfig c;  // R 0.5 m, trigger 1.0 m
  const Pose2d pose{{9.27, 0.0}, 0.0};
  EXPECT_TRUE(goal_needs_turn_around(pose, {9.0, 0.0}, c));   // issue 13: 0.27 m behind
  EXPECT_TRUE(goal_needs_turn_around(pose, {8.5, 0.4}, c));   // behind, to the side
  EXPECT_TRUE(goal_needs_turn_around(pose, {9.47, 0.5}, c));  // ahead but inside the left circle
  EXPECT_TRUE(goal_needs_turn_around(pose, {9.47, -0.5}, c));  // ... the right circle
  EXPECT_FALSE(goal_needs_turn_around(pose, {11.0, 0.0}, c));  // ahead
  EXPECT_FALSE(goal_needs_turn_around(pose, {6.0, 0.0}, c));   // behind but far: the planner turns
  EXPECT_FALSE(goal_needs_turn_around(pose, {9.27, 1.2}, c));  // beside, outside the circles
  // The heading matters, not the world axes.
  EXPECT_FALSE(goal_needs_turn_around({{9.27, 0.0}, kPi}, {9.0, 0.0}, {0.5, 0.2, 1.0}));
}

TEST(TurnAround, LoopsEndFacingTheGoalWithBoundedCurvatureAndArea) {
  const std::vector<TurnAroundConfig> configs{{0.5, 0.8, 1.0}, {0.3, 0.5, 0.6}, {0.5, 0.2, 1.0}};
  const std::vector<Pose2d> poses{{{0.0, 0.0}, 0.0}, {{9.27, 0.0}, 0.0}, {{-2.0, 3.0}, 2.1},
                                  {{1.0, -1.0}, -2.8}};
  int checked = 0;
  for (const TurnAroundConfig& c : configs) {
    for (const Pose2d& pose : poses) {
      // Goals on a grid around the robot (body frame), wherever a turn-around is needed.
      for (double gx = -2.0 * c.radius_m; gx <= 2.0 * c.radius_m; gx += 0.05) {
        for (double gy = -2.0 * c.radius_m; gy <= 2.0 * c.radius_m; gy += 0.05) {
          const double cy = std::cos(pose.yaw_rad), sy = std::sin(pose.yaw_rad);
          const Eigen::Vector2d goal =
              pose.position_m + Eigen::Vector2d(cy * gx - sy * gy, sy * gx + cy * gy);
          if (!goal_needs_turn_around(pose, goal, c)) continue;
          const std::vector<TurnAroundPath> paths = turn_around_candidates(pose, goal, c);
          ASSERT_EQ(paths.size(), 2u) << gx << ", " << gy;
          EXPECT_LE(paths[0].length_m(), paths[1].length_m());
          EXPECT_NE(paths[0].direction, paths[1].direction);
          for (const TurnAroundPath& path : paths) expect_valid(path, goal, c);
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(TurnAround, Issue13GoalJustBehindIsReachedByAShortForwardLoop) {
  const TurnAroundConfig c;
  const Pose2d pose{{9.27, 0.0}, 0.0};
  const std::vector<TurnAroundPath> paths = turn_around_candidates(pose, {9.0, 0.0}, c);
  ASSERT_EQ(paths.size(), 2u);
  const TurnAroundPath& p = paths.front();
  // Drive on until the goal is outside the turning circle's reach, then a loop of > 180°.
  EXPECT_NEAR(p.straight_m, -0.27 + c.min_goal_distance_m, 1e-9);
  EXPECT_GT(p.arc_rad, kPi);
  EXPECT_LT(p.arc_rad, 2.0 * kPi);
  EXPECT_NEAR(p.goal_distance_m, c.min_goal_distance_m, 1e-9);
  EXPECT_LT(p.length_m(), 3.0);
  const std::vector<Eigen::Vector2d> pts = p.sample(0.1);
  EXPECT_GE(pts.size(), 20u);
  EXPECT_LT((pts.back() - p.end().position_m).norm(), 1e-9);
}

TEST(TurnAround, InvalidInputGivesNoPath) {
  EXPECT_TRUE(turn_around_candidates({{0.0, 0.0}, std::nan("")}, {-0.3, 0.0}, {}).empty());
  EXPECT_TRUE(turn_around_candidates({{0.0, 0.0}, 0.0}, {-0.3, 0.0}, {0.0, 0.8, 1.0}).empty());
}

TEST(FinalApproach, OneForwardArcTangentToTheHeadingEndsOnTheGoal) {
  // Seen in a fault campaign: landed 0.16 m short of the goal, heading 20° right of +x; every
  // ground plan broke the crawl limit and the mission held.
  const Pose2d pose{{8.85, 0.04}, -20.0 * kPi / 180.0};
  const Eigen::Vector2d goal(9.0, 0.0);
  const auto path = final_approach_path(pose, goal, 0.5, 0.5);
  ASSERT_TRUE(path);
  EXPECT_NEAR((path->end().position_m - goal).norm(), 0.0, kEps);
  EXPECT_GE(path->radius_m, 0.5);
  EXPECT_DOUBLE_EQ(path->straight_m, 0.0);
  for (double s = 0.0; s <= path->length_m(); s += 0.01) {
    EXPECT_LE(std::abs(path->curvature_at(s)), 1.0 / 0.5 + kEps);
  }
  // The start is tangent to the heading: a short step moves along it.
  const Eigen::Vector2d step = body_frame(pose, path->pose_at(1e-4).position_m);
  EXPECT_NEAR(step.y() / step.x(), 0.0, 1e-3);
  // Dead ahead: a straight of the distance.
  const auto straight = final_approach_path({{0.0, 0.0}, 0.0}, {0.3, 0.0}, 0.5, 0.5);
  ASSERT_TRUE(straight);
  EXPECT_NEAR(straight->length_m(), 0.3, kEps);
  EXPECT_NEAR((straight->end().position_m - Eigen::Vector2d(0.3, 0.0)).norm(), 0.0, kEps);
}

TEST(FinalApproach, NoneWhenTooFarBehindOrInsideATurningCircle) {
  const Pose2d pose{{0.0, 0.0}, 0.0};
  EXPECT_FALSE(final_approach_path(pose, {0.8, 0.0}, 0.5, 0.5)) << "farther than the maximum";
  EXPECT_FALSE(final_approach_path(pose, {-0.2, 0.0}, 0.5, 0.5)) << "behind";
  EXPECT_FALSE(final_approach_path(pose, {0.0, 0.2}, 0.5, 0.5)) << "abeam";
  // 0.16 m at 15°: the arc would need R 0.31 m < R_min (inside the right turning circle).
  EXPECT_FALSE(final_approach_path(pose, {0.155, -0.04}, 0.5, 0.5));
  EXPECT_TRUE(goal_needs_turn_around(pose, {0.155, -0.04}, TurnAroundConfig{}))
      << "the turn-around covers the goals the final approach cannot";
  EXPECT_FALSE(final_approach_path(pose, {0.1, std::nan("")}, 0.5, 0.5));
}

TEST(SpeedProfile, RestToRestWithinSpeedAndAccelerationLimits) {
  for (const SpeedProfile p : {SpeedProfile{2.5, 0.25, 0.5}, SpeedProfile{0.05, 0.25, 0.5}}) {
    const double total = p.duration_s();
    ASSERT_GT(total, 0.0);
    EXPECT_DOUBLE_EQ(p.distance_at(0.0), 0.0);
    EXPECT_DOUBLE_EQ(p.distance_at(total + 1.0), p.length_m);
    EXPECT_DOUBLE_EQ(p.speed_at(total), 0.0);
    const double dt = 1e-3;
    double previous_s = 0.0, previous_v = 0.0;
    for (double t = dt; t <= total; t += dt) {
      const double s = p.distance_at(t), v = p.speed_at(t);
      EXPECT_GE(s, previous_s - 1e-12);
      EXPECT_LE(v, p.max_speed_mps + 1e-12);
      EXPECT_LE(std::abs(v - previous_v) / dt, p.max_acceleration_mps2 * (1.0 + 1e-6) + 1e-6);
      EXPECT_NEAR((s - previous_s) / dt, v, p.max_acceleration_mps2 * dt + 1e-9);
      previous_s = s;
      previous_v = v;
    }
  }
  EXPECT_DOUBLE_EQ((SpeedProfile{0.0, 0.3, 0.5}.duration_s()), 0.0);
}

TEST(Polyline, SamplesByArcLength) {
  const Polyline line({{0, 0, 1}, {1, 0, 1}, {1, 2, 1}});
  EXPECT_DOUBLE_EQ(line.length_m(), 3.0);
  EXPECT_TRUE(line.point_at(0.5).isApprox(Eigen::Vector3d(0.5, 0, 1)));
  EXPECT_TRUE(line.point_at(2.0).isApprox(Eigen::Vector3d(1, 1, 1)));
  EXPECT_TRUE(line.point_at(9.0).isApprox(Eigen::Vector3d(1, 2, 1)));
  EXPECT_TRUE(line.point_at(-1.0).isApprox(Eigen::Vector3d(0, 0, 1)));
  EXPECT_TRUE(line.direction_at(0.5).isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(line.direction_at(2.5).isApprox(Eigen::Vector3d(0, 1, 0)));
  EXPECT_TRUE(Polyline({{1, 2, 3}}).direction_at(0.0).isZero());
}

}  // namespace
}  // namespace hyfcq::mode_manager
