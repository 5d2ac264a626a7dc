#pragma once
/// @file Crawler model for the CRAWL configuration: the paper's throttle -> speed remap with a
/// first-order speed lag, a lagged and limited yaw rate (minimum turning radius), wheel slip and
/// a lateral drift proportional to throttle. State on the ground plane. Optional (off by
/// default): ICR skid-steer slip with left/right asymmetry, and stiction with a deadband.
#include <Eigen/Core>

#include "hyfcq/vehicle_sim/vehicle_config.hpp"

namespace hyfcq::vehicle_sim {

/// Planar crawler state (world ENU-like).
struct CrawlState {
  Eigen::Vector2d position_m{Eigen::Vector2d::Zero()};
  double yaw_rad{0.0};
  double forward_speed_mps{0.0};  ///< body x
  double lateral_speed_mps{0.0};  ///< body y (drift)
  double yaw_rate_radps{0.0};
};

/// Crawler dynamics. Pure; fixed step.
class CrawlModel {
 public:
  /// @throws std::invalid_argument on non-positive time constants, limits or radius.
  explicit CrawlModel(const CrawlConfig& config);

  /// Steady-state forward speed [m/s] for a normalized throttle: V = 6.838 F + 0.0016 up to
  /// F = 0.28, then a smooth saturation towards max_speed_mps; 0 for F <= 0. Includes slip.
  double steady_speed_mps(double throttle) const;
  /// Largest |yaw rate| [rad/s] achievable at the given forward speed.
  double yaw_rate_limit_radps(double forward_speed_mps) const;

  /// Advances the state by dt. With `drive_enabled` false (morphing, disarmed) the commands are
  /// ignored and the robot coasts to a stop with the same lags. `thrust_scale` scales the
  /// propeller-driven speed (battery sag; 1 = full battery).
  void step(CrawlState& state, double throttle, double yaw_rate_cmd_radps, double dt_s,
            bool drive_enabled, double thrust_scale = 1.0) const;

  /// Steady (forward speed, yaw rate) of the ICR model for a commanded speed and yaw rate
  /// (identity when the ICR effects are off).
  Eigen::Vector2d icr_response(double speed_cmd_mps, double yaw_rate_cmd_radps) const;
  /// True when one of the ICR slip / asymmetry parameters differs from "no slip".
  bool icr_active() const { return icr_active_; }

  /// World-frame velocity of the state.
  static Eigen::Vector2d world_velocity_mps(const CrawlState& state);

  const CrawlConfig& config() const { return config_; }

 private:
  CrawlConfig config_;
  bool icr_active_{false};
};

}  // namespace hyfcq::vehicle_sim
