#pragma once
/// @file Plain mirrors of the PX4 v1.14 uXRCE-DDS message fields the bridge reads and writes
/// (px4_msgs release/1.14, msg/*.msg). No DDS headers: the component glue copies these field
/// by field into the generated px4_msgs::msg::dds_::<Name>_ types.
///
/// Frames: PX4 uses NED for the world and FRD for the body. Timestamps are microseconds.
#include <array>
#include <cstdint>

namespace hyfcq::px4 {

/// Node-clock nanoseconds -> PX4 timestamp microseconds (never negative).
inline uint64_t ns_to_us(int64_t t_ns) { return t_ns > 0 ? static_cast<uint64_t>(t_ns / 1000) : 0; }

/// VehicleCommand command ids (MAVLink MAV_CMD values used by PX4).
constexpr uint32_t kCmdNavReturnToLaunch = 20;
constexpr uint32_t kCmdNavLand = 21;
constexpr uint32_t kCmdNavTakeoff = 22;
constexpr uint32_t kCmdDoSetMode = 176;
constexpr uint32_t kCmdComponentArmDisarm = 400;

/// DO_SET_MODE param1: MAV_MODE_FLAG_CUSTOM_MODE_ENABLED.
constexpr float kModeFlagCustomModeEnabled = 1.0f;
/// PX4 custom main modes (DO_SET_MODE param2).
constexpr float kCustomMainModePosctl = 3.0f;
constexpr float kCustomMainModeAuto = 4.0f;
constexpr float kCustomMainModeOffboard = 6.0f;
/// PX4 custom AUTO sub modes (DO_SET_MODE param3).
constexpr float kCustomSubModeAutoLoiter = 3.0f;

/// VehicleStatus.nav_state values used here.
constexpr uint8_t kNavStatePosctl = 2;
constexpr uint8_t kNavStateAutoLoiter = 4;
constexpr uint8_t kNavStateOffboard = 14;
/// VehicleStatus.arming_state values.
constexpr uint8_t kArmingStateStandby = 1;
constexpr uint8_t kArmingStateArmed = 2;

/// VehicleOdometry frame ids.
constexpr uint8_t kPoseFrameNed = 1;
constexpr uint8_t kPoseFrameFrd = 2;
constexpr uint8_t kVelocityFrameNed = 1;
constexpr uint8_t kVelocityFrameFrd = 2;
constexpr uint8_t kVelocityFrameBodyFrd = 3;

/// px4_msgs/VehicleCommand (v1.14 layout; v1.15 widens source_component to u16).
struct VehicleCommand {
  uint64_t timestamp_us{0};
  float param1{0.0f};
  float param2{0.0f};
  float param3{0.0f};
  float param4{0.0f};
  double param5{0.0};
  double param6{0.0};
  float param7{0.0f};
  uint32_t command{0};
  uint8_t target_system{1};
  uint8_t target_component{1};
  uint8_t source_system{1};
  uint8_t source_component{1};
  uint8_t confirmation{0};
  bool from_external{true};
};

/// px4_msgs/OffboardControlMode (v1.14: `actuator`; v1.15 splits it).
struct OffboardControlMode {
  uint64_t timestamp_us{0};
  bool position{false};
  bool velocity{false};
  bool acceleration{false};
  bool attitude{false};
  bool body_rate{false};
  bool actuator{false};
};

/// px4_msgs/VehicleRatesSetpoint: body rates FRD [rad/s], normalized thrust in body FRD
/// (a multicopter thrusts along -z, so thrust_body = {0, 0, -throttle}).
struct VehicleRatesSetpoint {
  uint64_t timestamp_us{0};
  float roll{0.0f};
  float pitch{0.0f};
  float yaw{0.0f};
  std::array<float, 3> thrust_body{0.0f, 0.0f, 0.0f};
  bool reset_integral{false};
};

/// The VehicleStatus fields the bridge uses.
struct VehicleStatus {
  uint64_t timestamp_us{0};
  uint8_t arming_state{0};
  uint8_t nav_state{0};
  bool failsafe{false};
};

/// px4_msgs/VehicleOdometry (v1.14). NaN marks an invalid field.
struct VehicleOdometry {
  uint64_t timestamp_us{0};
  uint64_t timestamp_sample_us{0};
  uint8_t pose_frame{kPoseFrameNed};
  std::array<float, 3> position{0.0f, 0.0f, 0.0f};
  std::array<float, 4> q{1.0f, 0.0f, 0.0f, 0.0f};  ///< FRD body -> reference, w first
  uint8_t velocity_frame{kVelocityFrameNed};
  std::array<float, 3> velocity{0.0f, 0.0f, 0.0f};
  std::array<float, 3> angular_velocity{0.0f, 0.0f, 0.0f};  ///< body FRD [rad/s]
  std::array<float, 3> position_variance{0.0f, 0.0f, 0.0f};
  std::array<float, 3> orientation_variance{0.0f, 0.0f, 0.0f};
  std::array<float, 3> velocity_variance{0.0f, 0.0f, 0.0f};
  uint8_t reset_counter{0};
  int8_t quality{0};
};

}  // namespace hyfcq::px4
