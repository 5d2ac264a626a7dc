#pragma once
/// @file Small value types shared by the map library (no OctoMap, PCL or DDS headers).
#include <Eigen/Core>
#include <limits>
#include <vector>

namespace hyfcq::map {

/// A list of 3-D points [m], world frame (ENU-like, z up, ground at z = 0).
using PointList = std::vector<Eigen::Vector3f>;

/// Axis-aligned bounding box [m]. Default-constructed boxes are empty.
struct Aabb {
  Eigen::Vector3d min_m{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity())};
  Eigen::Vector3d max_m{Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};

  /// True if no point was ever added.
  bool empty() const { return (min_m.array() > max_m.array()).any(); }
  /// Grows the box to contain p_m.
  void extend(const Eigen::Vector3d& p_m) {
    min_m = min_m.cwiseMin(p_m);
    max_m = max_m.cwiseMax(p_m);
  }
  /// Grows the box to contain `other` (no-op if `other` is empty).
  void extend(const Aabb& other) {
    if (other.empty()) return;
    extend(other.min_m);
    extend(other.max_m);
  }
  /// Grows the box by margin_m on every side (no-op if empty).
  void pad(double margin_m) {
    if (empty()) return;
    min_m.array() -= margin_m;
    max_m.array() += margin_m;
  }
  /// True if p_m lies inside or on the border.
  bool contains(const Eigen::Vector3d& p_m) const {
    return (p_m.array() >= min_m.array()).all() && (p_m.array() <= max_m.array()).all();
  }
};

}  // namespace hyfcq::map
