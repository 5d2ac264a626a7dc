#pragma once
/// @file Plain data types of the vehicle simulator: inputs in PX4 conventions (as they arrive on
/// fmu/in/...), outputs in the project's frames (world ENU-like, body FLU). No DDS headers.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace hyfcq::vehicle_sim {

// ------------------------------------------------------------------------------- PX4 constants

/// VehicleStatus::arming_state values (PX4 v1.14).
enum class ArmingState : uint8_t { kStandby = 1, kArmed = 2 };

/// VehicleStatus::nav_state values used by the emulator (PX4 v1.14 numbering).
enum class NavState : uint8_t {
  kManual = 0,
  kPosctl = 2,      ///< position mode (offboard-loss fallback with RC; emulated as a hold)
  kAutoLoiter = 4,  ///< hold: internal position hold in the air, stop on the ground
  kOffboard = 14,
  kAutoLand = 18,
};

/// VehicleCommand ids understood by the emulator (MAVLink numbering).
inline constexpr uint32_t kCmdNavLand = 21;
inline constexpr uint32_t kCmdDoSetMode = 176;
inline constexpr uint32_t kCmdComponentArmDisarm = 400;
/// DO_SET_MODE param1 flag (MAV_MODE_FLAG_CUSTOM_MODE_ENABLED) and PX4 custom main modes.
inline constexpr float kSetModeCustomFlag = 1.0f;
inline constexpr float kPx4MainModeAuto = 4.0f;
inline constexpr float kPx4MainModeOffboard = 6.0f;
inline constexpr float kPx4AutoSubModeLoiter = 3.0f;
/// ARM_DISARM param2 magic that forces a disarm in the air.
inline constexpr float kForceDisarmMagic = 21196.0f;

/// VehicleCommandAck::result values (MAV_RESULT).
enum class CommandResult : uint8_t {
  kAccepted = 0,
  kTemporarilyRejected = 1,
  kDenied = 2,
  kUnsupported = 3,
  kFailed = 4,
};

// ------------------------------------------------------------------------------- inputs (PX4)

/// fmu/in/offboard_control_mode. Only `body_rate` is emulated; a stream without it does not
/// count as an offboard signal.
struct OffboardControlModeIn {
  bool position{false};
  bool velocity{false};
  bool acceleration{false};
  bool attitude{false};
  bool body_rate{true};
  bool actuator{false};
};

/// fmu/in/vehicle_rates_setpoint, PX4 conventions: body FRD rates [rad/s], normalized thrust in
/// body FRD (a multicopter uses thrust_body[2] = -throttle).
struct RatesSetpointIn {
  float roll_radps{0.0f};
  float pitch_radps{0.0f};
  float yaw_radps{0.0f};
  float thrust_body[3]{0.0f, 0.0f, 0.0f};
};

/// fmu/in/vehicle_command (the fields the emulator reads).
struct VehicleCommandIn {
  uint32_t command{0};
  float param1{0.0f};
  float param2{0.0f};
  float param3{0.0f};
};

/// fmu/out/vehicle_command_ack.
struct VehicleCommandAck {
  int64_t timestamp_ns{0};
  uint32_t command{0};
  CommandResult result{CommandResult::kFailed};
};

// ------------------------------------------------------------------------------- morphing

/// Arm configuration set by the servo.
enum class MorphConfiguration : uint8_t { kCrawl = 0, kFly = 1 };

/// Morph state {CRAWL, MORPHING(progress, target), FLY}.
struct MorphStatus {
  enum class Phase : uint8_t { kCrawl = 0, kMorphing = 1, kFly = 2 };
  Phase phase{Phase::kCrawl};
  double progress{0.0};  ///< 0..1 towards `target` while morphing; 1 when settled
  MorphConfiguration target{MorphConfiguration::kCrawl};
};

// ------------------------------------------------------------------------------- state/outputs

/// How the vehicle currently moves.
enum class Locomotion : uint8_t {
  kCrawling = 0,   ///< on the ground, CRAWL configuration: crawler model
  kMorphing = 1,   ///< on the ground, servo moving: no motion
  kLandedFly = 2,  ///< on the ground, FLY configuration: can take off
  kFlying = 3,     ///< airborne: 6-DoF rigid body
};

/// Ground-truth state. World frame ENU-like (z up, ground z = 0), body FLU.
struct TruthState {
  int64_t timestamp_ns{0};
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};        ///< world frame
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};  ///< body FLU -> world
  Eigen::Vector3d body_rates_radps{Eigen::Vector3d::Zero()};    ///< body FLU
  Eigen::Vector3d acceleration_mps2{Eigen::Vector3d::Zero()};   ///< world, kinematic
  double motor_throttle{0.0};  ///< lagged normalized collective throttle 0..1
  bool landed{true};
  Locomotion locomotion{Locomotion::kCrawling};
};

/// Odometry sample (what a VIO/EKF would output), world ENU / body FLU. The glue converts it to
/// PX4's VehicleOdometry (NED/FRD).
struct OdometrySample {
  int64_t timestamp_ns{0};         ///< time it becomes available (sample time + latency)
  int64_t timestamp_sample_ns{0};  ///< time the state was measured
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};  ///< body FLU -> world
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};        ///< world frame
  Eigen::Vector3d body_rates_radps{Eigen::Vector3d::Zero()};    ///< body FLU
  Eigen::Vector3d position_variance_m2{Eigen::Vector3d::Zero()};
  Eigen::Vector3d orientation_variance_rad2{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_variance_m2ps2{Eigen::Vector3d::Zero()};
};

/// IMU sample, body FLU.
struct ImuSample {
  int64_t timestamp_ns{0};
  Eigen::Vector3d specific_force_mps2{Eigen::Vector3d::Zero()};  ///< accelerometer (+g at rest)
  Eigen::Vector3d angular_velocity_radps{Eigen::Vector3d::Zero()};
};

/// One depth-camera frame back-projected to a world-frame point cloud.
struct DepthFrame {
  int64_t timestamp_ns{0};
  Eigen::Vector3d sensor_position_m{Eigen::Vector3d::Zero()};
  /// Sensor frame (x along the optical axis, y left, z up) -> world.
  Eigen::Quaterniond sensor_attitude{Eigen::Quaterniond::Identity()};
  int width_px{0};
  int height_px{0};
  std::vector<Eigen::Vector3f> points_world_m;  ///< valid returns only (0.3-3 m by default)
};

/// A robot-obstacle contact starting (rising edge of contact).
struct CollisionEvent {
  int64_t timestamp_ns{0};
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};  ///< vehicle reference point
  double clearance_m{0.0};  ///< signed obstacle distance of the collision sphere centre
};

/// Touchdown (airborne -> on the ground).
struct TouchdownEvent {
  int64_t timestamp_ns{0};
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  double vertical_speed_mps{0.0};  ///< at impact, negative = downwards
};

/// PX4 status as the emulator would publish it on vehicle_status / vehicle_land_detected.
struct Px4Status {
  ArmingState arming_state{ArmingState::kStandby};
  NavState nav_state{NavState::kManual};
  int64_t nav_state_timestamp_ns{0};
  int64_t armed_time_ns{0};    ///< 0 when disarmed
  int64_t takeoff_time_ns{0};  ///< first lift-off since arming; kept until disarm (PX4 v1.14)
  bool failsafe{false};
  bool offboard_signal_valid{false};  ///< stream fresh and older than the 1 s warm-up
  bool landed{true};
  bool ground_contact{true};  ///< land detector stage 1 (PX4 MulticopterLandDetector)
  bool maybe_landed{true};    ///< land detector stage 2
};

/// Everything the facade reports besides the sample queues.
struct SimStatus {
  int64_t timestamp_ns{0};
  Px4Status px4;
  MorphStatus morph;
  Locomotion locomotion{Locomotion::kCrawling};
  bool in_contact{false};
  bool liftoff_blocked{false};  ///< thrust would lift off but the configuration is not FLY
  uint32_t collision_count{0};
  uint32_t touchdown_count{0};
  uint32_t rejected_servo_commands{0};
};

}  // namespace hyfcq::vehicle_sim
