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
/// starts at the switching point (0 = the hard switch described above).
///
/// Addition, not in the paper — small overshoot: while deadband < ‖p_e‖ ≤ threshold and the
/// bearing of p_e is behind the robot (|ψ_p^e| > π/2), ψ_p^e is ignored (λ_p = 0). The crawler
/// cannot reverse, so a robot that coasted a few centimetres past a stop point (or ran slightly
/// ahead of a moving setpoint) must not spin round; it waits (throttle falls through V_t) for
/// the setpoint instead. Errors beyond the threshold still turn it around. Switch:
/// ignore_small_error_behind. "Behind" means |ψ_p^e| > π/2 while the setpoint is at rest
/// (‖v_d‖ ≤ setpoint_rest_speed_mps), but |ψ_p^e| > behind_angle_moving_rad while it moves: in a
/// turn the reference point often lies beside-and-behind a robot that cuts the corner, and
/// dropping ψ_p^e there loses exactly the steering that brings it back (measured on the
/// lemniscate: E_ap 0.063 m with π/2, 0.034 m with 3π/4), while a point (nearly) straight
/// behind a robot that runs ahead still must not spin it round.
///
/// Addition, not in the paper — turn-around: the robot can only drive forward, so the throttle
/// is scaled by a factor that is 1 while the heading error e_h = wrap(atan2(u_y, u_x) - ψ̂) of
/// the commanded velocity u = v_d + K_p p_e is below turn_throttle_full_rad, falls linearly to 0
/// at turn_throttle_zero_rad, and stays 0 beyond. Setting both angles to ≥ π disables the
/// addition. The crawler cannot pivot (its yaw rate is bounded by speed / minimum turning
/// radius, paper Sect. I), so a throttle of 0 would leave it stuck facing the wrong way: while
/// ‖p_e‖ > position_error_threshold_m and e_h > turn_throttle_full_rad the scaled speed is kept
/// at least at turn_min_speed_mps (never above the unscaled V_t), and the robot turns round on
/// its tightest circle. Small errors (a goal overshot by a few cm) still give throttle 0.
///
/// This is the component's `mode: paper`. `mode: improved` (the default) keeps this law and
/// its gains and adds, through compute(setpoint, state, adaptation), a yaw-rate feed-forward
/// and an online-identified crawl map, plus latency prediction and a speed lead around it:
/// AdaptiveGroundController in adaptive_ground_controller.hpp.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>

#include "hyfcq/common/references.hpp"

namespace hyfcq::ground_tracker {

/// Parameters of the terrestrial law. Defaults: the paper's map and cap; gains and weights are
/// ours, tuned in simulation (vehicle_sim defaults: noise, lags, slip) on the paper's circle and
/// lemniscate (README "The paper's experiments"). K_y = 8: the paper's law has no yaw-rate
/// feed-forward (the improved mode adds one), so on a curve the turn rate comes from the yaw
/// errors alone (steady e = ψ̇_d / K_y); K_p = 2: the along-track lag of the 0.2 s speed
/// response is about τ_v a_d / K_p.
struct Config {
  double yaw_gain_k_y{8.0};              ///< K_y [1/s]
  double position_gain_k_p{2.0};         ///< K_p in V_t [1/s]
  double throttle_gain_k_thr{1.0};       ///< K_thr [-]
  double speed_per_throttle_mps{6.838};  ///< slope of V = a·F_thr + b [m/s per unit throttle]
  double speed_offset_mps{0.0016};       ///< offset b of that map [m/s]
  double throttle_max{0.2};              ///< cap on F_thr in crawling [0..1]
  double yaw_rate_max_radps{2.0};        ///< |ψ̇| limit [rad/s]

  double position_deadband_m{0.02};         ///< below: ψ_p^e ignored (λ_p = 0) [m]
  double position_error_threshold_m{0.15};  ///< switch between the two weight sets [m]
  double lambda_p_small_error{0.2};         ///< λ_p for deadband < ‖p_e‖ ≤ threshold [0..1]
  double lambda_p_large_error{0.8};         ///< λ_p for ‖p_e‖ > threshold [0..1]
  /// Ramp width at each switch; 0 = hard switch [m]. 0.05: with a hard switch the steady error
  /// on a curve has no unique value inside the band (λ_p constant there) and drifts / cycles.
  double weight_blend_width_m{0.05};
  bool ignore_small_error_behind{true};     ///< small-overshoot addition (see above)
  double setpoint_rest_speed_mps{0.05};  ///< ‖v_d‖ up to this counts as at rest [m/s]
  double behind_angle_moving_rad{2.356194490192345};  ///< "behind" for a moving setpoint (3π/4)

  double turn_throttle_full_rad{0.6};  ///< heading error up to which throttle is unscaled [rad]
  double turn_throttle_zero_rad{1.5};  ///< heading error from which throttle is 0 [rad]
  double turn_min_speed_mps{0.15};     ///< creep speed while turning round a large error [m/s]

  /// Empty string if the configuration is usable, else a description of the first problem.
  std::string validate() const;
};

/// Desired ground state, world frame (ENU-like, z up). Only x-y of p and v are used.
using Setpoint = GroundReference;

/// Estimated ground state, world frame. Only x-y of p and v are used (v̂ is not used by the law
/// but is validated so a broken estimator is caught).
struct State {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  double yaw_rad{0.0};
  /// Measured yaw rate [rad/s]; not used by the paper's law (compute() ignores it), only by the
  /// improved law's latency prediction (adaptive_ground_controller.hpp).
  double yaw_rate_radps{0.0};
};

/// Inputs of the law that the paper fixes and the improved law adapts online
/// (adaptive_ground_controller.hpp). GroundController::compute(sp, st) uses
/// {0, config.speed_per_throttle_mps, config.speed_offset_mps}.
struct Adaptation {
  double yaw_rate_feedforward_radps{0.0};  ///< ψ̇_ff added before the |ψ̇| limit [rad/s]
  double speed_per_throttle_mps{6.838};    ///< a of V = a·F_thr + b used for F_thr [m/s]
  double speed_offset_mps{0.0016};         ///< b of that map [m/s]
  /// k_ψ: the robot turns at k_ψ times the commanded yaw rate; ψ̇_ff + K_y(...) is divided by
  /// it before the |ψ̇| limit [-] (1 = the paper's law; must be finite and > 0).
  double yaw_rate_effectiveness{1.0};
  /// Upper bound on V_t before the throttle map [m/s] (∞ = none, the paper's law; the improved
  /// law's turn governor sets it where the path's curvature needs more turn rate than the robot
  /// has; must not be NaN or negative).
  double speed_limit_mps{std::numeric_limits<double>::infinity()};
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
  bool turn_creep{false};          ///< the creep speed of the turn-around replaced the scaling
  bool yaw_rate_saturated{false};
  bool throttle_saturated{false};
};

/// The terrestrial tracking law. Stateless: compute() depends only on its arguments.
class GroundController {
 public:
  /// @throws std::invalid_argument if config.validate() is not empty.
  explicit GroundController(const Config& config = Config{});

  /// One evaluation of the paper's law. Never returns non-finite values.
  Command compute(const Setpoint& setpoint, const State& state) const;

  /// The law with a yaw-rate feed-forward and another crawl map (the improved mode):
  ///   ψ̇ = clamp((ψ̇_ff + K_y (λ_d ψ_d^e + λ_p ψ_p^e)) / k_ψ),  F_thr = K_thr (V_t - b') / a',
  ///   V_t = min(‖v_d + K_p p_e‖, speed_limit).
  /// With {0, config a, config b} this is compute(setpoint, state), bit for bit. A non-finite
  /// or non-positive a' / k_ψ, non-finite b' / ψ̇_ff or a NaN or negative speed limit gives
  /// kNonFiniteSetpoint and zero output.
  Command compute(const Setpoint& setpoint, const State& state,
                  const Adaptation& adaptation) const;

  /// λ_p as a function of the x-y position error norm [m] (the schedule documented above).
  double lambda_p(double position_error_m) const;

  const Config& config() const { return config_; }

 private:
  Config config_;
};

}  // namespace hyfcq::ground_tracker
