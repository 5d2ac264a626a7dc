#include "hyfcq/vehicle_sim/crawl_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"

namespace hyfcq::vehicle_sim {
namespace {
/// Below this |forward speed| the robot counts as at rest for stiction [m/s] (est.).
constexpr double kRestSpeed_mps = 0.01;
}  // namespace

CrawlModel::CrawlModel(const CrawlConfig& config) : config_(config) {
  if (!(config.speed_time_constant_s > 0.0) || !(config.yaw_rate_time_constant_s > 0.0) ||
      !(config.max_yaw_rate_radps > 0.0) || !(config.min_turn_radius_m > 0.0) ||
      !(config.linear_throttle_limit > 0.0) || !(config.slip_speed_factor > 0.0)) {
    throw std::invalid_argument("CrawlConfig: time constants, limits and radius must be > 0");
  }
  const double v_at_limit =
      config.speed_gain_mps * config.linear_throttle_limit + config.speed_offset_mps;
  if (!(config.max_speed_mps > v_at_limit)) {
    throw std::invalid_argument(
        "CrawlConfig: max_speed_mps must exceed the speed at the "
        "linear throttle limit");
  }
  if (!(config.track_width_m > 0.0) || !(config.icr_expansion >= 0.5) ||
      !(config.track_efficiency > 0.0 && config.track_efficiency <= 1.5) ||
      !(config.track_efficiency_loss_per_radps >= 0.0) ||
      !(std::abs(config.track_asymmetry) < 1.0) ||
      !std::isfinite(config.icr_longitudinal_offset_m)) {
    throw std::invalid_argument(
        "CrawlConfig: need track_width > 0, icr_expansion >= 0.5, 0 < track_efficiency <= 1.5, "
        "efficiency loss >= 0, |track_asymmetry| < 1");
  }
  if (!(config.deadband_throttle >= 0.0) ||
      !(config.breakaway_throttle >= config.deadband_throttle)) {
    throw std::invalid_argument("CrawlConfig: need 0 <= deadband_throttle <= breakaway_throttle");
  }
  icr_active_ = config.icr_expansion != 1.0 || config.icr_longitudinal_offset_m != 0.0 ||
                config.track_efficiency != 1.0 || config.track_efficiency_loss_per_radps != 0.0 ||
                config.track_asymmetry != 0.0;
}

Eigen::Vector2d CrawlModel::icr_response(double speed_cmd_mps, double yaw_rate_cmd_radps) const {
  if (!icr_active_) return {speed_cmd_mps, yaw_rate_cmd_radps};
  // Track speeds the controller's differential command asks for (nominal geometry).
  const double half_b = 0.5 * config_.track_width_m;
  const double v_left = speed_cmd_mps - yaw_rate_cmd_radps * half_b;
  const double v_right = speed_cmd_mps + yaw_rate_cmd_radps * half_b;
  // Track efficiencies: longitudinal slip grows with the turn rate; asymmetry left / right.
  const double efficiency =
      config_.track_efficiency *
      std::max(0.0, 1.0 - config_.track_efficiency_loss_per_radps * std::abs(yaw_rate_cmd_radps));
  const double a_left = efficiency * (1.0 - config_.track_asymmetry);
  const double a_right = efficiency * (1.0 + config_.track_asymmetry);
  // Track ICRs at x_l = -x_r, x_r = expansion * B / 2 (Martinez et al. 2005).
  const double x_right = config_.icr_expansion * half_b;
  const double x_left = -x_right;
  const double yaw_rate = (a_right * v_right - a_left * v_left) / (x_right - x_left);
  const double forward =
      (a_left * v_left * x_right - a_right * v_right * x_left) / (x_right - x_left);
  return {forward, yaw_rate};
}

double CrawlModel::steady_speed_mps(double throttle) const {
  if (!(throttle > 0.0)) return 0.0;
  const double f = std::min(throttle, 1.0);
  const double f_lin = config_.linear_throttle_limit;
  double v = 0.0;
  if (f <= f_lin) {
    v = config_.speed_gain_mps * f + config_.speed_offset_mps;
  } else {
    // Exponential saturation with matching value and slope at f_lin.
    const double v_lin = config_.speed_gain_mps * f_lin + config_.speed_offset_mps;
    const double headroom = config_.max_speed_mps - v_lin;
    v = v_lin + headroom * (1.0 - std::exp(-config_.speed_gain_mps * (f - f_lin) / headroom));
  }
  return std::max(0.0, v) * config_.slip_speed_factor;
}

double CrawlModel::yaw_rate_limit_radps(double forward_speed_mps) const {
  return std::min(config_.max_yaw_rate_radps,
                  std::abs(forward_speed_mps) / config_.min_turn_radius_m);
}

void CrawlModel::step(CrawlState& s, double throttle, double yaw_rate_cmd_radps, double dt_s,
                      bool drive_enabled, double thrust_scale) const {
  if (!std::isfinite(throttle)) throttle = 0.0;
  if (!std::isfinite(yaw_rate_cmd_radps)) yaw_rate_cmd_radps = 0.0;
  if (!std::isfinite(thrust_scale)) thrust_scale = 1.0;
  const double f = drive_enabled ? std::clamp(throttle, 0.0, 1.0) : 0.0;
  // Stiction with hysteresis: at rest the throttle must exceed the breakaway throttle, a moving
  // robot stops at the deadband (both 0 by default: every positive throttle moves).
  const bool at_rest = std::abs(s.forward_speed_mps) < kRestSpeed_mps;
  const double threshold = at_rest ? config_.breakaway_throttle : config_.deadband_throttle;
  const bool moving = f > threshold;
  double speed_target = moving ? steady_speed_mps(f) : 0.0;
  if (thrust_scale != 1.0) speed_target *= thrust_scale;
  const double drift_target = moving ? config_.lateral_drift_mps_per_throttle * f : 0.0;
  const double a_v = 1.0 - std::exp(-dt_s / config_.speed_time_constant_s);
  const double a_r = 1.0 - std::exp(-dt_s / config_.yaw_rate_time_constant_s);

  const Eigen::Vector2d v_before = world_velocity_mps(s);
  if (!icr_active_) {
    s.forward_speed_mps += a_v * (speed_target - s.forward_speed_mps);
    s.lateral_speed_mps += a_v * (drift_target - s.lateral_speed_mps);
    const double limit = yaw_rate_limit_radps(s.forward_speed_mps);
    const double r_target = drive_enabled ? std::clamp(yaw_rate_cmd_radps, -limit, limit) : 0.0;
    s.yaw_rate_radps += a_r * (r_target - s.yaw_rate_radps);
    // The limit binds the actual rate too (a decelerating robot cannot keep turning on the spot).
    s.yaw_rate_radps = std::clamp(s.yaw_rate_radps, -limit, limit);
  } else {
    // The commanded turn obeys the no-pivot limit; the tracks then slip (ICR model).
    const double limit_cmd = yaw_rate_limit_radps(speed_target);
    const double r_cmd =
        drive_enabled && moving ? std::clamp(yaw_rate_cmd_radps, -limit_cmd, limit_cmd) : 0.0;
    const Eigen::Vector2d response = icr_response(speed_target, r_cmd);
    s.forward_speed_mps += a_v * (response.x() - s.forward_speed_mps);
    const double limit = yaw_rate_limit_radps(s.forward_speed_mps);
    s.yaw_rate_radps += a_r * (response.y() - s.yaw_rate_radps);
    s.yaw_rate_radps = std::clamp(s.yaw_rate_radps, -limit, limit);
    // Lateral slip from the ICR's longitudinal offset, plus the propeller drift.
    const double lateral_target =
        drift_target - config_.icr_longitudinal_offset_m * s.yaw_rate_radps;
    s.lateral_speed_mps += a_v * (lateral_target - s.lateral_speed_mps);
  }
  s.yaw_rad = wrap_angle(s.yaw_rad + dt_s * s.yaw_rate_radps);
  // Trapezoidal position update (average of the world velocities at both ends).
  s.position_m += 0.5 * dt_s * (v_before + world_velocity_mps(s));
}

Eigen::Vector2d CrawlModel::world_velocity_mps(const CrawlState& s) {
  const double c = std::cos(s.yaw_rad);
  const double sn = std::sin(s.yaw_rad);
  return {s.forward_speed_mps * c - s.lateral_speed_mps * sn,
          s.forward_speed_mps * sn + s.lateral_speed_mps * c};
}

}  // namespace hyfcq::vehicle_sim
