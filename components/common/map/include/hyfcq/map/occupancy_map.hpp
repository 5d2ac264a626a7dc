#pragma once
/// @file Probabilistic occupancy map: a thin, versioned wrapper around octomap::OcTree.
/// No DDS or PCL headers; OctoMap is only forward-declared here.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hyfcq/map/types.hpp"

namespace octomap {
class OcTree;
}  // namespace octomap

namespace hyfcq::map {

/// Occupancy map parameters. Defaults are Fast-Planner's `sdf_map` values
/// (planner-anchors §2): 0.1 m voxels, p_hit 0.65, p_miss 0.35, clamping 0.12 / 0.90,
/// occupancy threshold 0.80, rays up to 4.5 m.
struct OccupancyMapConfig {
  double resolution_m{0.1};          ///< leaf voxel edge [m], > 0
  double prob_hit{0.65};             ///< P(occupied | endpoint hit), in (0.5, 1)
  double prob_miss{0.35};            ///< P(occupied | ray passed through), in (0, 0.5)
  double clamp_min{0.12};            ///< lower clamping probability, in (0, occupancy_threshold)
  double clamp_max{0.90};            ///< upper clamping probability, in (occupancy_threshold, 1)
  double occupancy_threshold{0.80};  ///< a voxel is occupied when P ≥ this
  double max_range_m{4.5};           ///< rays are truncated here (free up to it, no endpoint)
  /// A hit's ray clears space only up to this short of its end [m], >= 0: a ray that grazes a
  /// surface does not clear the surface voxels beside the one it ends in (a thin wall seen at a
  /// slant was eroded to nothing). 0 = octomap's rule (free up to the end voxel).
  double free_space_margin_m{0.0};
};

/// @throws std::invalid_argument naming the first bad field.
void validate(const OccupancyMapConfig& config);

/// State of one point of the map.
enum class Occupancy { kUnknown, kFree, kOccupied };

/// Versioned occupancy octree.
///
/// Every call that changes the tree bumps `version()` and records the box of space it touched
/// in `last_update_box()`, which the ESDF uses for incremental updates. Not thread-safe for
/// concurrent writers; `const` methods may run concurrently with each other.
class OccupancyMap {
 public:
  /// @throws std::invalid_argument if the config is invalid.
  explicit OccupancyMap(const OccupancyMapConfig& config = {});
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&& other) noexcept;
  OccupancyMap& operator=(OccupancyMap&& other) noexcept;
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;

  /// Ray-cast insertion of a sensor scan: every voxel a ray passes through gets a miss, every
  /// endpoint within `max_range_m` gets a hit (a voxel that is both is treated as a hit). Rays
  /// longer than `max_range_m` are truncated and only clear space; a hit's ray clears only up to
  /// `free_space_margin_m` short of its end. As in octomap's discretized
  /// insertion, rays run to the centers of the endpoints' voxels and each voxel is updated once
  /// per scan. Non-finite points and points outside the octree's key range are skipped. An empty
  /// cloud changes nothing.
  /// @throws std::invalid_argument if the sensor origin is not finite.
  void insert_cloud(const PointList& points_m, const Eigen::Vector3d& sensor_origin_m);

  /// Free-space-only insertion: every voxel a ray from the sensor to one of `ray_ends_m` passes
  /// through gets a miss; the voxel of the end itself is not updated. For returns that are known
  /// not to be obstacles (the floor). Rays are truncated at `max_range_m`; they run to their end
  /// (no `free_space_margin_m`: they clear the noise returns of the floor just above it, which
  /// the margin keeps from the hits' rays); non-finite ends are skipped; a voxel crossed by
  /// several rays gets one miss.
  /// @throws std::invalid_argument if the sensor origin is not finite.
  void clear_rays(const PointList& ray_ends_m, const Eigen::Vector3d& sensor_origin_m);

  /// Marks the voxels containing the points as occupied with full confidence (clamp_max),
  /// without ray casting: for pre-built obstacle maps. Non-finite points are skipped.
  void insert_obstacles(const PointList& points_m);

  /// Replaces the map with an OctoMap binary (`.bt`) file. The file's resolution replaces
  /// `config().resolution_m`; probabilities stay as configured.
  /// @throws std::runtime_error naming the file and the reason (missing, empty, corrupt).
  void load_bt(const std::string& path);

  /// Writes the map as an OctoMap binary file.
  /// @throws std::runtime_error naming the file if it cannot be written.
  void save_bt(const std::string& path) const;

  /// The map in OctoMap's binary format (maximum-likelihood occupied / free per leaf), e.g. for a
  /// DDS message. Log-odds are not kept: a deserialized map holds clamp_max / clamp_min values.
  std::vector<uint8_t> serialize() const;

  /// Replaces the map with one produced by `serialize()` (or the bytes of a `.bt` file).
  /// `origin` names the source in error messages.
  /// @throws std::runtime_error if the bytes are not a valid OctoMap binary stream.
  void deserialize(const std::vector<uint8_t>& bytes, const std::string& origin = "bytes");

  /// Removes everything.
  void clear();

  /// Occupancy of the voxel containing p_m.
  Occupancy query(const Eigen::Vector3d& p_m) const;
  /// True if the voxel containing p_m is known and occupied.
  bool is_occupied(const Eigen::Vector3d& p_m) const { return query(p_m) == Occupancy::kOccupied; }
  /// P(occupied) of the voxel containing p_m, or NaN if unknown.
  double probability(const Eigen::Vector3d& p_m) const;

  /// Calls fn(center_m, edge_m) for every occupied leaf that intersects `box_m`; an empty box
  /// visits nothing. Pruned leaves are reported once, with their larger edge.
  void for_each_occupied_leaf(
      const Aabb& box_m, const std::function<void(const Eigen::Vector3d&, double)>& fn) const;
  /// Calls fn(center_m, edge_m) for every occupied leaf of the map.
  void for_each_occupied_leaf(const std::function<void(const Eigen::Vector3d&, double)>& fn) const;
  /// Centers of all occupied voxels at full resolution (pruned leaves expanded).
  PointList occupied_voxel_centers() const;
  /// For exploration: the voxels up to `height_m` above an occupied voxel become occupied until
  /// one below even odds (a ray passed there), so an obstacle seen from the side or from below
  /// is taken to go on upward until the sensor shows it does not. Returns how many it marked.
  size_t extend_obstacles_upward(double height_m);

  /// Number of occupied leaves (pruned leaves count once).
  std::size_t occupied_leaf_count() const;
  /// Bounding box of all known voxels [m]; empty for an empty map.
  Aabb known_bounds() const;

  /// Incremented on every change (insertion, load, deserialize, clear); starts at 0.
  uint64_t version() const { return version_; }
  /// The region touched by the last change, voxel-aligned [m]. After a load, deserialize or
  /// clear it covers the whole old and new map.
  const Aabb& last_update_box() const { return last_update_box_; }

  /// Current configuration (resolution follows the last loaded / deserialized map).
  const OccupancyMapConfig& config() const { return config_; }
  /// Leaf voxel edge [m].
  double resolution_m() const { return config_.resolution_m; }
  /// Read access for code that needs the octree itself (include <octomap/OcTree.h>).
  const octomap::OcTree& octree() const { return *tree_; }

 private:
  void apply_probabilities();
  void replace_from_bytes(const std::vector<uint8_t>& bytes, const std::string& origin);
  void bump(const Aabb& touched_m);

  OccupancyMapConfig config_;
  std::unique_ptr<octomap::OcTree> tree_;
  struct InsertBuffers;             ///< key sets and ray buffer of the ray insertions, reused
                                    ///< (occupancy_map.cpp)
  InsertBuffers& reused_buffers();  ///< made on first use
  std::unique_ptr<InsertBuffers> insert_buffers_;
  uint64_t version_{0};
  Aabb last_update_box_;
};

}  // namespace hyfcq::map
