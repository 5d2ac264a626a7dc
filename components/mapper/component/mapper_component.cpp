// mapper: pre-built map + live depth clouds -> versioned OctoMap on "map" (see mapper_component.hpp).
#include "mapper_component.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <utility>

#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/common/scenario.hpp"
#include "hyfcq/map/pcd_io.hpp"

namespace hyfcq::mapper {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;

namespace {

/// A cloud's sensor orientation must be a unit quaternion within this tolerance.
constexpr double kQuaternionNormTolerance = 0.1;
/// Default planning region when neither parameters nor a scenario give one [m].
const Eigen::Vector3d kDefaultBoundsMin{-10.0, -10.0, 0.0};
const Eigen::Vector3d kDefaultBoundsMax{10.0, 10.0, 3.0};

int64_t period_ns_of(double period_s) { return std::max<int64_t>(1, std::llround(period_s * 1e9)); }

/// Adds "(relative paths are resolved against ...)" to errors about a missing relative path,
/// since the runtime passes parameter values through unchanged.
[[noreturn]] void rethrow_with_path_hint(const std::string& path, const std::exception& e) {
  std::string message = e.what();
  std::error_code ec;
  if (std::filesystem::path(path).is_relative() && !std::filesystem::exists(path, ec)) {
    message += " (relative paths are resolved against the working directory " +
               std::filesystem::current_path(ec).string() + ")";
  }
  throw std::runtime_error(message);
}

Eigen::Vector3d vector3_of(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

}  // namespace

Mapper::Mapper(rt::Node& node) : node_(node) {
  rt::Parameters& p = node.params();
  const std::string map_file = p.declare_string(
      "map_file", "", "pre-built map loaded at start: .pcd (obstacle points) or .bt (OctoMap); "
                      "relative to the working directory; empty = none");
  const std::string scenario_file = p.declare_string(
      "scenario_file", "", "scenario YAML whose obstacle surfaces are inserted at start (after "
                           "map_file); relative to the working directory; empty = none");
  const double spacing_m = p.declare_double("scenario_point_spacing_m", 0.05, {0.005, 1.0}, "m",
                                            "surface sampling of scenario obstacles");
  map::OccupancyMapConfig cfg;
  p.bind("resolution_m", cfg.resolution_m, {0.01, 2.0}, "m",
         "leaf voxel edge (a .bt map_file sets its own)");
  const std::vector<double> bounds_min_m =
      p.declare_doubles("bounds_min_m", {}, {-1e4, 1e4}, "m",
                        "planning region min corner [x,y,z]; [] = scenario bounds or default");
  const std::vector<double> bounds_max_m =
      p.declare_doubles("bounds_max_m", {}, {-1e4, 1e4}, "m",
                        "planning region max corner [x,y,z]; [] = scenario bounds or default");
  p.bind("prob_hit", cfg.prob_hit, {0.5, 1.0}, "", "P(occupied | endpoint hit), in (0.5, 1)");
  p.bind("prob_miss", cfg.prob_miss, {0.0, 0.5}, "",
         "P(occupied | ray passed through), in (0, 0.5)");
  p.bind("clamp_min", cfg.clamp_min, {0.0, 1.0}, "", "lower clamping probability");
  p.bind("clamp_max", cfg.clamp_max, {0.0, 1.0}, "", "upper clamping probability");
  p.bind("occupancy_threshold", cfg.occupancy_threshold, {0.0, 1.0}, "", "occupied when P >= this");
  p.bind("min_range_m", preprocess_.min_range_m, {0.0, 100.0}, "m",
         "cloud points closer to the sensor are dropped");
  p.bind("max_range_m", preprocess_.max_range_m, {0.1, 100.0}, "m",
         "cloud points farther away are dropped; rays end here");
  cfg.max_range_m = preprocess_.max_range_m;
  cfg.free_space_margin_m = 0.3;
  p.bind("free_space_margin_m", cfg.free_space_margin_m, {0.0, 10.0}, "m",
         "a return's ray clears space only up to this short of it, so rays grazing a surface do "
         "not erode it; 0 = octomap's rule");
  p.bind("voxel_leaf_m", preprocess_.leaf_size_m, {0.0, 2.0}, "m",
         "VoxelGrid down-sampling leaf; 0 = off");
  // The world frame's z = 0 is the floor the robot starts on (the planner never treats it as an
  // obstacle). Returns from it are not obstacles; their rays still clear the space above it.
  preprocess_.floor_height_m = 0.1;
  p.bind("floor_height_m", preprocess_.floor_height_m, {-1e4, 1e4}, "m",
         "points at or below this height (world z) are floor returns: their rays clear space, "
         "they mark no obstacle; below the map (e.g. -1e4) = every return is an obstacle");
  const double publish_rate_hz = p.declare_double(
      "publish_rate_hz", 2.0, {0.01, 100.0}, "Hz", "maximum map publish rate (only on change)");
  const double max_cloud_age_s = p.declare_double(
      "max_cloud_age_s", 0.5, {0.001, 60.0}, "s", "clouds whose stamp is older are rejected");
  const double viz_period_s = p.declare_double(
      "viz_period_s", 2.0, {0.0, 3600.0}, "s", "obstacle_cloud period (only on change); 0 = off");
  const double status_period_s = p.declare_double("status_period_s", 1.0, {0.01, 60.0}, "s",
                                                  "component_status period");
  max_cloud_age_ns_ = period_ns_of(max_cloud_age_s);

  // Consistency checks the per-value ranges cannot express; the library names the field.
  try {
    map::validate(cfg);
    map::validate(preprocess_);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("inconsistent mapper parameters: ") + e.what());
  }
  if (bounds_min_m.size() != bounds_max_m.size() ||
      (!bounds_min_m.empty() && bounds_min_m.size() != 3)) {
    throw std::invalid_argument(
        "bounds_min_m and bounds_max_m must both be [] or both hold 3 values [x, y, z]");
  }
  map_ = map::OccupancyMap(cfg);

  load_initial_map(map_file, scenario_file, spacing_m, bounds_min_m, bounds_max_m);
  map_stamp_ns_ = node.now_ns();

  map_pub_ = node.create_publisher(rt::topics::kMap);
  obstacle_pub_ = node.create_publisher(rt::topics::kObstacleCloud);
  status_pub_ = node.create_publisher(rt::topics::kComponentStatus);
  cloud_sub_ = node.create_subscription(rt::topics::kDepthPoints,
                                        [this](const m::PointCloud& c) { on_cloud(c); });

  publish_map();  // once at start, so a late planner gets a map even if nothing ever changes
  map_timer_ = node.create_timer(period_ns_of(1.0 / publish_rate_hz), [this] { maybe_publish_map(); });
  if (viz_period_s > 0.0) {
    viz_timer_ = node.create_timer(period_ns_of(viz_period_s), [this] { maybe_publish_obstacle_cloud(); });
  }
  status_timer_ = node.create_timer(period_ns_of(status_period_s), [this] { publish_status(); });
}

void Mapper::load_initial_map(const std::string& map_file, const std::string& scenario_file,
                              double spacing_m, const std::vector<double>& bounds_min_m,
                              const std::vector<double>& bounds_max_m) {
  if (!map_file.empty()) {
    try {
      const map::MapFileInfo info = map::load_map_file(map_file, map_);
      node_.logger().info("map_file {}: {} points, {} occupied leaves, resolution {} m", map_file,
                          info.point_count, info.occupied_leaf_count, map_.resolution_m());
    } catch (const std::exception& e) {
      rethrow_with_path_hint(map_file, e);
    }
  }
  std::optional<Scenario> scenario;
  if (!scenario_file.empty()) {
    try {
      scenario = load_scenario(scenario_file);
    } catch (const std::exception& e) {
      rethrow_with_path_hint(scenario_file, e);
    }
    const std::vector<Eigen::Vector3f> points = scenario->solid_points(spacing_m);  // solid, not hollow
    map_.insert_obstacles(points);
    node_.logger().info("scenario_file {} ('{}'): {} boxes, {} cylinders, {} solid points, {} "
                        "occupied leaves",
                        scenario_file, scenario->name, scenario->boxes.size(),
                        scenario->cylinders.size(), points.size(), map_.occupied_leaf_count());
    if (points.empty()) node_.logger().warn("scenario {} has no obstacles", scenario_file);
  }
  if (!bounds_min_m.empty()) {
    bounds_m_.min_m = vector3_of(bounds_min_m);
    bounds_m_.max_m = vector3_of(bounds_max_m);
    if ((bounds_m_.min_m.array() >= bounds_m_.max_m.array()).any()) {
      throw std::invalid_argument("bounds_min_m must be below bounds_max_m on every axis");
    }
  } else if (scenario) {
    bounds_m_.min_m = scenario->bounds_min_m;
    bounds_m_.max_m = scenario->bounds_max_m;
  } else {
    bounds_m_.min_m = kDefaultBoundsMin;
    bounds_m_.max_m = kDefaultBoundsMax;
  }
}

void Mapper::on_cloud(const m::PointCloud& cloud) {
  ++counters_.clouds_received;
  const double q_norm = to_eigen(cloud.sensor_orientation()).norm();
  if (!cloud.sensor_pose_valid() || !is_finite(cloud.sensor_position_m()) ||
      !is_finite(cloud.sensor_orientation()) ||
      !(std::abs(q_norm - 1.0) <= kQuaternionNormTolerance)) {
    log_rejection(++counters_.clouds_rejected_pose,
                  "cloud rejected: sensor pose invalid, non-finite or not a unit quaternion");
    return;
  }
  const int64_t age_ns = node_.now_ns() - cloud.header().stamp_ns();
  if (age_ns > max_cloud_age_ns_) {
    log_rejection(++counters_.clouds_rejected_stale,
                  "cloud rejected: stamp " + std::to_string(cloud.header().stamp_ns()) + " ns is " +
                      std::to_string(age_ns / 1e9) + " s old (limit " +
                      std::to_string(max_cloud_age_ns_ / 1e9) + " s)");
    return;
  }
  const std::vector<float>& xyz = cloud.points_xyz_m();
  if (xyz.size() != 3u * static_cast<std::size_t>(cloud.point_count())) {
    log_rejection(++counters_.clouds_rejected_malformed,
                  "cloud rejected: " + std::to_string(xyz.size()) + " coordinates for point_count " +
                      std::to_string(cloud.point_count()));
    return;
  }
  map::PointList points;
  points.reserve(cloud.point_count());
  for (std::size_t i = 0; i + 2 < xyz.size(); i += 3) points.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);

  const Eigen::Vector3d origin_m = to_eigen(cloud.sensor_position_m());
  const map::PreprocessResult kept = map::preprocess_cloud(points, origin_m, preprocess_);
  counters_.points_dropped_nan += kept.non_finite_count;
  counters_.points_dropped_range += kept.too_close_count + kept.too_far_count;
  const uint64_t version_before = map_.version();
  map_.clear_rays(kept.floor_points_m, origin_m);
  map_.insert_cloud(kept.points_m, origin_m);
  ++counters_.clouds_inserted;
  counters_.points_inserted += kept.points_m.size();
  counters_.floor_points += kept.floor_points_m.size();
  // The map's stamp is the oldest frame not yet in a published map (the first change since the
  // last publish): now - stamp is the longest any observation in the next map message waited.
  if (map_.version() != version_before && version_before == published_version_) {
    map_stamp_ns_ = cloud.header().stamp_ns();
  }
}

void Mapper::maybe_publish_map() {
  if (map_.version() != published_version_) publish_map();
}

void Mapper::publish_map() {
  m::OccupancyMap msg;
  msg.header(make_header(map_stamp_ns_, map_seq_++, "world"));
  msg.version(map_.version());
  msg.resolution_m(map_.resolution_m());
  msg.bounds_min_m(to_msg(bounds_m_.min_m));
  msg.bounds_max_m(to_msg(bounds_m_.max_m));
  msg.occupied_leaf_count(static_cast<uint32_t>(
      std::min<std::size_t>(map_.occupied_leaf_count(), std::numeric_limits<uint32_t>::max())));
  const int64_t t0 = rt::steady_now_ns();
  msg.octomap_binary(map_.serialize());
  counters_.last_map_serialize_ns = rt::steady_now_ns() - t0;

  published_version_ = map_.version();
  counters_.map_version = published_version_;
  counters_.map_bytes = msg.octomap_binary().size();
  counters_.occupied_leaves = msg.occupied_leaf_count();
  ++counters_.map_publishes;
  node_.logger().debug("map v{}: {} B, {} occupied leaves", published_version_,
                       counters_.map_bytes, msg.occupied_leaf_count());
  counters_.last_map_publish_ns = node_.now_ns();
  map_pub_.publish(std::move(msg));
}

void Mapper::maybe_publish_obstacle_cloud() {
  if (map_.version() == viz_version_) return;
  viz_version_ = map_.version();
  const map::PointList centers = map_.occupied_voxel_centers();
  m::PointCloud msg;
  msg.header(make_header(map_stamp_ns_, viz_seq_++, "world"));
  msg.sensor_pose_valid(false);  // a map view, not a sensor scan
  msg.sensor_orientation().w(1.0);
  msg.point_count(static_cast<uint32_t>(centers.size()));
  std::vector<float>& xyz = msg.points_xyz_m();
  xyz.reserve(3 * centers.size());
  for (const auto& c : centers) {
    xyz.push_back(c.x());
    xyz.push_back(c.y());
    xyz.push_back(c.z());
  }
  ++counters_.obstacle_cloud_publishes;
  obstacle_pub_.publish(std::move(msg));
}

void Mapper::publish_status() {
  const MapperCounters& c = counters_;
  const uint64_t rejected =
      c.clouds_rejected_stale + c.clouds_rejected_pose + c.clouds_rejected_malformed;
  const bool new_rejections = rejected != rejected_at_last_status_;
  rejected_at_last_status_ = rejected;

  m::ComponentStatus status;
  status.header(make_header(node_.now_ns(), status_seq_++));
  status.component_name(node_.name());
  status.level(new_rejections ? m::COMPONENT_LEVEL_WARN : m::COMPONENT_LEVEL_OK);
  status.message("map v" + std::to_string(c.map_version) + ", " + std::to_string(c.map_bytes) +
                 " B; " + std::to_string(c.clouds_inserted) + " clouds inserted, " +
                 std::to_string(rejected) + " rejected" +
                 (new_rejections ? " (new rejections since the last status)" : ""));
  status.counter_names({"clouds_received", "clouds_inserted", "clouds_rejected_stale",
                        "clouds_rejected_pose", "clouds_rejected_malformed", "points_dropped_nan",
                        "points_dropped_range", "points_inserted", "floor_points", "map_version",
                        "map_bytes", "map_publishes", "occupied_leaves"});
  status.counter_values({c.clouds_received, c.clouds_inserted, c.clouds_rejected_stale,
                         c.clouds_rejected_pose, c.clouds_rejected_malformed, c.points_dropped_nan,
                         c.points_dropped_range, c.points_inserted, c.floor_points, c.map_version,
                         c.map_bytes, c.map_publishes, c.occupied_leaves});
  status_pub_.publish(std::move(status));
}

void Mapper::log_rejection(uint64_t count, const std::string& what) {
  uint64_t p = 1;
  while (p < count && p <= std::numeric_limits<uint64_t>::max() / 10) p *= 10;
  if (p == count) node_.logger().warn("{} [{} so far]", what, count);
}

}  // namespace hyfcq::mapper

HYFCQ_REGISTER_COMPONENT(hyfcq::mapper::Mapper, "mapper")
