#pragma once
/// @file Point-cloud preprocessing before insertion: drop non-finite points, range filter around
/// the sensor, voxel-grid down-sampling (the rule of PCL's VoxelGrid, implemented as a hash grid).
#include <Eigen/Core>
#include <cstddef>
#include <limits>

#include "hyfcq/map/types.hpp"

namespace hyfcq::map {

/// Preprocessing parameters. Range defaults are Fast-Planner's ray limits (0.5–4.5 m).
struct PreprocessConfig {
  double min_range_m{0.5};  ///< points closer to the sensor are dropped (body, propellers)
  double max_range_m{4.5};  ///< points farther away are dropped
  /// Voxel-grid leaf edge [m]; each occupied leaf is replaced by the centroid of its points. A
  /// point is in leaf ⌊coordinate · (1 / leaf)⌋ per axis (product in float); the output is
  /// ordered by leaf z, then y, then x. 0 disables down-sampling.
  double leaf_size_m{0.1};
  /// Kept points at or below this height (world z) are floor returns: they go to
  /// PreprocessResult::floor_points_m, not points_m. -inf (default) = no floor.
  double floor_height_m{-std::numeric_limits<double>::infinity()};
};

/// @throws std::invalid_argument naming the first bad field.
void validate(const PreprocessConfig& config);

/// Output of `preprocess_cloud` with what was dropped.
struct PreprocessResult {
  PointList points_m;            ///< the kept (down-sampled) points above the floor
  PointList floor_points_m;      ///< the kept points at or below floor_height_m, in order
  std::size_t input_count{0};    ///< points given
  std::size_t non_finite_count{0};  ///< NaN / inf points dropped
  std::size_t too_close_count{0};   ///< dropped by min_range_m
  std::size_t too_far_count{0};     ///< dropped by max_range_m
  std::size_t in_range_count{0};    ///< points left before down-sampling
};

/// Filters a sensor scan given in the world frame; `sensor_origin_m` is the sensor position.
/// @throws std::invalid_argument if the config is invalid or the origin is not finite.
PreprocessResult preprocess_cloud(const PointList& points_m, const Eigen::Vector3d& sensor_origin_m,
                                  const PreprocessConfig& config = {});

}  // namespace hyfcq::map
