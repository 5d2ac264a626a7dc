#pragma once
/// @file Wind for the flight model: a mean wind plus Dryden turbulence in the low-altitude form
/// of MIL-F-8785C / MIL-HDBK-1797, discretised at the simulator step and seeded.
///
/// Low-altitude Dryden (h in ft, the model's floor h >= 10 ft is used for a robot flying at a
/// few metres): L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2, sigma_u = sigma_v and
/// sigma_w = sigma_u (0.177 + 0.000823 h)^0.4. Spectra (Taylor's frozen turbulence at the
/// advection speed V): H_u(s) = sigma_u sqrt(2 tau_u) / (1 + tau_u s),
/// H_v,w(s) = sigma sqrt(tau) (1 + sqrt(3) tau s) / (1 + tau s)^2, tau = L / V, driven by unit
/// white noise. u lies along the mean wind (world +x if there is none), v to its left, w up.
#include <Eigen/Core>
#include <cstdint>

#include "hyfcq/vehicle_sim/sensors.hpp"
#include "hyfcq/vehicle_sim/vehicle_config.hpp"

namespace hyfcq::vehicle_sim {

/// Turbulence scales derived from a WindConfig.
struct DrydenScales {
  double sigma_u_mps{0.0};
  double sigma_w_mps{0.0};
  double length_u_m{0.0};  ///< = length_v_m
  double length_w_m{0.0};
  double advection_speed_mps{0.0};
};

/// Dryden low-altitude scales at the model's 10 ft floor.
DrydenScales dryden_scales(const WindConfig& config);

/// Seeded wind generator (pure).
class WindModel {
 public:
  /// @throws std::invalid_argument on negative or non-finite speed / sigma.
  WindModel(const WindConfig& config, uint64_t seed);
  /// True if there is any wind (mean or gusts).
  bool active() const { return active_; }
  /// Advances the turbulence by dt and returns the total wind (world frame) [m/s].
  Eigen::Vector3d step(double dt_s);
  /// Current gust in wind axes (u along the mean wind, v left, w up) [m/s].
  Eigen::Vector3d gust_wind_axes_mps() const;
  const DrydenScales& scales() const { return scales_; }

 private:
  WindConfig config_;
  DrydenScales scales_;
  bool active_{false};
  NoiseSource noise_;
  double u_{0.0};
  Eigen::Vector2d v_state_{Eigen::Vector2d::Zero()};  ///< (x1, x2) of the second-order form
  Eigen::Vector2d w_state_{Eigen::Vector2d::Zero()};
  Eigen::Vector3d mean_world_mps_{Eigen::Vector3d::Zero()};
  Eigen::Vector2d u_axis_{1.0, 0.0};
};

}  // namespace hyfcq::vehicle_sim
