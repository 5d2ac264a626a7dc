#pragma once
/// @file Time-driven emulation of the PX4 v1.14 behaviour the stack relies on. Pure logic: every
/// call takes the current time; no clocks, no DDS.
///
/// Behaviours and their sources (PX4-Autopilot v1.14; "docs" = docs.px4.io/v1.14). Where a rule
/// could not be confirmed from v1.14 sources in this project, it says "not confirmed".
/// 1. uXRCE-DDS topics (src/modules/uxrce_dds_client/dds_topics.yaml, v1.14): PX4 publishes
///    vehicle_status, vehicle_odometry, sensor_combined, vehicle_local/global_position,
///    vehicle_attitude, vehicle_control_mode, failsafe_flags, timesync_status, ... but NOT
///    vehicle_command_ack and NOT vehicle_land_detected (both were added after v1.14). So the
///    acks returned here are never published: the bridge infers a command's outcome from
///    nav_state, and airborne state from odometry. PX4 subscribes fmu/in/vehicle_visual_odometry.
/// 2. vehicle_status rate (commander/Commander.cpp, Commander::run): published when it changed
///    and at least every 500 ms (~2 Hz); the rate is the vehicle_sim glue's job.
/// 3. OFFBOARD acceptance (docs flight_modes/offboard; commander offboard signal check): the
///    OffboardControlMode stream must arrive faster than 2 Hz and have run about 1 s, and the
///    estimate the selected setpoint needs must be valid (body rates: attitude; modelled as
///    `local_position_valid`). Refused mode changes answer TEMPORARILY_REJECTED (Commander::
///    handle_command, DO_SET_MODE: transition denied -> TEMPORARILY_REJECTED).
/// 4. AUTO_LOITER / Hold (DO_SET_MODE 1/4/3) needs a valid local AND global position
///    (commander/ModeUtil/mode_requirements.cpp: AUTO_LOITER requires global position). Indoor
///    without GPS or a set EKF origin (`global_position_valid` false, the default) it is
///    refused and PX4 stays in its current mode.
/// 5. AUTO_LAND (NAV_LAND 21 or DO_SET_MODE 1/4/6) is accepted whenever armed: the emulator
///    lands with local position (horizontal brake + MPC_LAND_SPEED descent). PX4 v1.14 falls
///    back to Descend without position (not emulated; local position is always valid here).
/// 6. Arming (commander arming checks): only when the land detector says landed, and only if
///    the selected mode can run (OFFBOARD: fresh signal; AUTO_LOITER: global position).
///    Disarm in the air only with the force magic 21196. Arming in a manual mode without RC
///    (COM_RC_IN_MODE) is not modelled.
/// 7. takeoff_time (Commander.cpp, land-detector update): set the first time the land detector
///    reports !landed after arming and kept until disarm (NOT cleared on touchdown).
/// 8. Offboard loss (docs offboard, failsafe/failsafe.cpp fromOffboardLossActParam): the
///    stream older than COM_OF_LOSS_T (default 1.0 s) while in OFFBOARD triggers the
///    COM_OBL_RC_ACT action: 0 Position (default), 1 Altitude, 2 Stabilized, 3 Return, 4 Land,
///    5 Hold, 6 Terminate, 7 Disarm. Position/Altitude/Stabilized need RC; without RC, and
///    Hold/Return without a global position, the failsafe mode fallback degrades to Land
///    (FailsafeBase mode fallback: the chain is not confirmed in detail; Land is what the
///    emulator does). The failsafe flag clears when the stream is back; PX4 does not return to
///    OFFBOARD by itself (user intention becomes the fallback mode).
/// 9. Hold / position fallback (mc_pos_control, FlightTaskAuto loiter): brakes and holds
///    position; the emulator holds the position at entry with a PD law (braking included).
/// 10. Land detector (land_detector/MulticopterLandDetector.cpp): ground contact = low thrust
///    and |vz| < LNDMC_Z_VEL_MAX and |v_xy| < LNDMC_XY_VEL_MAX; maybe landed = ground contact
///    and |rates| < LNDMC_ROT_MAX; landed = maybe landed held; each stage held for a third of
///    LNDMC_TRIG_TIME (the split into thirds is not confirmed from v1.14 sources). Its inputs
///    here are the commanded throttle and the true velocity / rates (PX4 uses its estimate).
/// 11. Auto-disarm (commander, COM_DISARM_LAND default 2 s, COM_DISARM_PRFLT default 10 s):
///    disarms after landed for COM_DISARM_LAND, or armed without take-off for
///    COM_DISARM_PRFLT; <= 0 disables. The robot crawls armed: both must be -1 (defaults here).
#include <Eigen/Core>
#include <cstdint>

#include "hyfcq/vehicle_sim/flight_dynamics.hpp"
#include "hyfcq/vehicle_sim/sim_types.hpp"
#include "hyfcq/vehicle_sim/vehicle_config.hpp"

namespace hyfcq::vehicle_sim {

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
  /// The COM_OBL_RC_ACT action this emulator takes on offboard loss, after the fallbacks.
  NavState offboard_loss_mode() const;
  /// True if the OffboardControlMode stream is fresh (> min rate) and has run >= warm-up.
  bool offboard_signal_valid(int64_t now_ns) const;
  uint32_t rejected_setpoints() const { return rejected_setpoints_; }

 private:
  void set_nav_state(NavState s, int64_t now_ns);
  void enter_hold(int64_t now_ns, const TruthState& truth, bool failsafe);
  void enter_land(int64_t now_ns, const TruthState& truth, bool failsafe);
  void disarm();
  void update_land_detector(int64_t now_ns, const TruthState& truth);
  bool mode_can_run(NavState mode, int64_t now_ns) const;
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
  bool ground_contact_{true};
  bool maybe_landed_{true};
  int64_t ground_contact_candidate_since_ns_{-1};  ///< raw ground-contact condition since
  int64_t maybe_landed_since_ns_{-1};              ///< stage 1 held + rates low since
  int64_t landed_since_ns_{-1};                    ///< stage 2 held since
  int64_t airborne_since_ns_{-1};                  ///< raw condition false since
  int64_t landed_at_ns_{0};                        ///< time `landed_` last became true

  bool has_stream_{false};
  int64_t stream_start_ns_{0};
  int64_t last_stream_ns_{0};

  bool has_setpoint_{false};
  RatesSetpointIn setpoint_{};
  uint32_t rejected_setpoints_{0};

  Eigen::Vector3d hold_position_m_{Eigen::Vector3d::Zero()};
  double hold_yaw_rad_{0.0};
};

}  // namespace hyfcq::vehicle_sim
