#include "hyfcq/ground_control/adaptive_ground_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"

namespace hyfcq::ground_control {
namespace {

constexpr double kNsPerS = 1e9;

bool finite_nonneg(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

std::string ImprovedConfig::validate() const {
  if (const std::string p = speed_map.validate(); !p.empty()) return "speed_map: " + p;
  if (!finite_nonneg(feedforward_time_constant_s)) {
    return "feedforward_time_constant_s must be finite and >= 0";
  }
  if (!(std::isfinite(feedforward_max_gap_s) && feedforward_max_gap_s > 0.0)) {
    return "feedforward_max_gap_s must be finite and > 0";
  }
  if (!finite_nonneg(extra_prediction_s)) return "extra_prediction_s must be finite and >= 0";
  if (!finite_nonneg(max_prediction_s)) return "max_prediction_s must be finite and >= 0";
  if (!finite_nonneg(preview_time_s)) return "preview_time_s must be finite and >= 0";
  return {};
}

// ------------------------------------------------------------------------- ReferenceYawRate

ReferenceYawRate::ReferenceYawRate(double time_constant_s, double max_gap_s, double limit_radps,
                                   double rest_speed_mps)
    : time_constant_s_(time_constant_s),
      max_gap_s_(max_gap_s),
      limit_radps_(limit_radps),
      rest_speed_mps_(rest_speed_mps) {}

void ReferenceYawRate::reset() {
  last_stamp_ns_.reset();
  rate_radps_ = 0.0;
}

double ReferenceYawRate::update(int64_t stamp_ns, double yaw_rad, double speed_mps) {
  if (!std::isfinite(yaw_rad) || !std::isfinite(speed_mps)) {
    reset();
    return rate_radps_;
  }
  if (last_stamp_ns_ && stamp_ns == *last_stamp_ns_) return rate_radps_;
  const bool have_previous = last_stamp_ns_ && stamp_ns > *last_stamp_ns_;
  const double dt_s =
      have_previous ? static_cast<double>(stamp_ns - *last_stamp_ns_) / kNsPerS : 0.0;
  const double previous_yaw_rad = last_yaw_rad_;
  last_stamp_ns_ = stamp_ns;
  last_yaw_rad_ = yaw_rad;
  if (speed_mps <= rest_speed_mps_ || !have_previous || dt_s > max_gap_s_) {
    rate_radps_ = 0.0;  // at rest, first sample, stamps backwards or a gap: start again
    return rate_radps_;
  }
  const double raw =
      std::clamp(angle_diff(yaw_rad, previous_yaw_rad) / dt_s, -limit_radps_, limit_radps_);
  const double alpha = time_constant_s_ > 0.0 ? 1.0 - std::exp(-dt_s / time_constant_s_) : 1.0;
  rate_radps_ += alpha * (raw - rate_radps_);
  return rate_radps_;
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
        const std::string problem = improved.validate();
        if (!problem.empty()) throw std::invalid_argument("ImprovedConfig: " + problem);
        return improved.speed_map;
      }()),
      yaw_rate_(improved.feedforward_time_constant_s, improved.feedforward_max_gap_s,
                law.yaw_rate_max_radps, law.setpoint_rest_speed_mps) {
  reset();
}

void AdaptiveGroundController::reset() {
  speed_map_.reset();
  yaw_rate_.reset();
  last_measurement_stamp_ns_.reset();
  adaptation_ = Adaptation{};
  const Config& law = law_.config();
  adaptation_.speed_per_throttle_mps =
      config_.estimate_speed_map ? speed_map_.speed_per_throttle_mps() : law.speed_per_throttle_mps;
  adaptation_.speed_offset_mps =
      config_.estimate_speed_map ? speed_map_.speed_offset_mps() : law.speed_offset_mps;
  last_prediction_s_ = 0.0;
}

void AdaptiveGroundController::record_idle(int64_t now_ns) {
  speed_map_.record_command(now_ns, 0.0);
}

Command AdaptiveGroundController::compute(int64_t now_ns, const Setpoint& setpoint,
                                          int64_t setpoint_stamp_ns, const State& state,
                                          int64_t state_stamp_ns) {
  const bool state_finite = state.position_m.allFinite() && state.velocity_mps.allFinite() &&
                            std::isfinite(state.yaw_rad) && std::isfinite(state.yaw_rate_radps);

  adaptation_.yaw_rate_feedforward_radps =
      config_.yaw_rate_feedforward
          ? yaw_rate_.update(setpoint_stamp_ns, setpoint.yaw_rad,
                             setpoint.velocity_mps.head<2>().norm())
          : 0.0;

  if (config_.estimate_speed_map && state_finite &&
      (!last_measurement_stamp_ns_ || state_stamp_ns > *last_measurement_stamp_ns_)) {
    last_measurement_stamp_ns_ = state_stamp_ns;
    const double forward_speed_mps = state.velocity_mps.x() * std::cos(state.yaw_rad) +
                                     state.velocity_mps.y() * std::sin(state.yaw_rad);
    speed_map_.add_measurement(state_stamp_ns, forward_speed_mps);
    adaptation_.speed_per_throttle_mps = speed_map_.speed_per_throttle_mps();
  }

  State predicted = state;
  last_prediction_s_ = 0.0;
  if (config_.predict_latency && state_finite) {
    const double age_s = static_cast<double>(now_ns - state_stamp_ns) / kNsPerS;
    last_prediction_s_ =
        std::clamp(age_s + config_.extra_prediction_s, 0.0, config_.max_prediction_s);
    predicted = predict_state(state, last_prediction_s_);
  }

  Setpoint aimed = setpoint;
  if (config_.preview_time_s > 0.0) {
    aimed.position_m.head<2>() += config_.preview_time_s * setpoint.velocity_mps.head<2>();
    aimed.yaw_rad = wrap_angle(setpoint.yaw_rad +
                               config_.preview_time_s * adaptation_.yaw_rate_feedforward_radps);
  }

  const Command cmd = law_.compute(aimed, predicted, adaptation_);
  speed_map_.record_command(now_ns, cmd.throttle);
  return cmd;
}

}  // namespace hyfcq::ground_control
