#include "hyfcq/vehicle_sim/flight_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hyfcq::vehicle_sim {
namespace {

constexpr double kMinK3 = 1e-9;  ///< below this the thrust curve is treated as linear
/// Cheeseman-Bennett is used down to z = R / 2 (gain 4/3); closer it diverges.
constexpr double kGroundEffectMinHeightPerRadius = 0.5;

double clamp01(double u) { return std::clamp(u, 0.0, 1.0); }

}  // namespace

Eigen::Quaterniond level_attitude(double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
}

// ------------------------------------------------------------------------------- ThrustCurve

ThrustCurve::ThrustCurve(const FlightConfig& config)
    : k3_(std::clamp(config.thrust_curve_k3, 0.0, 1.0)) {
  const double u = config.hover_throttle;
  if (!(u > 0.0 && u < 1.0)) {
    throw std::invalid_argument("FlightConfig: hover_throttle must be in (0, 1)");
  }
  const double normalized = k3_ * u * u + (1.0 - k3_) * u;
  max_thrust_n_ = config.mass_kg * config.gravity_mps2 / normalized;
}

double ThrustCurve::thrust_n(double throttle) const {
  const double u = clamp01(throttle);
  return max_thrust_n_ * (k3_ * u * u + (1.0 - k3_) * u);
}

double ThrustCurve::throttle_for(double thrust_n) const {
  const double f = std::clamp(thrust_n / max_thrust_n_, 0.0, 1.0);
  if (k3_ < kMinK3) return f;
  const double b = 1.0 - k3_;
  return clamp01((-b + std::sqrt(b * b + 4.0 * k3_ * f)) / (2.0 * k3_));
}

// ------------------------------------------------------------------------------- dynamics

struct FlightDynamics::Derivative {
  Eigen::Vector3d d_position;
  Eigen::Vector3d d_velocity;
  Eigen::Vector4d d_quaternion;  ///< (w, x, y, z)
  Eigen::Vector3d d_rates;
  double d_motor{0.0};
};

FlightDynamics::FlightDynamics(const FlightConfig& config)
    : config_(config), thrust_curve_(config) {
  if (!(config.mass_kg > 0.0) || !(config.rate_time_constant_s > 0.0) ||
      !(config.motor_time_constant_s > 0.0) || !(config.gravity_mps2 > 0.0)) {
    throw std::invalid_argument("FlightConfig: mass, gravity and time constants must be > 0");
  }
  if (!(config.battery_end_thrust_fraction > 0.0 && config.battery_end_thrust_fraction <= 1.0) ||
      !(config.battery_sag_duration_s > 0.0) || !(config.ground_effect_rotor_radius_m >= 0.0) ||
      !std::isfinite(config.ground_effect_rotor_height_m)) {
    throw std::invalid_argument(
        "FlightConfig: need 0 < battery_end_thrust_fraction <= 1, battery_sag_duration_s > 0, "
        "ground_effect_rotor_radius_m >= 0");
  }
}

double FlightDynamics::ground_effect_gain(double height_m) const {
  const double radius = config_.ground_effect_rotor_radius_m;
  if (!(radius > 0.0)) return 1.0;
  const double z = std::max(height_m + config_.ground_effect_rotor_height_m,
                            kGroundEffectMinHeightPerRadius * radius);
  const double ratio = radius / (4.0 * z);
  return 1.0 / (1.0 - ratio * ratio);
}

double FlightDynamics::thrust_n(double motor_throttle, double height_m,
                                const FlightEnvironment& env) const {
  return thrust_curve_.thrust_n(motor_throttle) * env.thrust_scale * ground_effect_gain(height_m);
}

FlightDynamics::Derivative FlightDynamics::derivative(const FlightState& s,
                                                      const FlightCommand& c,
                                                      const FlightEnvironment& env) const {
  Derivative d;
  const Eigen::Matrix3d R = s.attitude.toRotationMatrix();
  const double thrust = thrust_n(s.motor_throttle, s.position_m.z(), env);
  const Eigen::Vector3d v_body = R.transpose() * (s.velocity_mps - env.wind_world_mps);
  const Eigen::Vector3d drag_body = -config_.linear_drag_per_s.cwiseProduct(v_body);
  d.d_position = s.velocity_mps;
  d.d_velocity = R.col(2) * (thrust / config_.mass_kg) + R * drag_body -
                 Eigen::Vector3d(0.0, 0.0, config_.gravity_mps2);
  // q_dot = 0.5 q ⊗ (0, ω)
  const Eigen::Quaterniond omega(0.0, s.body_rates_radps.x(), s.body_rates_radps.y(),
                                 s.body_rates_radps.z());
  const Eigen::Quaterniond qd = s.attitude * omega;
  d.d_quaternion = 0.5 * Eigen::Vector4d(qd.w(), qd.x(), qd.y(), qd.z());
  d.d_rates = (c.body_rates_radps + env.rate_bias_radps - s.body_rates_radps) /
              config_.rate_time_constant_s;
  d.d_motor = (clamp01(c.throttle) - s.motor_throttle) / config_.motor_time_constant_s;
  return d;
}

namespace {

template <class D>
FlightState advance(const FlightState& s, const D& d, double h) {
  FlightState out = s;
  out.position_m += h * d.d_position;
  out.velocity_mps += h * d.d_velocity;
  Eigen::Vector4d q(s.attitude.w(), s.attitude.x(), s.attitude.y(), s.attitude.z());
  q += h * d.d_quaternion;
  out.attitude = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  out.body_rates_radps += h * d.d_rates;
  out.motor_throttle += h * d.d_motor;
  return out;
}

}  // namespace

void FlightDynamics::step_on_ground(FlightState& s, const FlightCommand& c, double dt_s,
                                    const FlightEnvironment& env) const {
  // Motor lag keeps running (exact first-order discretization).
  const double alpha = 1.0 - std::exp(-dt_s / config_.motor_time_constant_s);
  s.motor_throttle += alpha * (clamp01(c.throttle) - s.motor_throttle);
  // Level on the ground, no rotation, Coulomb friction on the horizontal velocity.
  s.attitude = level_attitude(yaw_of(s.attitude));
  s.body_rates_radps.setZero();
  s.position_m.z() = 0.0;
  s.velocity_mps.z() = 0.0;
  const double normal_accel = std::max(
      0.0, config_.gravity_mps2 - thrust_n(s.motor_throttle, 0.0, env) / config_.mass_kg);
  const double speed = s.velocity_mps.head<2>().norm();
  const double decel = config_.ground_friction_coeff * normal_accel * dt_s;
  if (speed <= decel || speed == 0.0) {
    s.velocity_mps.head<2>().setZero();
  } else {
    s.velocity_mps.head<2>() *= (speed - decel) / speed;
  }
  s.position_m.head<2>() += dt_s * s.velocity_mps.head<2>();
}

FlightStepResult FlightDynamics::step(FlightState& state, const FlightCommand& command_in,
                                      double dt_s, bool liftoff_allowed,
                                      const FlightEnvironment& env) const {
  FlightStepResult result;
  FlightCommand command = command_in;
  command.throttle = std::isfinite(command.throttle) ? clamp01(command.throttle) : 0.0;
  if (!command.body_rates_radps.allFinite()) command.body_rates_radps.setZero();
  command.body_rates_radps = command.body_rates_radps.cwiseMax(-config_.max_body_rate_radps)
                                 .cwiseMin(config_.max_body_rate_radps);
  const Eigen::Vector3d v0 = state.velocity_mps;

  if (state.landed) {
    const double weight = config_.mass_kg * config_.gravity_mps2;
    const double thrust = thrust_n(state.motor_throttle, state.position_m.z(), env);
    if (!(liftoff_allowed && thrust > weight * (1.0 + config_.liftoff_margin))) {
      step_on_ground(state, command, dt_s, env);
      result.acceleration_mps2 = (state.velocity_mps - v0) / dt_s;
      return result;
    }
    state.landed = false;
    result.lifted_off = true;
  }

  const Derivative k1 = derivative(state, command, env);
  const Derivative k2 = derivative(advance(state, k1, 0.5 * dt_s), command, env);
  const Derivative k3 = derivative(advance(state, k2, 0.5 * dt_s), command, env);
  const Derivative k4 = derivative(advance(state, k3, dt_s), command, env);
  Derivative sum;
  sum.d_position =
      (k1.d_position + 2.0 * k2.d_position + 2.0 * k3.d_position + k4.d_position) / 6.0;
  sum.d_velocity =
      (k1.d_velocity + 2.0 * k2.d_velocity + 2.0 * k3.d_velocity + k4.d_velocity) / 6.0;
  sum.d_quaternion =
      (k1.d_quaternion + 2.0 * k2.d_quaternion + 2.0 * k3.d_quaternion + k4.d_quaternion) / 6.0;
  sum.d_rates = (k1.d_rates + 2.0 * k2.d_rates + 2.0 * k3.d_rates + k4.d_rates) / 6.0;
  sum.d_motor = (k1.d_motor + 2.0 * k2.d_motor + 2.0 * k3.d_motor + k4.d_motor) / 6.0;
  state = advance(state, sum, dt_s);
  state.attitude.normalize();

  if (state.position_m.z() <= 0.0) {
    // Touchdown: clamp to the ground, level, stop vertical motion.
    result.touched_down = true;
    result.touchdown_vertical_speed_mps = state.velocity_mps.z();
    state.position_m.z() = 0.0;
    state.velocity_mps.z() = 0.0;
    state.attitude = level_attitude(yaw_of(state.attitude));
    state.body_rates_radps.setZero();
    state.landed = true;
  }
  result.acceleration_mps2 = (state.velocity_mps - v0) / dt_s;
  return result;
}

}  // namespace hyfcq::vehicle_sim
