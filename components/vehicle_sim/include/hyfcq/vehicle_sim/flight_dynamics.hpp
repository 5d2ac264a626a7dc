#pragma once
/// @file 6-DoF rigid-body flight model with a first-order body-rate loop, first-order motor lag,
/// a throttle -> thrust curve, linear drag, gravity and ground contact (z >= 0).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "hyfcq/common/attitude.hpp"
#include "hyfcq/vehicle_sim/vehicle_config.hpp"

namespace hyfcq::vehicle_sim {

/// Normalized throttle <-> total thrust for F = F_max (K3 u^2 + (1 - K3) u), with F_max chosen
/// so that the hover throttle lifts the mass.
class ThrustCurve {
 public:
  explicit ThrustCurve(const FlightConfig& config);
  /// Total thrust [N] for a normalized throttle (clamped to [0, 1]).
  double thrust_n(double throttle) const;
  /// Throttle in [0, 1] that produces the thrust (saturating).
  double throttle_for(double thrust_n) const;
  double max_thrust_n() const { return max_thrust_n_; }

 private:
  double k3_;
  double max_thrust_n_;
};

/// Flight state (world ENU-like, body FLU).
struct FlightState {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};  ///< body -> world
  Eigen::Vector3d body_rates_radps{Eigen::Vector3d::Zero()};
  double motor_throttle{0.0};  ///< lagged collective throttle
  bool landed{true};
};

/// Command into the flight model (what PX4's rate controller and mixer receive).
struct FlightCommand {
  double throttle{0.0};                                       ///< 0..1
  Eigen::Vector3d body_rates_radps{Eigen::Vector3d::Zero()};  ///< FLU
};

/// Disturbances of one step, set by the simulator (defaults = none).
struct FlightEnvironment {
  /// Thrust multiplier: battery sag times the motors' collective gain error (1 = none).
  double thrust_scale{1.0};
  Eigen::Vector3d wind_world_mps{Eigen::Vector3d::Zero()};  ///< air velocity, world frame
  /// Body-rate bias [rad/s, FLU] the rate loop leaves of a motor torque imbalance.
  Eigen::Vector3d rate_bias_radps{Eigen::Vector3d::Zero()};
};

/// What happened during one step.
struct FlightStepResult {
  bool touched_down{false};
  double touchdown_vertical_speed_mps{0.0};
  bool lifted_off{false};
  Eigen::Vector3d acceleration_mps2{Eigen::Vector3d::Zero()};  ///< world, over the step
};

/// Fixed-step RK4 integrator of the flight model. Pure: state in, state out.
class FlightDynamics {
 public:
  /// @throws std::invalid_argument on non-positive mass, time constants or hover throttle.
  explicit FlightDynamics(const FlightConfig& config);

  /// Advances `state` by dt. `liftoff_allowed` is false outside the FLY configuration: the
  /// vehicle then stays on the ground whatever the thrust.
  FlightStepResult step(FlightState& state, const FlightCommand& command, double dt_s,
                        bool liftoff_allowed,
                        const FlightEnvironment& environment = FlightEnvironment{}) const;

  /// Ground-effect thrust gain at a vehicle height (Cheeseman-Bennett; 1 when off).
  double ground_effect_gain(double height_m) const;
  /// Total thrust [N] at a lagged throttle, height and environment.
  double thrust_n(double motor_throttle, double height_m, const FlightEnvironment& env) const;

  const ThrustCurve& thrust_curve() const { return thrust_curve_; }
  const FlightConfig& config() const { return config_; }

 private:
  struct Derivative;
  Derivative derivative(const FlightState& s, const FlightCommand& c,
                        const FlightEnvironment& env) const;
  void step_on_ground(FlightState& s, const FlightCommand& c, double dt_s,
                      const FlightEnvironment& env) const;

  FlightConfig config_;
  ThrustCurve thrust_curve_;
};

using hyfcq::yaw_of;  ///< hyfcq/common/attitude.hpp
/// Level attitude with the given yaw.
Eigen::Quaterniond level_attitude(double yaw_rad);

}  // namespace hyfcq::vehicle_sim
