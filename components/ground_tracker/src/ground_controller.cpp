#include "hyfcq/ground_tracker/ground_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/config_checks.hpp"
#include "hyfcq/common/enum_names.hpp"

namespace hyfcq::ground_tracker {
namespace {


/// Linear ramp from 0 (x ≤ x0) to 1 (x ≥ x0 + width); a step at x0 when width is 0.
double ramp(double x, double x0, double width) {
  if (width <= 0.0) return x > x0 ? 1.0 : 0.0;
  return std::clamp((x - x0) / width, 0.0, 1.0);
}

}  // namespace

std::string Config::validate() const {
  if (!is_non_negative_finite(yaw_gain_k_y)) return "yaw_gain_k_y must be finite and >= 0";
  if (!is_non_negative_finite(position_gain_k_p)) return "position_gain_k_p must be finite and >= 0";
  if (!is_non_negative_finite(throttle_gain_k_thr)) return "throttle_gain_k_thr must be finite and >= 0";
  if (!(std::isfinite(speed_per_throttle_mps) && speed_per_throttle_mps > 0.0)) {
    return "speed_per_throttle_mps must be finite and > 0";
  }
  if (!std::isfinite(speed_offset_mps)) return "speed_offset_mps must be finite";
  if (!in_unit_interval(throttle_max)) return "throttle_max must be in [0, 1]";
  if (!is_non_negative_finite(yaw_rate_max_radps)) return "yaw_rate_max_radps must be finite and >= 0";
  if (!is_non_negative_finite(position_deadband_m)) return "position_deadband_m must be finite and >= 0";
  if (!is_non_negative_finite(weight_blend_width_m)) return "weight_blend_width_m must be finite and >= 0";
  if (!is_non_negative_finite(setpoint_rest_speed_mps)) return "setpoint_rest_speed_mps must be finite and >= 0";
  if (!(std::isfinite(behind_angle_moving_rad) && behind_angle_moving_rad >= kPi / 2.0 &&
        behind_angle_moving_rad <= kPi)) {
    return "behind_angle_moving_rad must be in [pi/2, pi]";
  }
  if (!(std::isfinite(position_error_threshold_m) &&
        position_error_threshold_m >= position_deadband_m + weight_blend_width_m)) {
    return "position_error_threshold_m must be >= position_deadband_m + weight_blend_width_m";
  }
  if (!in_unit_interval(lambda_p_small_error)) return "lambda_p_small_error must be in [0, 1]";
  if (!in_unit_interval(lambda_p_large_error)) return "lambda_p_large_error must be in [0, 1]";
  if (!is_non_negative_finite(turn_throttle_full_rad) ||
      !(std::isfinite(turn_throttle_zero_rad) &&
        turn_throttle_zero_rad >= turn_throttle_full_rad)) {
    return "need 0 <= turn_throttle_full_rad <= turn_throttle_zero_rad (finite)";
  }
  if (!is_non_negative_finite(turn_min_speed_mps)) return "turn_min_speed_mps must be finite and >= 0";
  return {};
}

const char* to_string(Status status) {
  static constexpr std::array kNames{"ok", "non-finite setpoint", "non-finite state"};
  return enum_name<Status::kNonFiniteState>(status, kNames, "unknown");
}

GroundController::GroundController(const Config& config) : config_(config) {
  require_valid(config_, "ground_tracker::Config");
}

double GroundController::lambda_p(double position_error_m) const {
  const double e = position_error_m;
  const double w = config_.weight_blend_width_m;
  const double small = config_.lambda_p_small_error;
  const double large = config_.lambda_p_large_error;
  return small * ramp(e, config_.position_deadband_m, w) +
         (large - small) * ramp(e, config_.position_error_threshold_m, w);
}

Command GroundController::compute(const Setpoint& setpoint, const State& state) const {
  Adaptation paper;
  paper.speed_per_throttle_mps = config_.speed_per_throttle_mps;
  paper.speed_offset_mps = config_.speed_offset_mps;
  return compute(setpoint, state, paper);
}

Command GroundController::compute(const Setpoint& setpoint, const State& state,
                                  const Adaptation& adaptation) const {
  Command cmd;
  if (!std::isfinite(adaptation.yaw_rate_feedforward_radps) ||
      !(std::isfinite(adaptation.speed_per_throttle_mps) &&
        adaptation.speed_per_throttle_mps > 0.0) ||
      !std::isfinite(adaptation.speed_offset_mps) ||
      !(std::isfinite(adaptation.yaw_rate_effectiveness) &&
        adaptation.yaw_rate_effectiveness > 0.0) ||
      !(adaptation.speed_limit_mps >= 0.0)) {
    cmd.status = Status::kNonFiniteSetpoint;
    return cmd;
  }
  const double speed_per_throttle = adaptation.speed_per_throttle_mps;
  const double speed_offset = adaptation.speed_offset_mps;
  if (!setpoint.position_m.allFinite() || !setpoint.velocity_mps.allFinite() ||
      !std::isfinite(setpoint.yaw_rad)) {
    cmd.status = Status::kNonFiniteSetpoint;
    return cmd;
  }
  if (!state.position_m.allFinite() || !state.velocity_mps.allFinite() ||
      !std::isfinite(state.yaw_rad)) {
    cmd.status = Status::kNonFiniteState;
    return cmd;
  }

  // Yaw-rate law.
  const Eigen::Vector2d p_e = (setpoint.position_m - state.position_m).head<2>();
  const double p_e_norm = p_e.norm();
  cmd.position_error_m = p_e_norm;
  cmd.yaw_error_desired_rad = angle_diff(setpoint.yaw_rad, state.yaw_rad);
  cmd.lambda_p = lambda_p(p_e_norm);
  if (cmd.lambda_p > 0.0) {
    cmd.yaw_error_position_rad = angle_diff(std::atan2(p_e.y(), p_e.x()), state.yaw_rad);
    const bool setpoint_at_rest =
        setpoint.velocity_mps.head<2>().norm() <= config_.setpoint_rest_speed_mps;
    const double behind_rad = setpoint_at_rest ? kPi / 2.0 : config_.behind_angle_moving_rad;
    if (config_.ignore_small_error_behind && p_e_norm <= config_.position_error_threshold_m &&
        std::abs(cmd.yaw_error_position_rad) > behind_rad) {
      cmd.small_error_behind = true;
      cmd.lambda_p = 0.0;
      cmd.yaw_error_position_rad = 0.0;
    }
  }
  cmd.lambda_d = 1.0 - cmd.lambda_p;
  double yaw_rate_raw = config_.yaw_gain_k_y * (cmd.lambda_d * cmd.yaw_error_desired_rad +
                                                cmd.lambda_p * cmd.yaw_error_position_rad);
  // Skipped when 0 so the paper's law keeps its exact arithmetic (also the sign of a zero).
  if (adaptation.yaw_rate_feedforward_radps != 0.0) {
    yaw_rate_raw += adaptation.yaw_rate_feedforward_radps;
  }
  if (adaptation.yaw_rate_effectiveness != 1.0) {
    yaw_rate_raw /= adaptation.yaw_rate_effectiveness;
  }
  const double yaw_rate =
      std::clamp(yaw_rate_raw, -config_.yaw_rate_max_radps, config_.yaw_rate_max_radps);
  cmd.yaw_rate_saturated = yaw_rate != yaw_rate_raw;
  cmd.body_rates_radps = Eigen::Vector3d(0.0, 0.0, yaw_rate);

  // Adaptive throttle.
  const Eigen::Vector2d u = setpoint.velocity_mps.head<2>() + config_.position_gain_k_p * p_e;
  cmd.speed_target_mps = u.norm();
  // Skipped while infinite so the paper's law keeps its exact arithmetic.
  if (cmd.speed_target_mps > adaptation.speed_limit_mps) {
    cmd.speed_target_mps = adaptation.speed_limit_mps;
  }
  const double throttle_raw = config_.throttle_gain_k_thr *
                              (cmd.speed_target_mps - speed_offset) / speed_per_throttle;

  // Turn-around addition: scale by the heading error of the commanded velocity.
  if (cmd.speed_target_mps > 1e-9) {
    cmd.heading_error_rad = angle_diff(std::atan2(u.y(), u.x()), state.yaw_rad);
    const double abs_err = std::abs(cmd.heading_error_rad);
    const double span = config_.turn_throttle_zero_rad - config_.turn_throttle_full_rad;
    if (abs_err <= config_.turn_throttle_full_rad) {
      cmd.turn_scale = 1.0;
    } else if (span <= 0.0 || abs_err >= config_.turn_throttle_zero_rad) {
      cmd.turn_scale = 0.0;
    } else {
      cmd.turn_scale = 1.0 - (abs_err - config_.turn_throttle_full_rad) / span;
    }
  }
  double throttle_scaled = cmd.turn_scale * throttle_raw;
  if (cmd.turn_scale < 1.0 && p_e_norm > config_.position_error_threshold_m) {
    // No pivoting: keep creeping forward so the robot can turn round at all.
    const double creep = config_.throttle_gain_k_thr *
                         (config_.turn_min_speed_mps - speed_offset) / speed_per_throttle;
    const double floor = std::min(throttle_raw, creep);
    if (throttle_scaled < floor) {
      throttle_scaled = floor;
      cmd.turn_creep = true;
    }
  }
  cmd.throttle = std::clamp(throttle_scaled, 0.0, config_.throttle_max);
  cmd.throttle_saturated = throttle_scaled > config_.throttle_max;
  return cmd;
}

}  // namespace hyfcq::ground_tracker
