#pragma once
/// @file Uniform cubic B-spline in 3-D, the trajectory representation shared by the planner,
/// the mode manager and the tools. No DDS headers.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace hyfcq {

/// Uniform cubic (degree 3) B-spline p(t), t in [0, duration()], with N >= 4 control points
/// and knot span dt. It has N - 3 segments; segment k covers t in [k*dt, (k+1)*dt).
class UniformBspline {
 public:
  static constexpr int kDegree = 3;

  UniformBspline() = default;
  /// @throws std::invalid_argument if fewer than 4 control points, dt <= 0 or non-finite input.
  UniformBspline(std::vector<Eigen::Vector3d> control_points, double knot_span_s);

  const std::vector<Eigen::Vector3d>& control_points() const { return control_points_; }
  double knot_span_s() const { return knot_span_s_; }
  int segment_count() const { return static_cast<int>(control_points_.size()) - kDegree; }
  double duration_s() const { return segment_count() * knot_span_s_; }
  bool empty() const { return control_points_.empty(); }

  /// Position [m] at time t [s] (clamped to [0, duration]).
  Eigen::Vector3d position(double t_s) const { return evaluate(t_s, 0); }
  Eigen::Vector3d velocity(double t_s) const { return evaluate(t_s, 1); }
  Eigen::Vector3d acceleration(double t_s) const { return evaluate(t_s, 2); }
  Eigen::Vector3d jerk(double t_s) const { return evaluate(t_s, 3); }
  /// Derivative of order 0..3 at t (clamped).
  Eigen::Vector3d evaluate(double t_s, int derivative_order) const;
  /// Segment index containing t (clamped to [0, segment_count()-1]).
  int segment_at(double t_s) const;

  /// Control points that yield a spline interpolating `points` (sampled every dt) with the
  /// given start/end velocity and acceleration (Fast-Planner's parameterization, least squares).
  static UniformBspline fit(const std::vector<Eigen::Vector3d>& points, double knot_span_s,
                            const Eigen::Vector3d& start_velocity,
                            const Eigen::Vector3d& end_velocity,
                            const Eigen::Vector3d& start_acceleration,
                            const Eigen::Vector3d& end_acceleration);

 private:
  std::vector<Eigen::Vector3d> control_points_;
  double knot_span_s_{0.0};
};

/// Locomotion mode of a trajectory segment.
enum class SegmentMode : uint8_t { kGround = 0, kAir = 1 };

/// A planned hybrid trajectory: a B-spline that starts at an absolute time, and the mode of
/// each segment (ground when the segment's height is below z_threshold, as in the paper).
struct HybridTrajectory {
  int64_t start_time_ns{0};
  UniformBspline spline;
  std::vector<SegmentMode> segment_modes;  ///< one per spline segment
  double z_threshold_m{0.2};

  double end_time_s() const { return spline.duration_s(); }
  /// Mode of the segment active at trajectory time t [s].
  SegmentMode mode_at(double t_s) const;
  /// Recomputes segment_modes from the spline: air if the segment's sampled height reaches
  /// z_threshold, else ground.
  void classify_segments();
};

}  // namespace hyfcq
