#include "hyfcq/sim/crawl_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"

namespace hyfcq::sim {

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
                      bool drive_enabled) const {
  if (!std::isfinite(throttle)) throttle = 0.0;
  if (!std::isfinite(yaw_rate_cmd_radps)) yaw_rate_cmd_radps = 0.0;
  const double f = drive_enabled ? std::clamp(throttle, 0.0, 1.0) : 0.0;
  const double speed_target = steady_speed_mps(f);
  const double lateral_target = config_.lateral_drift_mps_per_throttle * f;
  const double a_v = 1.0 - std::exp(-dt_s / config_.speed_time_constant_s);
  const double a_r = 1.0 - std::exp(-dt_s / config_.yaw_rate_time_constant_s);

  const Eigen::Vector2d v_before = world_velocity_mps(s);
  s.forward_speed_mps += a_v * (speed_target - s.forward_speed_mps);
  s.lateral_speed_mps += a_v * (lateral_target - s.lateral_speed_mps);
  const double limit = yaw_rate_limit_radps(s.forward_speed_mps);
  const double r_target = drive_enabled ? std::clamp(yaw_rate_cmd_radps, -limit, limit) : 0.0;
  s.yaw_rate_radps += a_r * (r_target - s.yaw_rate_radps);
  // The limit binds the actual rate too (a decelerating robot cannot keep turning on the spot).
  s.yaw_rate_radps = std::clamp(s.yaw_rate_radps, -limit, limit);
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

}  // namespace hyfcq::sim
