#pragma once
/// @file Ray entry distances into the scenario's primitives, shared by Scenario::ray_cast and the
/// depth camera (which precomputes the per-frame terms): one arithmetic, so both give the same
/// bits. Pure, header-only.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace hyfcq {

/// Direction components with |value| below this are parallel to a slab / cap plane.
inline constexpr double kRayParallelEps = 1e-12;

/// Slab-method entry distance of a ray (unit direction dir, inv_dir = 1 / dir, inf on parallel
/// axes) into the box [min_rel, max_rel] given relative to the ray's origin: in
/// [0, max_range_m] (0 when the origin is inside), +inf when it misses within the range.
inline double ray_box_entry(const Eigen::Vector3d& min_rel, const Eigen::Vector3d& max_rel,
                            const Eigen::Vector3d& dir, const Eigen::Vector3d& inv_dir,
                            double max_range_m) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double t_near = 0.0;
  double t_far = max_range_m;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(dir[i]) < kRayParallelEps) {
      if (min_rel[i] > 0.0 || max_rel[i] < 0.0) return kInf;
      continue;
    }
    double t1 = min_rel[i] * inv_dir[i];
    double t2 = max_rel[i] * inv_dir[i];
    if (t1 > t2) std::swap(t1, t2);
    t_near = std::max(t_near, t1);
    t_far = std::min(t_far, t2);
    if (t_near > t_far) return kInf;
  }
  return t_near;
}

/// Entry distance of a ray from an origin outside a vertical cylinder (side and both caps):
/// axis_offset = origin x-y - the axis, radius_sq = r^2, offset_sq_minus_radius_sq =
/// |axis_offset|^2 - r^2, the cylinder between z_min_m and z_max_m, the origin at origin_z_m.
/// In [0, max_range_m], +inf when it misses within the range. The caller handles an origin
/// inside (distance 0).
inline double ray_cylinder_entry(const Eigen::Vector2d& axis_offset, double radius_sq,
                                 double offset_sq_minus_radius_sq, double z_min_m, double z_max_m,
                                 double origin_z_m, const Eigen::Vector3d& dir,
                                 double max_range_m) {
  const Eigen::Vector2d& m = axis_offset;
  double best = std::numeric_limits<double>::infinity();
  // Side surface: |m + t d_xy|^2 = r^2; the first root within the height is the nearer one.
  const double a = dir.x() * dir.x() + dir.y() * dir.y();
  if (a > kRayParallelEps) {
    const double b = m.x() * dir.x() + m.y() * dir.y();  // half of the linear coefficient
    const double disc = b * b - a * offset_sq_minus_radius_sq;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      for (const double t : {(-b - sq) / a, (-b + sq) / a}) {
        if (t < 0.0 || t > max_range_m) continue;
        const double z = origin_z_m + t * dir.z();
        if (z >= z_min_m && z <= z_max_m) {
          best = t;
          break;
        }
      }
    }
  }
  // Caps.
  if (std::abs(dir.z()) > kRayParallelEps) {
    for (const double z_cap : {z_min_m, z_max_m}) {
      const double t = (z_cap - origin_z_m) / dir.z();
      if (t < 0.0 || t > max_range_m || t >= best) continue;
      const Eigen::Vector2d xy = m + t * dir.head<2>();
      if (xy.squaredNorm() <= radius_sq) best = t;
    }
  }
  return best;
}

}  // namespace hyfcq
