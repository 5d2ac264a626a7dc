#pragma once
/// @file The improved ground tracker (`mode: improved` of the ground_tracker component): the
/// paper's law (ground_controller.hpp, unchanged gains and schedule) plus additions that keep it
/// accurate when the crawl model it was tuned on is wrong. Not in the paper; each is switchable:
///
///  - Online crawl map (estimate_speed_map): F_thr uses the slope a of V = a·F_thr + b
///    identified online by SpeedMapEstimator (speed_map_estimator.hpp) from the commanded
///    throttles and the measured forward speed v̂·(cos ψ̂, sin ψ̂) of each new odometry sample,
///    instead of the paper's fixed 6.838. A wrong a leaves a steady along-track lag
///    ≈ (1 - a_true/a) v_d / K_p (e.g. 0.05 m at 0.8 m/s for a 12 % error), which the paper's
///    law cannot remove.
///  - Yaw-rate effectiveness (estimate_yaw_gain): skid-steer tracks slip in a turn, so the
///    robot turns at k_ψ < 1 times the commanded yaw rate (ICR model, vehicle_sim crawl_model).
///    k_ψ is identified online by a second SpeedMapEstimator (yaw_gain_estimator_config():
///    commanded yaw rate lagged, against the measured yaw rate ψ̂̇ of each new odometry sample;
///    prior 1, bounded, excitation and steadiness gates on |ψ̇_cmd|), and the commanded yaw rate
///    (feed-forward + feedback) is divided by it before the |ψ̇| limit.
///  - Yaw-rate feed-forward (yaw_rate_feedforward): ψ̇ = ψ̇_ff + K_y (λ_d ψ_d^e + λ_p ψ_p^e) with
///    ψ̇_ff = ψ̇_d, the rate of the reference yaw. The ground setpoint carries no yaw rate and no
///    acceleration (idl control.idl GroundSetpoint), so ψ̇_d is differenced from successive
///    setpoints, wrap(ψ_d,k - ψ_d,k-1) / (t_k - t_k-1) on their stamps, low-passed with
///    feedforward_time_constant_s and limited to yaw_rate_max_radps; it is 0 while the setpoint
///    is at rest (‖v_d‖ ≤ setpoint_rest_speed_mps) and restarts after a gap longer than
///    feedforward_max_gap_s. Without it the turn rate on a curve comes from the errors alone:
///    the weighted error λ_d ψ_d^e + λ_p ψ_p^e settles at ψ̇_d / K_y (0.083 rad on the paper's
///    circle with K_y = 8), held mostly by the bearing term of a position error beyond the
///    deadband (0.035 m in the unicycle test of improved_control_test.cpp; 0 with ψ̇_ff).
///  - Latency prediction (predict_latency): odometry is stamped with its sample time, so its age
///    now - stamp is known; the pose is predicted over age + extra_prediction_s (limited to
///    max_prediction_s) with the measured velocity and yaw rate, p̂ += v̂ Δt, ψ̂ += ψ̂̇ Δt.
///  - Speed lead (speed_lead_time_s > 0): V_t = ‖v_d + T a_t + K_p p_e‖ with a_t = (d‖v_d‖/dt)
///    v_d / ‖v_d‖ (the reference acceleration a_d while v_d = 0), i.e. the reference speed a
///    lead time T ahead; both rates are differenced from successive setpoint velocities (same
///    low-pass and gap rule as ψ̇_d; computed at rest too, so the start ramp is led). The
///    crawler's speed follows the throttle with a lag τ_v, which leaves an along-track lag
///    ≈ τ_v ‖a_d‖ / K_p wherever the reference speed changes (lead-in ramps, lemniscate); a lead
///    T ≈ τ_v + odometry latency cancels most of it. (Aiming the position a preview time ahead,
///    p_d + v_d T, was tried and measured worse: the robot then runs ahead by v_d T.)
///  - Turn-capability governor (turn_governor): the robot's achievable yaw rate per direction
///    is identified online (TurnCapabilityEstimator) and the reference is retimed where it
///    needs more (ReferenceRetimer, turn_governor.hpp): the law then tracks the setpoint at a
///    virtual time τ ≤ t, velocity, ψ̇_ff and the speed lead scaled by ρ = dτ/dt, so the robot
///    slows down on a curve it cannot turn at the reference's speed, stays on the path, and
///    catches up where it can. While it does not lag, everything is as without it.
///
/// Pure library: times are passed in (ns), no clocks, no DDS.
#include <cstdint>
#include <optional>
#include <string>

#include "hyfcq/ground_tracker/ground_controller.hpp"
#include "hyfcq/ground_tracker/speed_map_estimator.hpp"
#include "hyfcq/ground_tracker/turn_governor.hpp"

namespace hyfcq::ground_tracker {

/// Parameters of the additions. Defaults est., tuned on the paper's circle and lemniscate in
/// vehicle_sim with a mismatched crawl model (README "Ground tracker: paper law and improved law").
struct ImprovedConfig {
  bool estimate_speed_map{true};             ///< online crawl map slope
  SpeedMapEstimatorConfig speed_map;         ///< its estimator
  bool estimate_yaw_gain{false};             ///< online yaw-rate effectiveness k_ψ
  YawGainEstimatorConfig yaw_gain;           ///< its estimator
  bool yaw_rate_feedforward{true};           ///< ψ̇_ff = ψ̇_d
  double feedforward_time_constant_s{0.05};  ///< low-pass on the differenced ψ̇_d, a_d [s], est.
  double acceleration_limit_mps2{3.0};       ///< bound on ‖a_d‖ [m/s²], est.
  double feedforward_max_gap_s{0.1};         ///< setpoint gap that restarts differencing [s]
  bool predict_latency{true};                ///< forward-predict the odometry pose
  double extra_prediction_s{0.0};            ///< added to the odometry age [s]
  double max_prediction_s{0.2};              ///< limit on the prediction horizon [s]
  double speed_lead_time_s{0.3};             ///< lead T of the reference velocity [s], est.
  bool turn_governor{true};                  ///< identify ω_cap and retime the reference
  TurnCapabilityConfig turn_capability;      ///< its estimator
  RetimerConfig retimer;                     ///< its retimer

  /// Empty string if usable, else a description of the first problem.
  std::string validate() const;
};

/// ψ̇_d and a_d (x-y) from successive setpoints (see the file comment). Pure, stateful.
class ReferenceRates {
 public:
  /// @param limit_radps bound on |ψ̇_d|; @param accel_limit_mps2 bound on ‖a_d‖.
  ReferenceRates(double time_constant_s, double max_gap_s, double limit_radps,
                 double rest_speed_mps, double accel_limit_mps2);
  void reset();
  /// A setpoint stamped stamp_ns; repeated stamps are ignored, non-finite input, stamps going
  /// backwards and gaps above max_gap_s restart (outputs 0).
  void update(int64_t stamp_ns, double yaw_rad, const Eigen::Vector2d& velocity_mps);
  double yaw_rate_radps() const { return yaw_rate_radps_; }
  const Eigen::Vector2d& acceleration_mps2() const { return acceleration_mps2_; }
  /// d‖v_d‖/dt [m/s²] (0 on a circle at constant speed, unlike ‖a_d‖).
  double speed_rate_mps2() const { return speed_rate_mps2_; }

 private:
  double time_constant_s_;
  double max_gap_s_;
  double limit_radps_;
  double rest_speed_mps_;
  double accel_limit_mps2_;
  std::optional<int64_t> last_stamp_ns_;
  double last_yaw_rad_{0.0};
  Eigen::Vector2d last_velocity_mps_{Eigen::Vector2d::Zero()};
  double yaw_rate_radps_{0.0};
  double speed_rate_mps2_{0.0};
  Eigen::Vector2d acceleration_mps2_{Eigen::Vector2d::Zero()};
};

/// `state` predicted `horizon_s` ahead at constant world velocity and yaw rate (x-y, yaw).
State predict_state(const State& state, double horizon_s);

/// The improved tracker: the law + online map + feed-forward + prediction + speed lead.
class AdaptiveGroundController {
 public:
  /// @throws std::invalid_argument if either config is unusable.
  AdaptiveGroundController(const Config& law, const ImprovedConfig& improved);

  /// Forget the reference history and the identified map (back to the prior).
  void reset();

  /// One tick at now_ns: setpoint stamped setpoint_stamp_ns, odometry state stamped
  /// state_stamp_ns (its sample time). Records the commanded throttle for the estimator.
  Command compute(int64_t now_ns, const Setpoint& setpoint, int64_t setpoint_stamp_ns,
                  const State& state, int64_t state_stamp_ns);

  /// A tick without tracking (hold, stale input): throttle 0 goes into the estimator's history.
  void record_idle(int64_t now_ns);

  /// The adaptation used by the last compute().
  const Adaptation& adaptation() const { return adaptation_; }
  /// Prediction horizon used by the last compute() [s].
  double last_prediction_s() const { return last_prediction_s_; }
  const SpeedMapEstimator& speed_map() const { return speed_map_; }
  /// The k_ψ estimator (a SpeedMapEstimator on yaw rates; its "speed_per_throttle" is k_ψ).
  const SpeedMapEstimator& yaw_gain() const { return yaw_gain_; }
  const TurnCapabilityEstimator& turn_capability() const { return turn_capability_; }
  const ReferenceRetimer& retimer() const { return retimer_; }
  const GroundController& law() const { return law_; }
  const ImprovedConfig& config() const { return config_; }

 private:
  GroundController law_;
  ImprovedConfig config_;
  SpeedMapEstimator speed_map_;
  SpeedMapEstimator yaw_gain_;
  TurnCapabilityEstimator turn_capability_;
  ReferenceRetimer retimer_;
  ReferenceRates reference_;
  Adaptation adaptation_;
  std::optional<int64_t> last_measurement_stamp_ns_;
  double last_prediction_s_{0.0};
};

}  // namespace hyfcq::ground_tracker
