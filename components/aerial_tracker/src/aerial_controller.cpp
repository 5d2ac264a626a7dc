#include "hyfcq/aerial_tracker/aerial_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/config_checks.hpp"
#include "hyfcq/common/enum_names.hpp"
#include "hyfcq/common/units.hpp"

namespace hyfcq::aerial_tracker {
namespace {

constexpr double kMaxTiltAllowedRad = 1.4;  ///< keeps z_B away from the horizon (~80°)
constexpr double kMinQuaternionNorm = 0.5;  ///< below: the orientation is garbage
constexpr int64_t kHistoryHorizonNs = 1'000'000'000;
constexpr size_t kMaxHistory = 1000;

Eigen::Vector3d clamp_norm(const Eigen::Vector3d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm && n > 0.0 ? Eigen::Vector3d(v * (max_norm / n)) : v;
}

Eigen::Vector3d clamp_each(const Eigen::Vector3d& v, double limit) {
  return v.cwiseMax(-limit).cwiseMin(limit);
}


}  // namespace

std::string Config::validate() const {
  if (!is_positive_finite(gravity_mps2)) return "gravity_mps2 must be > 0";
  if (!(position_gain_kp.allFinite() && (position_gain_kp.array() >= 0.0).all())) {
    return "position_gain_kp must be finite and >= 0";
  }
  if (!(velocity_gain_kv.allFinite() && (velocity_gain_kv.array() >= 0.0).all())) {
    return "velocity_gain_kv must be finite and >= 0";
  }
  if (!is_positive_finite(max_position_error_m)) return "max_position_error_m must be > 0";
  if (!is_positive_finite(max_velocity_error_mps)) return "max_velocity_error_mps must be > 0";
  if (!(max_tilt_rad > 0.0 && max_tilt_rad <= kMaxTiltAllowedRad)) {
    return "max_tilt_rad must be in (0, 1.4]";
  }
  if (!is_positive_finite(min_collective_acc_mps2)) return "min_collective_acc_mps2 must be > 0";
  if (!(std::isfinite(attitude_gain_k_ang) && attitude_gain_k_ang >= 0.0)) {
    return "attitude_gain_k_ang must be finite and >= 0";
  }
  if (!is_positive_finite(max_feedback_rate_radps)) return "max_feedback_rate_radps must be > 0";
  if (!is_positive_finite(max_body_rate_radps)) return "max_body_rate_radps must be > 0";
  if (!(throttle_min >= 0.0 && throttle_min < throttle_max && throttle_max <= 1.0)) {
    return "need 0 <= throttle_min < throttle_max <= 1";
  }
  if (!(thrust_delay_min_s >= 0.0 && thrust_delay_min_s <= thrust_delay_max_s &&
        thrust_delay_max_s < 1.0)) {
    return "need 0 <= thrust_delay_min_s <= thrust_delay_max_s < 1 s";
  }
  const std::string thrust_problem = thrust.validate();
  if (!thrust_problem.empty()) return "thrust: " + thrust_problem;
  if (thrust.gravity_mps2 != gravity_mps2) return "thrust.gravity_mps2 must equal gravity_mps2";
  return {};
}

const char* to_string(Status status) {
  static constexpr std::array kNames{"ok", "non-finite setpoint (holding position)",
                                     "invalid state"};
  return enum_name<Status::kInvalidState>(status, kNames, "unknown");
}

AerialController::AerialController(const Config& config)
    : config_(config),
      estimator_((config.validate().empty() ? config.thrust : ThrustEstimatorConfig{})) {
  require_valid(config_, "aerial_tracker::Config");
}

void AerialController::reset_thrust_estimate() {
  estimator_.reset();
  throttle_history_.clear();
}

void AerialController::reset_thrust_estimate(double hover_throttle) {
  estimator_.reset(hover_throttle);
  throttle_history_.clear();
}

Command AerialController::compute(const Setpoint& setpoint, const State& state, int64_t now_ns) {
  const bool state_ok = state.position_m.allFinite() && state.velocity_mps.allFinite() &&
                        state.orientation.coeffs().allFinite() &&
                        state.orientation.norm() > kMinQuaternionNorm;
  if (!state_ok) {
    Command cmd;
    cmd.status = Status::kInvalidState;
    cmd.thrust_to_acc_mps2 = estimator_.thrust_to_acc_mps2();
    cmd.throttle =
        std::clamp(estimator_.hover_throttle(), config_.throttle_min, config_.throttle_max);
    return cmd;  // not recorded: no IMU pairing against a blind command
  }
  State s = state;
  s.orientation.normalize();

  const bool setpoint_ok = setpoint.position_m.allFinite() && setpoint.velocity_mps.allFinite() &&
                           setpoint.acceleration_mps2.allFinite() &&
                           setpoint.jerk_mps3.allFinite() && std::isfinite(setpoint.yaw_rad) &&
                           std::isfinite(setpoint.yaw_rate_radps);
  Command cmd;
  if (setpoint_ok) {
    cmd = compute_valid(setpoint, s);
  } else {
    Setpoint hold;
    hold.position_m = s.position_m;
    hold.yaw_rad = yaw_of(s.orientation);
    cmd = compute_valid(hold, s);
    cmd.status = Status::kNonFiniteSetpoint;
  }
  record_throttle(cmd.throttle, now_ns);
  return cmd;
}

Command AerialController::compute_valid(const Setpoint& sp, const State& s) const {
  Command cmd;
  const double g = config_.gravity_mps2;

  // Cascaded P-P position → velocity loop with clamps, feed-forward and gravity.
  const Eigen::Vector3d e_p =
      clamp_norm(sp.position_m - s.position_m, config_.max_position_error_m);
  const Eigen::Vector3d v_c = sp.velocity_mps + config_.position_gain_kp.cwiseProduct(e_p);
  const Eigen::Vector3d e_v = clamp_norm(v_c - s.velocity_mps, config_.max_velocity_error_mps);
  Eigen::Vector3d a = config_.velocity_gain_kv.cwiseProduct(e_v) + sp.acceleration_mps2 +
                      Eigen::Vector3d(0.0, 0.0, g);

  // Minimum vertical acceleration and tilt limit (keep a_z, shrink the horizontal part).
  if (a.z() < config_.min_collective_acc_mps2) {
    a.z() = config_.min_collective_acc_mps2;
    cmd.tilt_limited = true;
  }
  const double max_horizontal = a.z() * std::tan(config_.max_tilt_rad);
  const double horizontal = a.head<2>().norm();
  if (horizontal > max_horizontal) {
    a.head<2>() *= max_horizontal / horizontal;
    cmd.tilt_limited = true;
  }
  cmd.acceleration_desired_mps2 = a;

  // Collective thrust through the estimated map, projected on the current body z.
  const Eigen::Vector3d z_b_est = s.orientation * Eigen::Vector3d::UnitZ();
  cmd.collective_acc_mps2 = std::max(a.dot(z_b_est), config_.min_collective_acc_mps2);
  cmd.thrust_to_acc_mps2 = estimator_.thrust_to_acc_mps2();
  const double throttle_raw = cmd.collective_acc_mps2 / cmd.thrust_to_acc_mps2;
  cmd.throttle = std::clamp(throttle_raw, config_.throttle_min, config_.throttle_max);
  cmd.throttle_saturated = throttle_raw > config_.throttle_max;

  // Desired attitude from a and ψ_ref, and its derivative from jerk and ψ̇_ref.
  const double a_norm = a.norm();
  const Eigen::Vector3d z_b = a / a_norm;
  const double cy = std::cos(sp.yaw_rad), sy = std::sin(sp.yaw_rad);
  const Eigen::Vector3d x_c(cy, sy, 0.0);
  const Eigen::Vector3d x_c_dot = sp.yaw_rate_radps * Eigen::Vector3d(-sy, cy, 0.0);
  const Eigen::Vector3d n = z_b.cross(x_c);
  const double n_norm = n.norm();  // ≥ cos(max_tilt) > 0 by the tilt limit
  const Eigen::Vector3d y_b = n / n_norm;
  const Eigen::Vector3d x_b = y_b.cross(z_b);
  Eigen::Matrix3d r_d;
  r_d << x_b, y_b, z_b;
  cmd.attitude_desired = Eigen::Quaterniond(r_d).normalized();

  // Jerk feed-forward is dropped while the acceleration is being limited.
  const Eigen::Vector3d jerk = cmd.tilt_limited ? Eigen::Vector3d::Zero() : sp.jerk_mps3;
  const Eigen::Vector3d z_b_dot = (jerk - z_b * z_b.dot(jerk)) / a_norm;
  const Eigen::Vector3d n_dot = z_b_dot.cross(x_c) + z_b.cross(x_c_dot);
  const Eigen::Vector3d y_b_dot = (n_dot - y_b * y_b.dot(n_dot)) / n_norm;
  const Eigen::Vector3d x_b_dot = y_b_dot.cross(z_b) + y_b.cross(z_b_dot);
  cmd.feedforward_rates_radps = 0.5 * Eigen::Vector3d(z_b.dot(y_b_dot) - y_b.dot(z_b_dot),
                                                      x_b.dot(z_b_dot) - z_b.dot(x_b_dot),
                                                      y_b.dot(x_b_dot) - x_b.dot(y_b_dot));

  // Attitude error feedback (quaternion P law) plus rotated feed-forward.
  const Eigen::Quaterniond q_e = (s.orientation.conjugate() * cmd.attitude_desired).normalized();
  const double sign = q_e.w() >= 0.0 ? 1.0 : -1.0;
  const Eigen::Vector3d w_fb = clamp_each(2.0 * config_.attitude_gain_k_ang * sign * q_e.vec(),
                                          config_.max_feedback_rate_radps);
  cmd.body_rates_radps =
      clamp_each(w_fb + q_e * cmd.feedforward_rates_radps, config_.max_body_rate_radps);
  return cmd;
}

void AerialController::record_throttle(double throttle, int64_t stamp_ns) {
  if (!throttle_history_.empty() && stamp_ns < throttle_history_.back().stamp_ns) {
    throttle_history_.clear();  // time went backwards (replay restart): start over
  }
  throttle_history_.push_back({stamp_ns, throttle});
  while (!throttle_history_.empty() &&
         (throttle_history_.front().stamp_ns < stamp_ns - kHistoryHorizonNs ||
          throttle_history_.size() > kMaxHistory)) {
    throttle_history_.pop_front();
  }
}

bool AerialController::add_imu_sample(const Eigen::Vector3d& specific_force_body_mps2,
                                      int64_t stamp_ns) {
  if (!estimation_enabled_ || !specific_force_body_mps2.allFinite()) return false;
  const auto earliest = stamp_ns - static_cast<int64_t>(config_.thrust_delay_max_s * kNsPerS);
  const auto latest = stamp_ns - static_cast<int64_t>(config_.thrust_delay_min_s * kNsPerS);
  // Most recent throttle commanded inside [t - delay_max, t - delay_min].
  for (auto it = throttle_history_.rbegin(); it != throttle_history_.rend(); ++it) {
    if (it->stamp_ns > latest) continue;
    if (it->stamp_ns < earliest) return false;
    return estimator_.update(it->throttle, specific_force_body_mps2.z());
  }
  return false;
}

}  // namespace hyfcq::aerial_tracker
