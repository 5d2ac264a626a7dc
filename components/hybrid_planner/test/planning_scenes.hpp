#pragma once
/// @file Synthetic scenes shared by the planning tests and planner_bench (built in code; the
/// benchmark prefers config/scenarios/*.yaml when the scenario loader exists).
#include <random>
#include <string>
#include <vector>

#include "hyfcq/common/scenario.hpp"

namespace hyfcq::hybrid_planner::scenes {

inline BoxObstacle box(double x0, double y0, double z0, double x1, double y1, double z1) {
  BoxObstacle b;
  b.min_corner_m = {x0, y0, z0};
  b.max_corner_m = {x1, y1, z1};
  return b;
}

/// A scene without obstacles: `name`, the map region [bounds_min_m, bounds_max_m], the start
/// position (yaw 0) and the one goal; the scene builders below add the obstacles.
inline Scenario open_scene(const std::string& name, const Eigen::Vector3d& bounds_min_m,
                           const Eigen::Vector3d& bounds_max_m, const Eigen::Vector3d& start_m,
                           const Eigen::Vector3d& goal_m) {
  Scenario s;
  s.name = name;
  s.bounds_min_m = bounds_min_m;
  s.bounds_max_m = bounds_max_m;
  s.start.position_m = start_m;
  s.goals_m.push_back(goal_m);
  return s;
}

/// Paper scene 1: a block that can be driven around, then a long tall wall across the whole map
/// (only flyable over), goal behind the wall.
inline Scenario block_and_wall() {
  Scenario s = open_scene("block_and_wall", {-2.0, -4.0, 0.0}, {12.0, 4.0, 3.0}, {0.0, 0.0, 0.0},
                          {9.0, 0.0, 0.0});
  s.boxes.push_back(box(2.0, -0.5, 0.0, 3.0, 0.5, 1.0));    // block
  s.boxes.push_back(box(5.5, -4.0, 0.0, 5.8, 4.0, 1.5));    // wall across the map
  return s;
}

/// Paper scene 2: two channels separated by a tall wall, each blocked by a low block further on
/// (flyable), goal past both.
inline Scenario two_channels() {
  Scenario s = open_scene("two_channels", {-2.0, -3.0, 0.0}, {12.0, 3.0, 3.0}, {0.0, -1.2, 0.0},
                          {10.5, 1.2, 0.0});
  s.boxes.push_back(box(-2.0, 2.5, 0.0, 12.0, 3.0, 3.0));    // outer wall (left)
  s.boxes.push_back(box(-2.0, -3.0, 0.0, 12.0, -2.5, 3.0));  // outer wall (right)
  s.boxes.push_back(box(1.0, -0.1, 0.0, 9.0, 0.1, 3.0));     // divider, full height
  s.boxes.push_back(box(4.0, 0.1, 0.0, 4.6, 2.5, 1.0));      // block in the left channel
  s.boxes.push_back(box(6.0, -2.5, 0.0, 6.6, -0.1, 1.0));    // block in the right channel
  return s;
}

/// Seeded 20 m x 20 m field of low boxes (drive around or fly over) and tall cylinders.
inline Scenario random_field(uint64_t seed, int low_count = 25, int tall_count = 15) {
  Scenario s = open_scene("random_field", {-10.0, -10.0, 0.0}, {10.0, 10.0, 3.5}, {-9.0, -9.0, 0.0},
                          {9.0, 9.0, 0.0});
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(-8.5, 8.5);
  std::uniform_real_distribution<double> size(0.4, 1.2);
  std::uniform_real_distribution<double> radius(0.2, 0.5);
  for (int i = 0; i < low_count; ++i) {
    const double x = pos(rng), y = pos(rng), sx = size(rng), sy = size(rng);
    s.boxes.push_back(box(x - sx / 2, y - sy / 2, 0.0, x + sx / 2, y + sy / 2, 0.6));
  }
  for (int i = 0; i < tall_count; ++i) {
    CylinderObstacle c;
    c.center_xy_m = {pos(rng), pos(rng)};
    c.radius_m = radius(rng);
    c.z_min_m = 0.0;
    c.z_max_m = 2.5;
    s.cylinders.push_back(c);
  }
  return s;
}

}  // namespace hyfcq::hybrid_planner::scenes
