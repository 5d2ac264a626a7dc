#pragma once
/// @file Analytic ground references of the paper's tracking experiments (Sect. VI, Table II):
/// a circle and a lemniscate of Gerono, p(u) with u advancing at du/dt = w(t): a raised-cosine
/// ramp up to w_max, cruise, a raised-cosine ramp down to rest. w_max = v_max / max_u |p'(u)|,
/// so v_max is the peak speed (the paper's "maximum velocity limit"): constant speed on the
/// circle; on the lemniscate the classic harmonic timing, fastest at the crossing and slower in
/// the tight turns (a constant 1 m/s would need 2.3 rad/s of yaw rate there, more than a
/// crawler turns). The curve starts at the start pose along the start heading. Pure, no DDS.
///
/// Lead-in (lead_in_m > 0), as an experimenter runs such a test: the robot starts at rest on a
/// straight line tangent to the curve, the reference accelerates along it (raised-cosine speed
/// ramp over 2 lead_in_m / v) and enters the curve at its start speed, travels the curve at the
/// constant parameter rate w_max (no ramps on the curve), then leaves along the end tangent and
/// ramps down to rest within another lead_in_m. `in_curve` marks the samples on the curve
/// proper: the part that the tracking metrics judge. With lead_in_m = 0 the ramps are on the
/// curve (ramp_s) and in_curve equals moving.
///
/// shape "random" (held-out references that were never used for tuning): an open curve of arc
/// length length_m whose curvature is a seeded constant plus three sinusoids of arc length,
/// kappa(s) = a_0 + sum_k a_k sin(w_k s + phi_k) (it weaves and loops), scaled so that its peak on the curve is 70-100 % of
/// max_curvature_1pm: bounded by construction, heading and curvature continuous (C2); the
/// heading is the closed-form integral of kappa, the position its numerical integral. Travelled
/// once (laps = 1) at constant speed v_max_mps. Same seed, same curve on every platform.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace hyfcq::experiments {

struct CurveConfig {
  std::string shape{"circle"};   ///< circle | lemniscate | random
  double radius_m{1.2};          ///< circle radius
  double length_m{3.6};          ///< lemniscate extent along its long axis; random: arc length
  double width_m{1.4};           ///< lemniscate extent across
  double v_max_mps{0.8};         ///< peak speed
  double ramp_s{2.0};            ///< duration of each speed ramp (up and down)
  double laps{1.0};              ///< how many times the closed curve is travelled
  double start_time_s{3.0};      ///< reference starts moving at this time (before: at rest)
  double lead_in_m{0.0};         ///< straight lead-in / lead-out length; 0 = ramps on the curve
  Eigen::Vector2d start_xy_m{Eigen::Vector2d::Zero()};
  double start_yaw_rad{0.0};
  uint64_t seed{1};                ///< random: the curve's seed
  /// random: bound on |curvature|. 1.0 1/m = half the crawler's 1 / R_min (R_min 0.5 m, paper
  /// Sect. II; a margin of 2 for the tracker's lag).
  double max_curvature_1pm{1.0};
  /// Empty if consistent, else what is wrong.
  std::string validate() const;
};

/// A reference sample: position (z = 0), velocity, yaw along the curve.
struct ReferenceSample {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  double yaw_rad{0.0};
  double speed_mps{0.0};
  bool moving{false};    ///< inside [start_time, end_time]
  bool in_curve{false};  ///< on the curve proper (not on the lead-in / lead-out) and moving
};

class ReferenceCurve {
 public:
  /// @throws std::invalid_argument if config.validate() is not empty.
  explicit ReferenceCurve(const CurveConfig& config);

  /// Reference at time t [s] (same clock as start_time_s).
  ReferenceSample sample(double t_s) const;
  /// Curve parameter u at time t (0 at rest before the start, 2 pi laps at the end).
  double parameter(double t_s) const;
  /// Parameter rate du/dt at time t [rad/s].
  double parameter_rate(double t_s) const;
  double perimeter_m() const { return perimeter_m_; }
  /// random: the curvature at arc length s [1/m] (0 for the analytic shapes).
  double curvature_1pm(double s_m) const;
  double total_distance_m() const { return perimeter_m_ * config_.laps; }
  /// The reference moves from start_time_s() to end_time_s() (lead-in and lead-out included).
  double start_time_s() const { return config_.start_time_s; }
  double end_time_s() const { return config_.start_time_s + duration_s_; }
  /// The curve proper is travelled from curve_start_time_s() to curve_end_time_s().
  double curve_start_time_s() const { return config_.start_time_s + lead_s_; }
  double curve_end_time_s() const { return config_.start_time_s + lead_s_ + curve_s_; }
  const CurveConfig& config() const { return config_; }

 private:
  /// Curve point and derivative in its local frame at parameter u in [0, 2 pi).
  void local(double u, Eigen::Vector2d& p, Eigen::Vector2d& dp) const;
  /// Curve point / derivative in the world frame.
  void world(double u, Eigen::Vector2d& p, Eigen::Vector2d& dp) const;
  /// random: heading at arc length s (0 at s = 0) and position in the local frame.
  double random_heading(double s_m) const;
  Eigen::Vector2d random_position(double s_m) const;
  /// random: p0 (at s0) integrated along the curve to s1.
  Eigen::Vector2d random_step(const Eigen::Vector2d& p0, double s0_m, double s1_m) const;
  void make_random();
  struct Wave {
    double amplitude_1pm, wavenumber_radpm, phase_rad;
  };
  std::vector<Wave> waves_;                ///< random: curvature terms
  double bias_1pm_{0.0};                   ///< random: constant curvature term
  std::vector<Eigen::Vector2d> positions_;  ///< random: local position every kRandomStepM
  CurveConfig config_;
  double ramp_s_{0.0};      ///< effective ramp (shortened if the path is short)
  double cruise_s_{0.0};
  double w_peak_{0.0};      ///< cruise du/dt
  double total_u_{0.0};     ///< 2 pi laps
  double duration_s_{0.0};   ///< lead-in + curve + lead-out
  double lead_s_{0.0};       ///< duration of the lead-in (= lead-out); 0 without one
  double curve_s_{0.0};      ///< time on the curve proper
  double lead_in_speed_mps_{0.0}, lead_out_speed_mps_{0.0};  ///< speeds at the junctions
  double perimeter_m_{0.0};
  Eigen::Matrix2d rotation_{Eigen::Matrix2d::Identity()};  ///< local -> world
  Eigen::Vector2d offset_{Eigen::Vector2d::Zero()};
};

/// Smallest signed difference a - b wrapped to (-pi, pi].
double wrap_angle(double a_rad);

/// Portable seeded generator (splitmix64, Steele et al. 2014): the same numbers on every
/// platform and standard library, unlike std::uniform_real_distribution.
class SeededRandom {
 public:
  explicit SeededRandom(uint64_t seed) : state_(seed) {}
  uint64_t next();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi);

 private:
  uint64_t state_;
};

}  // namespace hyfcq::experiments
