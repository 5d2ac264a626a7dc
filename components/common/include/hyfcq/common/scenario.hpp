#pragma once
/// @file Scenario description: obstacles, map bounds, start pose and goals. One source of truth
/// shared by vehicle_sim (collisions, depth camera), the mapper (obstacle point clouds) and the
/// planner tests. Loaded from config/scenarios/*.yaml. No DDS headers.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hyfcq {

/// Axis-aligned box obstacle [m], world frame (ENU-like, z up, ground at z = 0).
struct BoxObstacle {
  Eigen::Vector3d min_corner_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d max_corner_m{Eigen::Vector3d::Zero()};
};

/// Vertical cylinder obstacle standing on z_min [m].
struct CylinderObstacle {
  Eigen::Vector2d center_xy_m{Eigen::Vector2d::Zero()};
  double radius_m{0.1};
  double z_min_m{0.0};
  double z_max_m{1.0};
};

/// A box that is not there at the start and appears at `at_s` (simulated seconds since the
/// simulation started): a door that closes, a box dropped on the path. A pre-built map of the
/// scenario does not hold it.
struct AppearingBox {
  double at_s{0.0};
  BoxObstacle box;
};

/// Planar start pose on the ground.
struct StartPose {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  double yaw_rad{0.0};
};

/// A scenario: what the world looks like and what the robot is asked to do.
struct Scenario {
  std::string name;
  std::string description;
  Eigen::Vector3d bounds_min_m{-10.0, -10.0, 0.0};  ///< map region
  Eigen::Vector3d bounds_max_m{10.0, 10.0, 3.0};
  std::vector<BoxObstacle> boxes;
  std::vector<CylinderObstacle> cylinders;
  StartPose start;
  std::vector<Eigen::Vector3d> goals_m;  ///< visited in order
  std::vector<AppearingBox> appearing_boxes;  ///< not in `boxes` until they appear (at_s)

  /// The obstacles present at `t_s`: `boxes` plus every appearing box with at_s <= t_s.
  Scenario at_time(double t_s) const;

  /// Signed distance [m] from p to the nearest obstacle surface (negative inside). The ground
  /// plane is not an obstacle. +inf when there are no obstacles.
  double obstacle_distance(const Eigen::Vector3d& p_m) const;
  /// True if a sphere of radius r around p touches an obstacle.
  bool collides(const Eigen::Vector3d& p_m, double radius_m) const;
  /// Distance along a unit ray to the first obstacle or the ground plane (z = 0), if any hit
  /// lies within max_range.
  std::optional<double> ray_cast(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& unit_dir,
                                 double max_range_m) const;
  /// Points on obstacle surfaces spaced about `spacing_m` apart (for PCD maps).
  std::vector<Eigen::Vector3f> surface_points(double spacing_m) const;
  /// Points filling the obstacles' volumes on a `spacing_m` grid, plus their surfaces: a map
  /// built from them has solid obstacles (a goal inside one is occupied, not enclosed free space).
  std::vector<Eigen::Vector3f> solid_points(double spacing_m) const;
  bool inside_bounds(const Eigen::Vector3d& p_m) const;
};

/// Loads a scenario YAML. @throws std::runtime_error naming the file and the bad key.
Scenario load_scenario(const std::string& path);
/// Parses a scenario from YAML text; `origin` names the source in error messages.
Scenario parse_scenario(const std::string& yaml_text, const std::string& origin);

/// Options for the seeded random field of low (crawlable-around, fly-over) and tall obstacles.
struct RandomFieldOptions {
  uint64_t seed{1};
  double size_xy_m{20.0};
  int low_obstacle_count{25};
  int tall_obstacle_count{15};
  double low_height_m{0.5};
  double tall_height_m{2.5};
  double keep_clear_radius_m{1.0};  ///< around start and goal
};
/// Generates the random field scenario deterministically from the seed.
Scenario generate_random_field(const RandomFieldOptions& options);

}  // namespace hyfcq
