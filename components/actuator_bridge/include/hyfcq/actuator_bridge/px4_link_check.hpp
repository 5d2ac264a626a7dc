#pragma once
/// @file Bring-up check of the live PX4 link (pure; the px4_check component feeds it).
///
/// Collects the PX4 samples seen during a check window and judges, per item:
/// - topics present and rates: vehicle_status (PX4 v1.14: 2 Hz + on change), vehicle_odometry
///   (EKF2 output, uXRCE-DDS limit 100 Hz), sensor_combined;
/// - time sync: PX4 stamps vs the local clock (the uXRCE-DDS client maps PX4 time to the agent's
///   clock when UXRCE_DDS_SYNCT = 1; without it the stamps are PX4 boot time and every
///   stamp-based freshness check of the stack fails);
/// - frames: odometry pose frame NED, velocity frame NED or body FRD, a unit quaternion, finite
///   values; at rest the FRD accelerometer z is about -g (a wrong frame shows +g or 0);
/// - status: not in failsafe, preflight checks pass.
/// Every failing item says what to change.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace hyfcq::actuator_bridge {

/// Thresholds of the check.
struct Px4LinkCheckConfig {
  double window_s{5.0};             ///< check duration [s]
  double min_status_hz{1.5};        ///< PX4 v1.14: 2 Hz + on change
  double min_odometry_hz{30.0};     ///< EKF2 output; the trackers want >= 30 Hz (est.)
  double min_imu_hz{50.0};          ///< sensor_combined
  double max_clock_offset_s{0.05};  ///< |local now - PX4 stamp| (median) [s]
  double gravity_tolerance_mps2{1.5};
};

/// One judged item.
struct Px4CheckItem {
  std::string name;
  bool ok{false};
  std::string detail;
};

/// Accumulates samples; report() judges them.
class Px4LinkCheck {
 public:
  explicit Px4LinkCheck(Px4LinkCheckConfig config = {});

  /// vehicle_status: PX4 stamp [us], local receive time [ns].
  void on_status(uint64_t stamp_us, int64_t now_ns, bool failsafe, bool preflight_pass,
                 uint8_t arming_state, uint8_t nav_state);
  /// vehicle_odometry.
  void on_odometry(uint64_t stamp_us, int64_t now_ns, uint8_t pose_frame, uint8_t velocity_frame,
                   const std::array<float, 4>& q, const std::array<float, 3>& position,
                   const std::array<float, 3>& velocity);
  /// sensor_combined: FRD specific force [m/s^2].
  void on_imu(uint64_t stamp_us, int64_t now_ns, const std::array<float, 3>& accel_frd);

  /// Judges what was seen during `elapsed_s`.
  std::vector<Px4CheckItem> report(double elapsed_s) const;
  /// True if every item passed.
  static bool all_ok(const std::vector<Px4CheckItem>& items);
  /// The report as text, one line per item.
  static std::string format(const std::vector<Px4CheckItem>& items);

 private:
  Px4LinkCheckConfig config_;
  uint64_t status_count_{0}, odometry_count_{0}, imu_count_{0};
  std::vector<double> offsets_s_;  ///< local now - PX4 stamp, every sample
  bool any_failsafe_{false};
  bool preflight_pass_{true};
  uint8_t arming_state_{0}, nav_state_{0};
  uint64_t bad_frames_{0}, bad_values_{0};
  uint8_t last_pose_frame_{0}, last_velocity_frame_{0};
  double accel_z_sum_{0.0};
};

}  // namespace hyfcq::actuator_bridge
