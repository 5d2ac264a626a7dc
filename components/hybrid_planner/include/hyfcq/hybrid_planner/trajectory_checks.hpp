#pragma once
/// @file Independent checks of a planned hybrid trajectory against limits and the environment
/// (used by the planner's final validation, the tests and the benchmark).
#include <cmath>

#include "hyfcq/common/bspline.hpp"
#include "hyfcq/hybrid_planner/environment.hpp"

namespace hyfcq::hybrid_planner {

/// Measured properties of a trajectory, sampled densely.
struct TrajectoryMetrics {
  double max_speed_mps{0.0};
  double max_acceleration_mps2{0.0};
  double max_ground_curvature_1pm{0.0};  ///< heading change per distance on ground parts [1/m]
  double min_clearance_m{INFINITY};      ///< min raw obstacle distance (not inflated)
  bool collision_free{true};             ///< no sample is_occupied()
  double first_collision_time_s{NAN};
  double ground_length_m{0.0};
  double air_length_m{0.0};
};

/// Samples the trajectory so consecutive positions are at most `step_m` apart (collision,
/// clearance, speed, acceleration) and measures ground curvature from 2 cm chords.
TrajectoryMetrics evaluate_trajectory(const HybridTrajectory& trajectory,
                                      const EnvironmentQuery& env, double step_m = 0.01);

/// Heading change per distance [1/m] of the ground portions (mode kGround and z below the
/// threshold): the largest turn between consecutive chords of >= chord_m divided by their mean
/// length.
double max_ground_curvature(const HybridTrajectory& trajectory, double chord_m = 0.02);

}  // namespace hyfcq::hybrid_planner
