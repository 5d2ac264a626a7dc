#pragma once
/// @file Terrestrial trajectory tracking law of the paper (Sect. V-A, "Yaw Rate Control" and
/// "Adaptive Throttle Control"). Pure library: no DDS headers, no clocks, no state.
///
/// In crawling mode the flight autopilot is re-used: the collective throttle F_thr drives the
/// robot forward and the body yaw rate steers it. The law is
///
///   p_e     = p_d - p̂                                   (x-y only)
///   ψ_d^e   = wrap(ψ_d - ψ̂)
///   ψ_p^e   = wrap(atan2(p_e,y, p_e,x) - ψ̂)
///   ψ̇       = K_y (λ_d ψ_d^e + λ_p ψ_p^e),  λ_d + λ_p = 1,  |ψ̇| ≤ yaw_rate_max
///   V_t     = ‖v_d + K_p p_e‖                             (x-y only)
///   F_thr   = K_thr (V_t - speed_offset) / speed_per_throttle,  clamped to [0, throttle_max]
///
/// with the paper's V = 6.838 F_thr + 0.0016 and F_thr ≤ 0.2.
///
/// Weight schedule (the paper says only "large error → larger λ_p"; this is our definition):
///   ‖p_e‖ ≤ position_deadband_m                  → λ_p = 0          (ψ_p^e ignored)
///   deadband < ‖p_e‖ ≤ position_error_threshold_m → λ_p = lambda_p_small_error
///   ‖p_e‖ > position_error_threshold_m           → λ_p = lambda_p_large_error
/// Each step can optionally be smoothed by a linear ramp of width weight_blend_width_m that
/// starts at the switching point (0 = the hard switch described above, the default).
///
/// Addition, not in the paper — small overshoot: while deadband < ‖p_e‖ ≤ threshold and the
/// bearing of p_e is behind the robot (|ψ_p^e| > π/2), ψ_p^e is ignored (λ_p = 0). The crawler
/// cannot reverse, so a robot that coasted a few centimetres past a stop point (or ran slightly
/// ahead of a moving setpoint) must not spin round; it waits (throttle falls through V_t) for
/// the setpoint instead. Errors beyond the threshold still turn it around. Switch:
/// ignore_small_error_behind.
///
/// Addition, not in the paper — turn-around: the robot can only drive forward, so the throttle
/// is scaled by a factor that is 1 while the heading error e_h = wrap(atan2(u_y, u_x) - ψ̂) of
/// the commanded velocity u = v_d + K_p p_e is below turn_throttle_full_rad, falls linearly to 0
/// at turn_throttle_zero_rad, and stays 0 beyond. A goal behind the robot therefore makes it
/// turn (nearly) in place before it drives. Setting both angles to ≥ π disables the addition.
#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace hyfcq::ground_control {

/// Parameters of the terrestrial law. Defaults: the paper's map and cap; gains are ours.
struct Config {
  double yaw_gain_k_y{2.0};              ///< K_y [1/s]
  double position_gain_k_p{1.0};         ///< K_p in V_t [1/s]
  double throttle_gain_k_thr{1.0};       ///< K_thr [-]
  double speed_per_throttle_mps{6.838};  ///< slope of V = a·F_thr + b [m/s per unit throttle]
  double speed_offset_mps{0.0016};       ///< offset b of that map [m/s]
  double throttle_max{0.2};              ///< cap on F_thr in crawling [0..1]
  double yaw_rate_max_radps{2.0};        ///< |ψ̇| limit [rad/s]

  double position_deadband_m{0.02};         ///< below: ψ_p^e ignored (λ_p = 0) [m]
  double position_error_threshold_m{0.15};  ///< switch between the two weight sets [m]
  double lambda_p_small_error{0.3};         ///< λ_p for deadband < ‖p_e‖ ≤ threshold [0..1]
  double lambda_p_large_error{0.8};         ///< λ_p for ‖p_e‖ > threshold [0..1]
  double weight_blend_width_m{0.0};         ///< ramp width at each switch; 0 = hard switch [m]
  bool ignore_small_error_behind{true};     ///< small-overshoot addition (see above)

  double turn_throttle_full_rad{0.6};  ///< heading error up to which throttle is unscaled [rad]
  double turn_throttle_zero_rad{1.5};  ///< heading error from which throttle is 0 [rad]

  /// Empty string if the configuration is usable, else a description of the first problem.
  std::string validate() const;
};

/// Desired ground state, world frame (ENU-like, z up). Only x-y of p and v are used.
struct Setpoint {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  double yaw_rad{0.0};
};

/// Estimated ground state, world frame. Only x-y of p and v are used (v̂ is not used by the law
/// but is validated so a broken estimator is caught).
struct State {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  double yaw_rad{0.0};
};

enum class Status : uint8_t {
  kOk = 0,
  kNonFiniteSetpoint,  ///< NaN/Inf in the setpoint; output is zero
  kNonFiniteState,     ///< NaN/Inf in the state; output is zero
};

const char* to_string(Status status);

/// Command for the autopilot: collective throttle + body rates (FLU). In crawling only the yaw
/// rate is non-zero. The remaining fields are diagnostics.
struct Command {
  Status status{Status::kOk};
  double throttle{0.0};                                       ///< F_thr [0..throttle_max]
  Eigen::Vector3d body_rates_radps{Eigen::Vector3d::Zero()};  ///< (0, 0, ψ̇) [rad/s]

  double position_error_m{0.0};        ///< ‖p_e‖ (x-y) [m]
  double yaw_error_desired_rad{0.0};   ///< ψ_d^e [rad]
  double yaw_error_position_rad{0.0};  ///< ψ_p^e (0 when p_e is in the deadband) [rad]
  double lambda_d{1.0};
  double lambda_p{0.0};
  bool small_error_behind{false};  ///< the small-overshoot addition zeroed λ_p
  double speed_target_mps{0.0};    ///< V_t [m/s]
  double heading_error_rad{0.0};   ///< e_h of the commanded velocity [rad]
  double turn_scale{1.0};          ///< throttle factor of the turn-around addition [0..1]
  bool yaw_rate_saturated{false};
  bool throttle_saturated{false};
};

/// The terrestrial tracking law. Stateless: compute() depends only on its arguments.
class GroundController {
 public:
  /// @throws std::invalid_argument if config.validate() is not empty.
  explicit GroundController(const Config& config = Config{});

  /// One evaluation of the law. Never returns non-finite values.
  Command compute(const Setpoint& setpoint, const State& state) const;

  /// λ_p as a function of the x-y position error norm [m] (the schedule documented above).
  double lambda_p(double position_error_m) const;

  const Config& config() const { return config_; }

 private:
  Config config_;
};

}  // namespace hyfcq::ground_control
