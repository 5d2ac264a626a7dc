#pragma once
/// @file Dense Euclidean signed distance field over a planning region, built from an
/// OccupancyMap or a point list. Exact EDT (Felzenszwalb & Huttenlocher 1-D passes over x, y, z),
/// signed, truncated at `max_distance_m`, with trilinear queries. No DDS, PCL or OctoMap headers.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hyfcq/map/types.hpp"

namespace hyfcq::map {

class OccupancyMap;

/// ESDF parameters.
struct EsdfConfig {
  Eigen::Vector3d origin_m{-10.0, -10.0, -0.5};  ///< minimum corner of the region [m]
  Eigen::Vector3d size_m{20.0, 20.0, 4.0};       ///< region extent [m]; ≥ 2 voxels per axis
  double resolution_m{0.1};                      ///< voxel edge [m]
  /// Obstacles are inflated by this for `is_occupied` [m]: a voxel is inflated-occupied when its
  /// center lies within this distance of an obstacle voxel center. Must be ≤ max_distance_m.
  double robot_radius_m{0.2};
  /// Distances are truncated to ±max_distance_m [m]; it also pads incremental updates.
  double max_distance_m{2.0};
  /// The ground plane: voxels whose center z ≤ ground_height_m + ground_tolerance_m are never
  /// obstacles (the robot crawls on the ground). With the default 0.05 m tolerance and a region
  /// aligned to 0.1 m, the voxel layer [0, 0.1) m is ground, so depth-camera hits on z = 0 do not
  /// become obstacles; obstacles lose their lowest 0.1 m.
  double ground_height_m{0.0};
  double ground_tolerance_m{0.05};
};

/// @throws std::invalid_argument naming the first bad field.
void validate(const EsdfConfig& config);

/// Integer voxel index.
using VoxelIndex = Eigen::Vector3i;

/// Signed distance field.
///
/// Sign convention: positive in free space (distance to the nearest obstacle voxel center),
/// negative inside obstacles (minus the distance to the nearest free voxel center, plus one
/// voxel), so obstacle voxels on the surface read 0. Everything outside the region counts as
/// occupied for `is_occupied`; distance queries outside the region are clamped onto it.
///
/// All `const` methods are thread-safe (no caches); builds and updates are not.
class EsdfMap {
 public:
  /// @throws std::invalid_argument if the config is invalid.
  explicit EsdfMap(const EsdfConfig& config = {});

  /// Full rebuild from the occupied leaves of `map` that intersect the region.
  void build(const OccupancyMap& map);
  /// Full rebuild from obstacle points (each marks the voxel containing it).
  void build(const PointList& obstacle_points_m);

  /// Incremental update after `map` changed only inside `changed_box_m` (normally
  /// `map.last_update_box()`): obstacles are re-read inside the box and the distance field is
  /// recomputed only in the box padded by 2·(max_distance_m + 2 voxels). The result equals a
  /// full `build(map)` exactly (distances are truncated at max_distance_m).
  void update(const OccupancyMap& map, const Aabb& changed_box_m);
  /// `update(map, map.last_update_box())` if the field was built from `map` one version ago;
  /// nothing if it is current; otherwise a full `build(map)`.
  void update(const OccupancyMap& map);

  /// Signed distance [m] at p_m, trilinear interpolation of voxel-center values. A non-finite
  /// p_m reads −max_distance_m with a zero gradient.
  double distance(const Eigen::Vector3d& p_m) const;
  /// Signed distance [m] and its gradient (of the interpolant, unitless) at p_m.
  double distance_and_gradient(const Eigen::Vector3d& p_m, Eigen::Vector3d& gradient) const;
  /// True if p_m is outside the region or its voxel is within robot_radius_m of an obstacle.
  bool is_occupied(const Eigen::Vector3d& p_m) const;
  /// True if p_m lies in the region.
  bool inside(const Eigen::Vector3d& p_m) const;

  /// True if voxel `v` holds an obstacle (not inflated). @pre `v` inside the grid.
  bool is_obstacle_voxel(const VoxelIndex& v) const { return obstacle_[linear(v)] != 0; }
  /// Signed distance [m] stored at voxel `v`'s center. @pre `v` inside the grid.
  double voxel_distance(const VoxelIndex& v) const { return distance_[linear(v)]; }
  /// True if voxel `v` is inflated-occupied. @pre `v` inside the grid.
  bool is_inflated_voxel(const VoxelIndex& v) const { return inflated_[linear(v)] != 0; }
  /// Voxel containing p_m (may lie outside the grid).
  VoxelIndex voxel_of(const Eigen::Vector3d& p_m) const;
  /// Center of voxel `v` [m].
  Eigen::Vector3d voxel_center(const VoxelIndex& v) const;
  /// True if `v` indexes a voxel of the grid.
  bool valid(const VoxelIndex& v) const {
    return (v.array() >= 0).all() && (v.array() < dims_.array()).all();
  }

  /// Number of voxels along x, y, z.
  const VoxelIndex& dims() const { return dims_; }
  /// The configuration the field was created with.
  const EsdfConfig& config() const { return config_; }
  /// Number of obstacle voxels in the grid.
  std::size_t obstacle_count() const;
  /// OccupancyMap version this field reflects (0 if built from points or never built).
  uint64_t source_version() const { return source_version_; }

 private:
  std::size_t linear(const VoxelIndex& v) const {
    return static_cast<std::size_t>(v.x()) +
           static_cast<std::size_t>(dims_.x()) *
               (static_cast<std::size_t>(v.y()) +
                static_cast<std::size_t>(dims_.y()) * static_cast<std::size_t>(v.z()));
  }
  bool is_ground_layer(int z_index) const;
  void mark_from_map(const OccupancyMap& map, const VoxelIndex& lo, const VoxelIndex& hi);
  /// Recomputes distances and inflation in [write_lo, write_hi) from the obstacles in [lo, hi).
  void compute(const VoxelIndex& lo, const VoxelIndex& hi, const VoxelIndex& write_lo,
               const VoxelIndex& write_hi);
  class FieldUpdate;  ///< the steps of one compute() (esdf_map.cpp)

  EsdfConfig config_;
  VoxelIndex dims_{VoxelIndex::Zero()};
  std::vector<uint8_t> obstacle_;
  std::vector<uint8_t> inflated_;
  std::vector<float> distance_;
  // Squared-distance work buffers of the transform, reused across builds and updates (the
  // narrowest type that holds the truncation cap is used).
  std::vector<uint16_t> scratch16_;
  std::vector<int32_t> scratch32_;
  uint64_t source_version_{0};
  bool from_map_{false};
};

}  // namespace hyfcq::map
