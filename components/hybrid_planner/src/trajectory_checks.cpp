#include "hyfcq/hybrid_planner/trajectory_checks.hpp"

#include <algorithm>

#include "hyfcq/common/angles.hpp"

namespace hyfcq::hybrid_planner {
namespace {

constexpr double kMinSpeedBoundMps = 0.05;

/// Upper bound of the speed from the velocity control points (convex hull property).
double speed_bound(const UniformBspline& s) {
  const auto& q = s.control_points();
  double v = 0.0;
  for (size_t i = 0; i + 1 < q.size(); ++i) v = std::max(v, (q[i + 1] - q[i]).norm() / s.knot_span_s());
  return std::max(v, kMinSpeedBoundMps);
}

bool on_ground(const HybridTrajectory& traj, double t) {
  return traj.mode_at(t) == SegmentMode::kGround &&
         traj.spline.position(t).z() < traj.z_threshold_m;
}

}  // namespace

double max_ground_curvature(const HybridTrajectory& traj, double chord_m) {
  const auto& s = traj.spline;
  if (s.empty()) return 0.0;
  const double T = s.duration_s();
  const double dt = std::min(0.25 * chord_m / speed_bound(s), T);
  const int n = std::max(1, static_cast<int>(std::ceil(T / dt)));
  double worst = 0.0;
  bool have_anchor = false;
  bool have_heading = false;
  Eigen::Vector2d anchor;
  double heading = 0.0;
  double previous = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double t = T * k / n;
    if (!on_ground(traj, t)) {
      have_anchor = false;
      have_heading = false;
      continue;
    }
    const Eigen::Vector2d p = s.position(t).head<2>();
    if (!have_anchor) {
      anchor = p;
      have_anchor = true;
      continue;
    }
    const Eigen::Vector2d chord = p - anchor;
    const double d = chord.norm();
    if (d < chord_m) continue;
    const double theta = std::atan2(chord.y(), chord.x());
    if (have_heading) {
      worst = std::max(worst, std::abs(angle_diff(theta, heading)) / (0.5 * (d + previous)));
    }
    heading = theta;
    previous = d;
    have_heading = true;
    anchor = p;
  }
  return worst;
}

TrajectoryMetrics evaluate_trajectory(const HybridTrajectory& traj, const EnvironmentQuery& env,
                                      double step_m) {
  TrajectoryMetrics m;
  const auto& s = traj.spline;
  if (s.empty()) return m;
  const double T = s.duration_s();
  const double dt = std::min(step_m / speed_bound(s), T);
  const int n = std::max(1, static_cast<int>(std::ceil(T / dt)));
  Eigen::Vector3d previous = s.position(0.0);
  for (int k = 0; k <= n; ++k) {
    const double t = T * k / n;
    const Eigen::Vector3d p = s.position(t);
    m.max_speed_mps = std::max(m.max_speed_mps, s.velocity(t).norm());
    m.max_acceleration_mps2 = std::max(m.max_acceleration_mps2, s.acceleration(t).norm());
    m.min_clearance_m = std::min(m.min_clearance_m, env.distance_m(p));
    if (m.collision_free && env.is_occupied(p)) {
      m.collision_free = false;
      m.first_collision_time_s = t;
    }
    const double ds = (p - previous).norm();
    (on_ground(traj, t) ? m.ground_length_m : m.air_length_m) += ds;
    previous = p;
  }
  m.max_ground_curvature_1pm = max_ground_curvature(traj);
  return m;
}

}  // namespace hyfcq::hybrid_planner
