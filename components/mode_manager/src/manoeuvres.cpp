#include "hyfcq/mode_manager/manoeuvres.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"

namespace hyfcq::mode_manager {
namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

Eigen::Vector2d rotate(const Eigen::Vector2d& v, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

/// Straight length and arc angle of a left loop (robot frame: start at the origin facing +x)
/// that ends facing `goal`; returns false if there is none. goal_distance is set on success.
bool left_loop(const Eigen::Vector2d& goal, double radius, double min_goal_distance,
               double* straight, double* arc, double* goal_distance) {
  const double reach_sq = radius * radius + min_goal_distance * min_goal_distance;
  // The turning circle's centre after a straight of L is (L, R). The goal can be put dead ahead
  // at distance d by an arc iff |goal - centre|² ≥ R² + d² (tangent from the goal to the circle).
  const Eigen::Vector2d centre0(0.0, radius);
  double L = 0.0;
  if ((goal - centre0).squaredNorm() < reach_sq) {
    const double dy = goal.y() - radius;
    L = goal.x() + std::sqrt(std::max(0.0, reach_sq - dy * dy));  // drive on until it fits
    L = std::max(L, 0.0);
  }
  const Eigen::Vector2d centre(L, radius);
  const Eigen::Vector2d v = goal - centre;
  const double dc = v.norm();
  if (!(dc > radius)) return false;
  // Tangent point q = centre + R u with u·v = R; moving counter-clockwise the tangent points
  // at the goal for u = v̂ rotated by -acos(R / dc).
  const Eigen::Vector2d u = rotate(v / dc, -std::acos(radius / dc));
  const Eigen::Vector2d u0(0.0, -1.0);  // radial direction at the start of the arc
  double phi = std::atan2(cross2(u0, u), u0.dot(u));
  if (phi < 0.0) phi += 2.0 * kPi;
  if (phi > 2.0 * kPi - 1e-9) phi = 0.0;
  *straight = L;
  *arc = phi;
  *goal_distance = std::sqrt(std::max(0.0, dc * dc - radius * radius));
  return true;
}

}  // namespace

// ---- SpeedProfile ------------------------------------------------------------------------------

double SpeedProfile::duration_s() const {
  if (!(length_m > 0.0)) return 0.0;
  const double v = max_speed_mps, a = max_acceleration_mps2;
  if (length_m <= v * v / a) return 2.0 * std::sqrt(length_m / a);  // triangular
  return 2.0 * v / a + (length_m - v * v / a) / v;
}

double SpeedProfile::distance_at(double t_s) const {
  const double total = duration_s();
  if (total <= 0.0 || t_s <= 0.0) return 0.0;
  if (t_s >= total) return length_m;
  const double a = max_acceleration_mps2;
  const double v_peak = std::min(max_speed_mps, std::sqrt(length_m * a));
  const double t_acc = v_peak / a;
  if (t_s <= t_acc) return 0.5 * a * t_s * t_s;
  const double t_dec_start = total - t_acc;
  if (t_s <= t_dec_start) return 0.5 * a * t_acc * t_acc + v_peak * (t_s - t_acc);
  const double left = total - t_s;
  return length_m - 0.5 * a * left * left;
}

double SpeedProfile::speed_at(double t_s) const {
  const double total = duration_s();
  if (total <= 0.0 || t_s <= 0.0 || t_s >= total) return 0.0;
  const double a = max_acceleration_mps2;
  const double v_peak = std::min(max_speed_mps, std::sqrt(length_m * a));
  return std::min({v_peak, a * t_s, a * (total - t_s)});
}

// ---- TurnAroundPath ----------------------------------------------------------------------------

Pose2d TurnAroundPath::pose_at(double s_m) const {
  const double s = std::clamp(s_m, 0.0, length_m());
  Eigen::Vector2d local;
  double heading;
  if (s <= straight_m) {
    local = {s, 0.0};
    heading = 0.0;
  } else {
    const double phi = (s - straight_m) / radius_m;
    local = {straight_m + radius_m * std::sin(phi), direction * radius_m * (1.0 - std::cos(phi))};
    heading = direction * phi;
  }
  return {start.position_m + rotate(local, start.yaw_rad), wrap_angle(start.yaw_rad + heading)};
}

double TurnAroundPath::curvature_at(double s_m) const {
  return s_m <= straight_m ? 0.0 : direction / radius_m;
}

std::vector<Eigen::Vector2d> TurnAroundPath::sample(double spacing_m) const {
  if (!(spacing_m > 0.0)) throw std::invalid_argument("TurnAroundPath::sample: spacing must be > 0");
  const double length = length_m();
  const int n = std::max(1, static_cast<int>(std::ceil(length / spacing_m)));
  std::vector<Eigen::Vector2d> points;
  points.reserve(n + 1);
  for (int i = 0; i <= n; ++i) points.push_back(pose_at(length * i / n).position_m);
  return points;
}

// ---- Turn-around -------------------------------------------------------------------------------

bool goal_needs_turn_around(const Pose2d& pose, const Eigen::Vector2d& goal_m,
                            const TurnAroundConfig& config) {
  const Eigen::Vector2d g = rotate(goal_m - pose.position_m, -pose.yaw_rad);
  const double r = config.radius_m;
  const bool behind = g.x() < 0.0 && g.norm() < config.trigger_distance_m;
  const bool inside_turning_circle = (g - Eigen::Vector2d(0.0, r)).norm() < r ||
                                     (g - Eigen::Vector2d(0.0, -r)).norm() < r;
  return behind || inside_turning_circle;
}

std::vector<TurnAroundPath> turn_around_candidates(const Pose2d& pose,
                                                   const Eigen::Vector2d& goal_m,
                                                   const TurnAroundConfig& config) {
  if (!(config.radius_m > 0.0) || !(config.min_goal_distance_m >= 0.0) ||
      !pose.position_m.allFinite() || !std::isfinite(pose.yaw_rad) || !goal_m.allFinite()) {
    return {};
  }
  const Eigen::Vector2d g = rotate(goal_m - pose.position_m, -pose.yaw_rad);
  std::vector<TurnAroundPath> out;
  for (int direction : {1, -1}) {
    // A right loop is the mirror image of a left loop to the mirrored goal.
    const Eigen::Vector2d mirrored(g.x(), direction * g.y());
    TurnAroundPath path;
    path.start = pose;
    path.direction = direction;
    path.radius_m = config.radius_m;
    if (left_loop(mirrored, config.radius_m, config.min_goal_distance_m, &path.straight_m,
                  &path.arc_rad, &path.goal_distance_m)) {
      out.push_back(path);
    }
  }
  std::sort(out.begin(), out.end(), [](const TurnAroundPath& a, const TurnAroundPath& b) {
    return a.length_m() < b.length_m();
  });
  return out;
}

std::optional<TurnAroundPath> final_approach_path(const Pose2d& pose, const Eigen::Vector2d& goal_m,
                                                  double min_radius_m, double max_distance_m) {
  if (!pose.position_m.allFinite() || !std::isfinite(pose.yaw_rad) || !goal_m.allFinite() ||
      !(min_radius_m > 0.0)) {
    return std::nullopt;
  }
  const Eigen::Vector2d g = rotate(goal_m - pose.position_m, -pose.yaw_rad);
  const double d = g.norm();
  if (d > max_distance_m || !(g.x() > 0.0)) return std::nullopt;
  TurnAroundPath path;
  path.start = pose;
  path.direction = g.y() >= 0.0 ? 1 : -1;
  path.goal_distance_m = 0.0;
  const double sin_bearing = std::abs(g.y()) / d;
  constexpr double kStraightSinBearing = 1e-6;  // below: a straight (radius ~1e6 d)
  if (sin_bearing < kStraightSinBearing) {
    path.radius_m = min_radius_m;
    path.straight_m = d;
    return path;
  }
  path.radius_m = d / (2.0 * sin_bearing);
  if (path.radius_m < min_radius_m) return std::nullopt;
  path.arc_rad = 2.0 * std::asin(sin_bearing);
  return path;
}

// ---- Polyline ----------------------------------------------------------------------------------

Polyline::Polyline(std::vector<Eigen::Vector3d> points) : points_(std::move(points)) {
  cumulative_m_.reserve(points_.size());
  double total = 0.0;
  for (size_t i = 0; i < points_.size(); ++i) {
    if (i > 0) total += (points_[i] - points_[i - 1]).norm();
    cumulative_m_.push_back(total);
  }
}

size_t Polyline::segment_at(double s_m) const {
  // First segment i (points i, i+1) whose end is at or beyond s.
  const auto it = std::lower_bound(cumulative_m_.begin() + 1, cumulative_m_.end(), s_m);
  const size_t end = std::min<size_t>(it - cumulative_m_.begin(), points_.size() - 1);
  return end - 1;
}

Eigen::Vector3d Polyline::point_at(double s_m) const {
  if (points_.empty()) return Eigen::Vector3d::Zero();
  if (points_.size() == 1 || s_m <= 0.0) return points_.front();
  if (s_m >= length_m()) return points_.back();
  const size_t i = segment_at(s_m);
  const double seg = cumulative_m_[i + 1] - cumulative_m_[i];
  const double f = seg > 0.0 ? (s_m - cumulative_m_[i]) / seg : 0.0;
  return points_[i] + f * (points_[i + 1] - points_[i]);
}

Eigen::Vector3d Polyline::direction_at(double s_m) const {
  if (points_.size() < 2) return Eigen::Vector3d::Zero();
  const size_t i = segment_at(std::clamp(s_m, 0.0, length_m()));
  const Eigen::Vector3d d = points_[i + 1] - points_[i];
  return d.norm() > 0.0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::Zero();
}

}  // namespace hyfcq::mode_manager
