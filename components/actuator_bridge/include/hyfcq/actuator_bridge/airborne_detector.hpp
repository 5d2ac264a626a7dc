#pragma once
/// @file "Is the vehicle in the air?" for the bridge (pure, time driven).
///
/// PX4 v1.14 does not publish vehicle_land_detected over uXRCE-DDS (it is not in v1.14's
/// dds_topics.yaml), and VehicleStatus.takeoff_time stays set until disarm, so neither can say
/// "landed" after a touchdown. The bridge therefore decides from what it has:
/// - disarmed: on the ground;
/// - armed and on the ground: the odometry height is the ground reference (it follows the
///   floor while crawling: down at once, up slowly and only without vertical motion); airborne
///   once the height is more than `takeoff_height_m` above it;
/// - airborne: landed again when, for `landed_time_ns`, the vertical speed is below
///   `landed_speed_mps` AND either the height is within `landed_height_m` of the reference or
///   the commanded throttle is below `landed_throttle` (touchdown on a higher surface; the
///   land-detector idea of PX4's MulticopterLandDetector: low thrust + no vertical motion).
/// Without fresh odometry the last decision is kept (conservative: airborne stays airborne).
/// A bridge that starts while PX4 is already armed (restarted after a crash, perhaps in the air)
/// has not seen the ground: the first arming state it hears is "armed", so it starts airborne,
/// with `joined_ground_z_m` as the ground reference (the odometry origin is where the VIO
/// started, on the floor); a touchdown elsewhere is found by the low-thrust test. (A restarted
/// bridge that took the hovering height for the ground sent zero thrust in the air: issue 14.)
#include <cstdint>
#include <optional>

namespace hyfcq::actuator_bridge {

/// Detector configuration (est. values for a 1-kg class vehicle with a VIO). The heights
/// cover the VIO's height drift over a flight and a touchdown bounce (0.12 / 0.06 m were too
/// tight under the simulator's nominal profile: a bounce read as a new take-off).
struct AirborneDetectorConfig {
  double takeoff_height_m{0.20};  ///< above the ground reference = airborne
  double landed_height_m{0.10};   ///< within this of the reference counts as on the ground
  double landed_speed_mps{0.15};  ///< |vz| below this counts as still
  double landed_throttle{0.25};   ///< commanded throttle below this counts as low thrust
  int64_t landed_time_ns{500'000'000};  ///< conditions held this long = landed
  double ground_follow_time_s{2.0};  ///< on the ground, the reference follows z up this slowly
  double joined_ground_z_m{0.0};  ///< ground reference when joining an armed vehicle [m]
};

/// The detector. Feed odometry (ENU, z up) and the arming state; query airborne().
class AirborneDetector {
 public:
  explicit AirborneDetector(AirborneDetectorConfig config = {});

  /// PX4 arming state changed / confirmed (every status). Before the first call the arming
  /// state is unknown; a first call with armed = true means the vehicle was armed before this
  /// detector started: airborne, over the ground reference joined_ground_z_m.
  void on_armed(bool armed);
  /// An odometry sample: height z [m] (up) and vertical speed vz [m/s] (up) at now_ns, and
  /// the throttle the bridge currently forwards.
  void on_odometry(double z_m, double vz_mps, double throttle, int64_t now_ns);

  bool airborne() const { return airborne_; }
  /// Ground reference height [m] (nullopt before the first odometry sample).
  std::optional<double> ground_z_m() const { return ground_z_m_; }

 private:
  AirborneDetectorConfig config_;
  std::optional<bool> armed_;  ///< nullopt: no PX4 status yet
  bool airborne_{false};
  std::optional<double> ground_z_m_;
  int64_t still_since_ns_{-1};
  int64_t last_ns_{-1};
};

}  // namespace hyfcq::actuator_bridge
