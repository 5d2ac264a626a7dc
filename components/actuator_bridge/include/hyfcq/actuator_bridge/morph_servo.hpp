#pragma once
/// @file The morph servo (arm folding) on a PCA9685 channel, with an open-loop estimate of the
/// morph state from the servo's travel time (the servo has no position feedback).
#include <cstdint>
#include <optional>

#include "hyfcq/actuator_bridge/pca9685.hpp"

namespace hyfcq::actuator_bridge {

/// Commanded configuration.
enum class MorphTarget : uint8_t { kCrawl = 0, kFly = 1 };

/// Estimated configuration.
enum class MorphState : uint8_t {
  kUnknown = 0,  ///< never commanded: the arms may be anywhere
  kCrawl,
  kMorphing,
  kFly,
};

/// Printable name.
const char* to_string(MorphState state);

/// Configuration.
struct MorphServoConfig {
  int channel{0};                        ///< PCA9685 channel
  double crawl_angle_rad{0.0};           ///< servo angle of the crawl configuration
  double fly_angle_rad{1.5707963267949};  ///< servo angle of the flight configuration
  double travel_time_s{1.5};             ///< full crawl <-> fly travel
  ServoCalibration calibration{};
};

/// Morph estimate at a time.
struct MorphEstimate {
  MorphState state{MorphState::kUnknown};
  MorphTarget target{MorphTarget::kCrawl};
  double progress{0.0};  ///< fraction of the way to `target`, in [0, 1]
  double position{0.0};  ///< 0 = crawl, 1 = fly (estimated)
};

/// Morph servo: writes the target pulse and estimates progress from elapsed time.
class MorphServo {
 public:
  /// @throws std::invalid_argument for a non-positive travel time or non-finite angles.
  MorphServo(Pca9685& pwm, MorphServoConfig config = {});

  /// Commands a configuration at `now_ns`. The first command assumes the arms start at the
  /// opposite end (a full travel), so the estimate is conservative. A reversal mid-travel
  /// starts from the current estimate.
  /// @throws whatever the bus throws; the estimate is then unchanged.
  void command(MorphTarget target, int64_t now_ns);

  /// Estimate at `now_ns` (>= the last command time).
  MorphEstimate estimate(int64_t now_ns) const;

  /// Pulse width [us] written for a target.
  double pulse_us(MorphTarget target) const;
  const MorphServoConfig& config() const { return config_; }

 private:
  double position_at(int64_t now_ns) const;

  Pca9685& pwm_;
  MorphServoConfig config_;
  std::optional<MorphTarget> target_;
  double start_position_{0.0};
  int64_t start_ns_{0};
};

/// Default repeat period of the simulated servo's command [ns] (est.: a few per morph of 1.5 s).
constexpr int64_t kSimServoRepeatPeriodNs = 500'000'000;

/// Whether the `sim` servo backend sends its command again. A real servo holds its PWM level;
/// the simulated one is a single message, which vehicle_sim refuses while it is (still, or again
/// after a bounce on touchdown) airborne. So the command is repeated every `repeat_period_ns`
/// while the simulated arms are neither at `commanded` nor moving, and the vehicle is not in
/// the air (seen: touchdown bounces under the nominal profile's ground effect left the arms in
/// FLY and the mode manager in a morph-timeout HOLD).
/// @param simulated  vehicle_sim's last reported state; nullopt when none was received
/// @param since_last_publish_ns  time since the command was last sent [ns]
bool should_repeat_sim_servo_command(MorphTarget commanded, std::optional<MorphState> simulated,
                                     bool in_air, int64_t since_last_publish_ns,
                                     int64_t repeat_period_ns = kSimServoRepeatPeriodNs);

}  // namespace hyfcq::actuator_bridge
