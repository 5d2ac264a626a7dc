#include "hyfcq/ground_tracker/adaptive_ground_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/config_checks.hpp"
#include "hyfcq/common/units.hpp"

namespace hyfcq::ground_tracker {
std::string ImprovedConfig::validate() const {
  if (const std::string p = speed_map.validate(); !p.empty()) return "speed_map: " + p;
  if (const std::string p = yaw_gain_estimator_config(yaw_gain).validate(); !p.empty()) {
    return "yaw_gain: " + p;
  }
  if (!is_non_negative_finite(feedforward_time_constant_s)) {
    return "feedforward_time_constant_s must be finite and >= 0";
  }
  if (!(std::isfinite(feedforward_max_gap_s) && feedforward_max_gap_s > 0.0)) {
    return "feedforward_max_gap_s must be finite and > 0";
  }
  if (!is_non_negative_finite(extra_prediction_s)) return "extra_prediction_s must be finite and >= 0";
  if (!is_non_negative_finite(max_prediction_s)) return "max_prediction_s must be finite and >= 0";
  if (!is_non_negative_finite(speed_lead_time_s)) return "speed_lead_time_s must be finite and >= 0";
  if (!(std::isfinite(acceleration_limit_mps2) && acceleration_limit_mps2 > 0.0)) {
    return "acceleration_limit_mps2 must be finite and > 0";
  }
  if (const std::string p = turn_capability.validate(); !p.empty()) return "turn_capability: " + p;
  if (const std::string p = retimer.validate(); !p.empty()) return "retimer: " + p;
  return {};
}

// ------------------------------------------------------------------------- ReferenceRates

ReferenceRates::ReferenceRates(double time_constant_s, double max_gap_s, double limit_radps,
                               double rest_speed_mps, double accel_limit_mps2)
    : time_constant_s_(time_constant_s),
      max_gap_s_(max_gap_s),
      limit_radps_(limit_radps),
      rest_speed_mps_(rest_speed_mps),
      accel_limit_mps2_(accel_limit_mps2) {}

void ReferenceRates::reset() {
  last_stamp_ns_.reset();
  yaw_rate_radps_ = 0.0;
  speed_rate_mps2_ = 0.0;
  acceleration_mps2_.setZero();
}

void ReferenceRates::update(int64_t stamp_ns, double yaw_rad,
                            const Eigen::Vector2d& velocity_mps) {
  if (!std::isfinite(yaw_rad) || !velocity_mps.allFinite()) {
    reset();
    return;
  }
  if (last_stamp_ns_ && stamp_ns == *last_stamp_ns_) return;
  const bool have_previous = last_stamp_ns_ && stamp_ns > *last_stamp_ns_;
  const double dt_s =
      have_previous ? static_cast<double>(stamp_ns - *last_stamp_ns_) / kNsPerS : 0.0;
  const double previous_yaw_rad = last_yaw_rad_;
  const Eigen::Vector2d previous_velocity_mps = last_velocity_mps_;
  last_stamp_ns_ = stamp_ns;
  last_yaw_rad_ = yaw_rad;
  last_velocity_mps_ = velocity_mps;
  if (!have_previous || dt_s > max_gap_s_) {  // first sample, stamps backwards or a gap
    yaw_rate_radps_ = 0.0;
    speed_rate_mps2_ = 0.0;
    acceleration_mps2_.setZero();
    return;
  }
  const double alpha = time_constant_s_ > 0.0 ? 1.0 - std::exp(-dt_s / time_constant_s_) : 1.0;
  Eigen::Vector2d accel = (velocity_mps - previous_velocity_mps) / dt_s;
  if (accel.norm() > accel_limit_mps2_) accel *= accel_limit_mps2_ / accel.norm();
  acceleration_mps2_ += alpha * (accel - acceleration_mps2_);
  const double speed_rate = std::clamp((velocity_mps.norm() - previous_velocity_mps.norm()) / dt_s,
                                       -accel_limit_mps2_, accel_limit_mps2_);
  speed_rate_mps2_ += alpha * (speed_rate - speed_rate_mps2_);
  if (velocity_mps.norm() <= rest_speed_mps_) {
    yaw_rate_radps_ = 0.0;  // a setpoint at rest does not turn (its yaw may jump)
    return;
  }
  const double raw =
      std::clamp(angle_diff(yaw_rad, previous_yaw_rad) / dt_s, -limit_radps_, limit_radps_);
  yaw_rate_radps_ += alpha * (raw - yaw_rate_radps_);
}

// ------------------------------------------------------------------------- prediction

State predict_state(const State& state, double horizon_s) {
  State out = state;
  out.position_m.head<2>() += horizon_s * state.velocity_mps.head<2>();
  out.yaw_rad = wrap_angle(state.yaw_rad + horizon_s * state.yaw_rate_radps);
  return out;
}

// ------------------------------------------------------------------------- the tracker

AdaptiveGroundController::AdaptiveGroundController(const Config& law,
                                                   const ImprovedConfig& improved)
    : law_(law),
      config_(improved),
      speed_map_([&] {
        require_valid(improved, "ImprovedConfig");
        return improved.speed_map;
      }()),
      yaw_gain_(yaw_gain_estimator_config(improved.yaw_gain)),
      turn_capability_([&] {
        TurnCapabilityConfig c = improved.turn_capability;
        c.command_limit_radps = law.yaw_rate_max_radps;
        return c;
      }()),
      retimer_(improved.retimer),
      reference_(improved.feedforward_time_constant_s, improved.feedforward_max_gap_s,
                 law.yaw_rate_max_radps, law.setpoint_rest_speed_mps,
                 improved.acceleration_limit_mps2) {
  reset();
}

void AdaptiveGroundController::reset() {
  speed_map_.reset();
  yaw_gain_.reset();
  turn_capability_.reset();
  retimer_.reset();
  reference_.reset();
  last_measurement_stamp_ns_.reset();
  adaptation_ = Adaptation{};
  const Config& law = law_.config();
  adaptation_.speed_per_throttle_mps =
      config_.estimate_speed_map ? speed_map_.speed_per_throttle_mps() : law.speed_per_throttle_mps;
  adaptation_.speed_offset_mps =
      config_.estimate_speed_map ? speed_map_.speed_offset_mps() : law.speed_offset_mps;
  adaptation_.yaw_rate_effectiveness =
      config_.estimate_yaw_gain ? yaw_gain_.speed_per_throttle_mps() : 1.0;
  last_prediction_s_ = 0.0;
}

void AdaptiveGroundController::record_idle(int64_t now_ns) {
  speed_map_.record_command(now_ns, 0.0);
  yaw_gain_.record_command(now_ns, 0.0);
  turn_capability_.record_command(now_ns, 0.0);
}

Command AdaptiveGroundController::compute(int64_t now_ns, const Setpoint& setpoint,
                                          int64_t setpoint_stamp_ns, const State& state,
                                          int64_t state_stamp_ns) {
  const bool state_finite = state.position_m.allFinite() && state.velocity_mps.allFinite() &&
                            std::isfinite(state.yaw_rad) && std::isfinite(state.yaw_rate_radps);

  // Turn-capability governor: the setpoint at the virtual time τ while the reference is
  // retimed (rates per virtual time, scaled by ρ below), else the setpoint as it comes.
  Setpoint reference_setpoint = setpoint;
  int64_t reference_stamp_ns = setpoint_stamp_ns;
  double rate = 1.0;
  if (config_.turn_governor) {
    retimer_.add_setpoint(setpoint_stamp_ns, setpoint);
    const Config& law = law_.config();
    const double max_speed_mps =
        adaptation_.speed_per_throttle_mps * law.throttle_max + adaptation_.speed_offset_mps;
    retimer_.advance(now_ns, turn_capability_.capability_radps(1.0),
                     turn_capability_.capability_radps(-1.0), max_speed_mps,
                     state.position_m.head<2>(), state.velocity_mps.head<2>());
    if (retimer_.lagging()) {
      reference_setpoint = retimer_.setpoint();
      reference_stamp_ns = retimer_.virtual_stamp_ns();
      rate = retimer_.rate();
    }
  }

  reference_.update(reference_stamp_ns, reference_setpoint.yaw_rad,
                    reference_setpoint.velocity_mps.head<2>());
  adaptation_.yaw_rate_feedforward_radps =
      config_.yaw_rate_feedforward ? reference_.yaw_rate_radps() : 0.0;
  if (rate != 1.0) {
    adaptation_.yaw_rate_feedforward_radps *= rate;
    reference_setpoint.velocity_mps *= rate;
  }
  if (config_.turn_governor) {
    // The feedback may not add speed beyond what the curve allows; the (retimed) reference
    // speed itself stays reachable.
    adaptation_.speed_limit_mps =
        std::max(retimer_.speed_limit_mps(), reference_setpoint.velocity_mps.head<2>().norm());
  }

  if ((config_.estimate_speed_map || config_.estimate_yaw_gain || config_.turn_governor) &&
      state_finite &&
      (!last_measurement_stamp_ns_ || state_stamp_ns > *last_measurement_stamp_ns_)) {
    last_measurement_stamp_ns_ = state_stamp_ns;
    const double forward_speed_mps = state.velocity_mps.x() * std::cos(state.yaw_rad) +
                                     state.velocity_mps.y() * std::sin(state.yaw_rad);
    if (config_.turn_governor) {
      turn_capability_.add_measurement(state_stamp_ns, state.yaw_rate_radps, forward_speed_mps);
    }
    if (config_.estimate_speed_map) {
      speed_map_.add_measurement(state_stamp_ns, forward_speed_mps);
      adaptation_.speed_per_throttle_mps = speed_map_.speed_per_throttle_mps();
    }
    if (config_.estimate_yaw_gain) {
      yaw_gain_.add_measurement(state_stamp_ns, state.yaw_rate_radps);
      adaptation_.yaw_rate_effectiveness = yaw_gain_.speed_per_throttle_mps();
    }
  }

  State predicted = state;
  last_prediction_s_ = 0.0;
  if (config_.predict_latency && state_finite) {
    const double age_s = static_cast<double>(now_ns - state_stamp_ns) / kNsPerS;
    last_prediction_s_ =
        std::clamp(age_s + config_.extra_prediction_s, 0.0, config_.max_prediction_s);
    predicted = predict_state(state, last_prediction_s_);
  }

  Setpoint aimed = reference_setpoint;
  if (config_.speed_lead_time_s > 0.0) {
    // Only the rate of the speed: the lag is in the speed; the normal part of a_d (centripetal
    // on a curve) would inflate the speed target.
    const Eigen::Vector2d v_d = reference_setpoint.velocity_mps.head<2>();
    const double speed = v_d.norm();
    Eigen::Vector2d a_t = speed > 1e-6 ? Eigen::Vector2d(reference_.speed_rate_mps2() / speed * v_d)
                                       : reference_.acceleration_mps2();  // from rest
    if (rate != 1.0) a_t *= rate * rate;  // d/dt of ρ v(τ) at constant ρ
    aimed.velocity_mps.head<2>() += config_.speed_lead_time_s * a_t;
  }

  const Command cmd = law_.compute(aimed, predicted, adaptation_);
  speed_map_.record_command(now_ns, cmd.throttle);
  yaw_gain_.record_command(now_ns, cmd.body_rates_radps.z());
  turn_capability_.record_command(now_ns, cmd.body_rates_radps.z());
  return cmd;
}

}  // namespace hyfcq::ground_tracker
