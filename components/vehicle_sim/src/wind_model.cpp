#include "hyfcq/vehicle_sim/wind_model.hpp"

#include <cmath>
#include <stdexcept>

namespace hyfcq::vehicle_sim {
namespace {

constexpr double kFtPerM = 1.0 / 0.3048;
/// MIL-F-8785C low-altitude model floor (valid 10 ft < h < 1000 ft).
constexpr double kLowAltitudeFloor_ft = 10.0;
/// Taylor's hypothesis needs an advection speed; a hovering robot uses this floor (est.).
constexpr double kMinAdvectionSpeed_mps = 1.0;
const double kSqrt3 = std::sqrt(3.0);

/// Output sigma sqrt(tau) / tau^2 (x1 + sqrt(3) tau x2) of the second-order form.
double output_second_order(const Eigen::Vector2d& x, double tau_s, double sigma) {
  return sigma * std::sqrt(tau_s) / (tau_s * tau_s) * (x.x() + kSqrt3 * tau_s * x.y());
}

/// One Euler-Maruyama step of x1' = x2, x2' = -x1 / tau^2 - 2 x2 / tau + n; returns the output
/// of H(s) = sigma sqrt(tau) (1 + sqrt3 tau s) / (1 + tau s)^2.
double step_second_order(Eigen::Vector2d& x, double tau_s, double sigma, double dt_s,
                         double unit_noise) {
  const double x1 = x.x();
  const double x2 = x.y();
  x.x() = x1 + dt_s * x2;
  x.y() = x2 + dt_s * (-x1 / (tau_s * tau_s) - 2.0 * x2 / tau_s) + std::sqrt(dt_s) * unit_noise;
  return output_second_order(x, tau_s, sigma);
}

}  // namespace

DrydenScales dryden_scales(const WindConfig& config) {
  DrydenScales s;
  const double h_ft = kLowAltitudeFloor_ft;
  const double base = 0.177 + 0.000823 * h_ft;
  s.sigma_u_mps = config.gust_sigma_mps;
  s.sigma_w_mps = config.gust_sigma_mps * std::pow(base, 0.4);
  s.length_w_m = h_ft / kFtPerM;
  s.length_u_m = h_ft / std::pow(base, 1.2) / kFtPerM;
  s.advection_speed_mps = std::max(config.mean_speed_mps, kMinAdvectionSpeed_mps);
  return s;
}

WindModel::WindModel(const WindConfig& config, uint64_t seed)
    : config_(config), scales_(dryden_scales(config)), noise_(seed) {
  if (!(config.mean_speed_mps >= 0.0) || !std::isfinite(config.mean_speed_mps) ||
      !(config.gust_sigma_mps >= 0.0) || !std::isfinite(config.gust_sigma_mps) ||
      !std::isfinite(config.mean_direction_rad)) {
    throw std::invalid_argument("WindConfig: speed and gust sigma must be finite and >= 0");
  }
  active_ = config.mean_speed_mps > 0.0 || config.gust_sigma_mps > 0.0;
  u_axis_ =
      Eigen::Vector2d(std::cos(config.mean_direction_rad), std::sin(config.mean_direction_rad));
  mean_world_mps_ = Eigen::Vector3d(config.mean_speed_mps * u_axis_.x(),
                                    config.mean_speed_mps * u_axis_.y(), 0.0);
  if (config.gust_sigma_mps > 0.0) {
    // Start in the stationary distribution (Lyapunov solution P = diag(tau^3 / 4, tau / 4)).
    const double tau_v = scales_.length_u_m / scales_.advection_speed_mps;
    const double tau_w = scales_.length_w_m / scales_.advection_speed_mps;
    u_ = noise_.gaussian(scales_.sigma_u_mps);
    v_state_ = Eigen::Vector2d(noise_.gaussian(std::sqrt(std::pow(tau_v, 3) / 4.0)),
                               noise_.gaussian(std::sqrt(tau_v / 4.0)));
    w_state_ = Eigen::Vector2d(noise_.gaussian(std::sqrt(std::pow(tau_w, 3) / 4.0)),
                               noise_.gaussian(std::sqrt(tau_w / 4.0)));
  }
}

Eigen::Vector3d WindModel::gust_wind_axes_mps() const {
  if (!(config_.gust_sigma_mps > 0.0)) return Eigen::Vector3d::Zero();
  const double tau_v = scales_.length_u_m / scales_.advection_speed_mps;
  const double tau_w = scales_.length_w_m / scales_.advection_speed_mps;
  return {u_, output_second_order(v_state_, tau_v, scales_.sigma_u_mps),
          output_second_order(w_state_, tau_w, scales_.sigma_w_mps)};
}

Eigen::Vector3d WindModel::step(double dt_s) {
  if (!active_) return Eigen::Vector3d::Zero();
  Eigen::Vector3d gust = Eigen::Vector3d::Zero();
  if (config_.gust_sigma_mps > 0.0 && dt_s > 0.0) {
    const double v_adv = scales_.advection_speed_mps;
    const double tau_u = scales_.length_u_m / v_adv;
    // First-order u: exact discretisation keeps the variance sigma_u^2.
    const double a = std::exp(-dt_s / tau_u);
    u_ = a * u_ + scales_.sigma_u_mps * std::sqrt(1.0 - a * a) * noise_.gaussian(1.0);
    gust.x() = u_;
    gust.y() = step_second_order(v_state_, tau_u, scales_.sigma_u_mps, dt_s, noise_.gaussian(1.0));
    gust.z() = step_second_order(w_state_, scales_.length_w_m / v_adv, scales_.sigma_w_mps, dt_s,
                                 noise_.gaussian(1.0));
  }
  const Eigen::Vector2d left(-u_axis_.y(), u_axis_.x());
  const Eigen::Vector2d horizontal = gust.x() * u_axis_ + gust.y() * left;
  return mean_world_mps_ + Eigen::Vector3d(horizontal.x(), horizontal.y(), gust.z());
}

}  // namespace hyfcq::vehicle_sim
