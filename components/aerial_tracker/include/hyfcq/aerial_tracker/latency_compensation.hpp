#pragma once
/// @file Latency compensation for the aerial tracker (issue 8): the odometry that reaches the
/// tracker is t_now − t_stamp old (transport, a congested link, a 50 ± 20 ms delay fault). The
/// law needs the state *now*, so it is predicted forward over that age from what the tracker
/// itself commanded since (a Smith-predictor-like use of the command history):
///
///   for each command k in effect over [t_a, t_b] ⊂ [t_stamp, t_now]  (dt = t_b − t_a):
///     q ← q ⊗ exp(½ ω_k dt)                       commanded body rates (PX4's rate loop follows)
///     a = R(q) e_z · c_k − g e_z                  collective acceleration c_k = throttle_k · k_k
///     p ← p + v dt + ½ a dt²,   v ← v + a dt
///
/// Before the first recorded command the measured body rate is used and a = 0. The prediction
/// horizon is capped (max_horizon_s); older samples are the caller's staleness problem.
/// The reference is sampled at t_now too: a setpoint stamped t_sp is extrapolated with its own
/// velocity, acceleration and jerk (extrapolate_setpoint).
/// Pure library: no DDS headers, no clocks.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>

#include "hyfcq/aerial_tracker/aerial_controller.hpp"

namespace hyfcq::aerial_tracker {

/// Limits of the predictor.
struct PredictorConfig {
  double gravity_mps2{9.81};
  double max_horizon_s{0.2};   ///< prediction is capped at this age [s]
  double history_s{0.5};       ///< commands older than this are forgotten [s]
};

/// Predicts the vehicle state forward from an odometry stamp to now.
class StatePredictor {
 public:
  explicit StatePredictor(const PredictorConfig& config = PredictorConfig{}) : config_(config) {}

  /// Records the command sent at `stamp_ns`: body rates [rad/s] and collective acceleration
  /// c = throttle · k [m/s²]. Stamps must not decrease (older ones are ignored).
  void record_command(int64_t stamp_ns, const Eigen::Vector3d& body_rates_radps,
                      double collective_acc_mps2);
  /// Forgets the command history (on (re)activation).
  void clear() { history_.clear(); }

  /// `measured` (stamped `stamp_ns`, body rate `measured_rate_radps`) predicted to `now_ns`.
  /// A stamp at or after now returns `measured` unchanged.
  State predict(const State& measured, const Eigen::Vector3d& measured_rate_radps,
                int64_t stamp_ns, int64_t now_ns) const;

  size_t history_size() const { return history_.size(); }
  const PredictorConfig& config() const { return config_; }

 private:
  struct Record {
    int64_t stamp_ns;
    Eigen::Vector3d rates_radps;
    double collective_acc_mps2;
  };
  void step(State& s, const Eigen::Vector3d& rates_radps, double collective_acc_mps2,
            bool thrust_known, double dt_s) const;

  PredictorConfig config_;
  std::deque<Record> history_;
};

/// The setpoint stamped `stamp_ns` moved to `now_ns` along its own derivatives (position by
/// v, a, j; velocity by a, j; acceleration by j; yaw by the yaw rate). Capped at max_s.
Setpoint extrapolate_setpoint(const Setpoint& setpoint, int64_t stamp_ns, int64_t now_ns,
                              double max_s);

}  // namespace hyfcq::aerial_tracker
