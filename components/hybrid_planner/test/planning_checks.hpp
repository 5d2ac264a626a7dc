#pragma once
/// @file Independent checks of planner output shared by the planning tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hyfcq/hybrid_planner/hybrid_planner.hpp"

namespace hyfcq::hybrid_planner::testing {

constexpr double kInflationM = 0.2;
constexpr double kLimitTolerance = 0.05;      ///< 5 % on v_max / a_max
constexpr double kCurvatureTolerance = 0.15;  ///< 15 % on 1 / R_min
constexpr int64_t kStartTimeNs = 123456789;

/// Independent check of a plan: collision-free at 1 cm, limits, ground curvature, end points.
inline void expect_valid(const PlanResult& r, const EnvironmentQuery& env, const PlannerConfig& config,
                  const StartState& start, const Eigen::Vector3d& goal) {
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.reason;
  const auto& traj = r.trajectory;
  const auto& s = traj.spline;
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(traj.start_time_ns, kStartTimeNs);
  EXPECT_EQ(static_cast<int>(traj.segment_modes.size()), s.segment_count());
  EXPECT_LT((s.position(0.0) - start.position_m).norm(), 1e-9);
  EXPECT_LT((s.position(s.duration_s()) - goal).norm(), 1e-6);
  EXPECT_LT(s.velocity(s.duration_s()).norm(), 1e-6);
  const double v_max = config.search.max_velocity_mps;
  const double a_max = config.search.max_acceleration_mps2;
  double t = 0.0;
  while (t <= s.duration_s()) {
    const Eigen::Vector3d p = s.position(t);
    ASSERT_FALSE(env.is_occupied(p)) << "collision at t " << t << " p " << p.transpose();
    EXPECT_LE(s.velocity(t).norm(), v_max * (1.0 + kLimitTolerance)) << "t " << t;
    EXPECT_LE(s.acceleration(t).norm(), a_max * (1.0 + kLimitTolerance)) << "t " << t;
    // Step so that consecutive samples are at most 1 cm apart.
    t += 0.01 / std::max(v_max * (1.0 + kLimitTolerance), 1e-3);
  }
  EXPECT_LE(max_ground_curvature(traj),
            (1.0 + kCurvatureTolerance) / config.search.min_turning_radius_m);
}

inline std::vector<SegmentMode> mode_runs(const HybridTrajectory& traj) {
  std::vector<SegmentMode> runs;
  for (const auto m : traj.segment_modes) {
    if (runs.empty() || runs.back() != m) runs.push_back(m);
  }
  return runs;
}

}  // namespace hyfcq::hybrid_planner::testing
