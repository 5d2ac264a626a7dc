#pragma once
/// @file The mapper component: DDS glue around hyfcq_map.
///
/// Loads a pre-built map at start (`map_file`: PCD or OctoMap `.bt`; and/or `scenario_file`: the
/// obstacle surfaces of a scenario YAML), inserts live depth clouds (`depth_points`) by ray
/// casting, and publishes the versioned OctoMap binary on `map` (TRANSIENT_LOCAL: late joiners
/// get the latest), occupied voxel centres on `obstacle_cloud`, and counters on
/// `component_status`. All map logic lives in hyfcq_map; this class only validates inputs at the
/// boundary, counts what it rejects, and rate-limits the output.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hyfcq/map/occupancy_map.hpp"
#include "hyfcq/map/preprocess.hpp"
#include "hyfcq/map/types.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::mapper {

/// What the mapper has done so far (also published on `component_status`). Written only on the
/// component's callback group; read it from elsewhere only while the executor is stopped.
struct MapperCounters {
  uint64_t clouds_received{0};            ///< every depth cloud that reached the callback
  uint64_t clouds_inserted{0};            ///< clouds that went into the map
  uint64_t clouds_rejected_stale{0};      ///< stamp older than max_cloud_age_s
  uint64_t clouds_rejected_pose{0};       ///< pose flagged invalid, non-finite or not a unit quaternion
  uint64_t clouds_rejected_malformed{0};  ///< points_xyz_m size != 3 * point_count
  uint64_t points_dropped_nan{0};         ///< NaN / inf points dropped by preprocessing
  uint64_t points_dropped_range{0};       ///< points outside [min_range_m, max_range_m]
  uint64_t points_inserted{0};            ///< obstacle points ray-cast after down-sampling
  uint64_t floor_points{0};               ///< points at or below floor_height_m (rays clear only)
  uint64_t map_version{0};                ///< version of the last published map
  uint64_t map_bytes{0};                  ///< OctoMap binary size of the last published map [B]
  uint64_t occupied_leaves{0};            ///< occupied leaves of the last published map
  uint64_t map_publishes{0};              ///< map messages published
  uint64_t obstacle_cloud_publishes{0};   ///< obstacle clouds published
  int64_t last_map_publish_ns{-1};        ///< node clock just before the last map publish [ns]
  int64_t last_map_serialize_ns{0};       ///< wall time spent serializing the last map [ns]
};

/// Component "mapper". Parameters (ranges and units: `hyfcq component describe mapper`):
/// map_file, scenario_file, scenario_point_spacing_m, resolution_m, bounds_min_m, bounds_max_m,
/// prob_hit, prob_miss, clamp_min, clamp_max, occupancy_threshold, min_range_m, max_range_m,
/// voxel_leaf_m, floor_height_m, free_space_margin_m, publish_rate_hz, max_cloud_age_s,
/// viz_period_s, status_period_s. Relative file paths are relative to the process's working
/// directory.
class Mapper final : public runtime::Component {
 public:
  /// @throws std::runtime_error naming the file if a map or scenario file is missing, empty
  /// or corrupt; std::invalid_argument naming the parameter for inconsistent parameters.
  explicit Mapper(runtime::Node& node);

  const MapperCounters& counters() const { return counters_; }
  const map::OccupancyMap& occupancy_map() const { return map_; }

 private:
  void load_initial_map(const std::string& map_file, const std::string& scenario_file,
                        double spacing_m, const std::vector<double>& bounds_min_m,
                        const std::vector<double>& bounds_max_m);
  void on_cloud(const hyfcq_msgs::msg::PointCloud& cloud);
  void maybe_publish_map();
  void publish_map();
  void maybe_publish_obstacle_cloud();
  void publish_status();
  /// Logs the first rejection of a kind and then every power of ten, so a flood stays readable.
  void log_rejection(uint64_t count, const std::string& what);

  runtime::Node& node_;
  map::OccupancyMap map_;
  map::PreprocessConfig preprocess_;
  map::Aabb bounds_m_;
  int64_t max_cloud_age_ns_{0};
  /// Map header stamp: the oldest depth frame that changed it since the last publish (at start:
  /// the node clock).
  int64_t map_stamp_ns_{0};
  uint64_t published_version_{std::numeric_limits<uint64_t>::max()};
  uint64_t viz_version_{std::numeric_limits<uint64_t>::max()};
  uint32_t map_seq_{0};
  uint32_t viz_seq_{0};
  uint32_t status_seq_{0};
  uint64_t rejected_at_last_status_{0};
  MapperCounters counters_;

  runtime::Publisher<hyfcq_msgs::msg::OccupancyMap> map_pub_;
  runtime::Publisher<hyfcq_msgs::msg::PointCloud> obstacle_pub_;
  runtime::Publisher<hyfcq_msgs::msg::ComponentStatus> status_pub_;
  runtime::SubscriptionPtr<hyfcq_msgs::msg::PointCloud> cloud_sub_;
  runtime::TimerHandle map_timer_;
  runtime::TimerHandle viz_timer_;
  runtime::TimerHandle status_timer_;
};

}  // namespace hyfcq::mapper
