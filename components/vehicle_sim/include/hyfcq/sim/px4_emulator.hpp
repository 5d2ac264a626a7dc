#pragma once
/// @file Time-driven emulation of the PX4 behaviour the stack relies on: arming, OFFBOARD
/// acceptance after a warm-up of the OffboardControlMode stream, the offboard-loss failsafe
/// (COM_OF_LOSS_T -> hold), rate-setpoint pass-through and a simple internal position hold.
/// Pure logic: every call takes the current time; no clocks, no DDS.
#include <Eigen/Core>
#include <cstdint>

#include "hyfcq/sim/flight_dynamics.hpp"
#include "hyfcq/sim/sim_types.hpp"
#include "hyfcq/sim/vehicle_config.hpp"

namespace hyfcq::sim {

/// What the emulated autopilot sends to the motors / mixer.
struct ActuatorDemand {
  bool motors_on{false};
  double throttle{0.0};                                       ///< normalized 0..1
  Eigen::Vector3d body_rates_radps{Eigen::Vector3d::Zero()};  ///< body FLU
};

class Px4Emulator {
 public:
  /// `flight` gives mass and thrust curve for the internal position hold.
  Px4Emulator(const Px4Config& config, const FlightConfig& flight);

  /// fmu/in/offboard_control_mode arrived at now_ns.
  void on_offboard_control_mode(const OffboardControlModeIn& msg, int64_t now_ns);
  /// fmu/in/vehicle_rates_setpoint (PX4 FRD). Non-finite setpoints are dropped and counted.
  void on_rates_setpoint(const RatesSetpointIn& msg, int64_t now_ns);
  /// fmu/in/vehicle_command; returns the ack PX4 would publish.
  VehicleCommandAck on_vehicle_command(const VehicleCommandIn& cmd, int64_t now_ns,
                                       const TruthState& truth);
  /// Time-driven logic (offboard loss, land detection bookkeeping). Call every step.
  void update(int64_t now_ns, const TruthState& truth);
  /// Motor demand for the current mode, given the (ground-truth) state.
  ActuatorDemand demand(const TruthState& truth) const;

  Px4Status status(int64_t now_ns) const;
  /// True if the OffboardControlMode stream is fresh (> min rate) and has run >= warm-up.
  bool offboard_signal_valid(int64_t now_ns) const;
  uint32_t rejected_setpoints() const { return rejected_setpoints_; }

 private:
  void set_nav_state(NavState s, int64_t now_ns);
  void enter_hold(int64_t now_ns, const TruthState& truth, bool failsafe);
  ActuatorDemand position_hold(const TruthState& truth, const Eigen::Vector3d& target_m,
                               const Eigen::Vector3d& target_velocity_mps, bool hold_z) const;
  bool stream_fresh(int64_t now_ns) const;

  Px4Config config_;
  FlightConfig flight_;
  ThrustCurve thrust_curve_;

  ArmingState arming_state_{ArmingState::kStandby};
  NavState nav_state_{NavState::kManual};
  int64_t nav_state_timestamp_ns_{0};
  int64_t armed_time_ns_{0};
  int64_t takeoff_time_ns_{0};
  bool failsafe_{false};
  bool landed_{true};

  bool has_stream_{false};
  int64_t stream_start_ns_{0};
  int64_t last_stream_ns_{0};

  bool has_setpoint_{false};
  RatesSetpointIn setpoint_{};
  uint32_t rejected_setpoints_{0};

  Eigen::Vector3d hold_position_m_{Eigen::Vector3d::Zero()};
  double hold_yaw_rad_{0.0};
};

}  // namespace hyfcq::sim
