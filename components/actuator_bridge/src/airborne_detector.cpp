#include "hyfcq/actuator_bridge/airborne_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hyfcq::actuator_bridge {

AirborneDetector::AirborneDetector(AirborneDetectorConfig config) : config_(config) {
  if (!(config_.takeoff_height_m > config_.landed_height_m) || config_.landed_height_m <= 0.0 ||
      config_.landed_speed_mps <= 0.0 || config_.landed_time_ns < 0) {
    throw std::invalid_argument(
        "AirborneDetectorConfig: need takeoff_height_m > landed_height_m > 0, speeds > 0");
  }
}

void AirborneDetector::on_armed(bool armed) {
  if (!armed_ && armed) {
    // Joined an armed vehicle: where it is now need not be the ground.
    airborne_ = true;
    ground_z_m_ = config_.joined_ground_z_m;
    still_since_ns_ = -1;
  }
  armed_ = armed;
  if (!armed) {
    airborne_ = false;
    still_since_ns_ = -1;
  }
}

void AirborneDetector::on_odometry(double z_m, double vz_mps, double throttle, int64_t now_ns) {
  if (!std::isfinite(z_m) || !std::isfinite(vz_mps) || !std::isfinite(throttle)) return;
  const double dt_s =
      last_ns_ >= 0 && now_ns > last_ns_ ? static_cast<double>(now_ns - last_ns_) * 1e-9 : 0.0;
  last_ns_ = now_ns;
  if (!armed_.value_or(false) || (!ground_z_m_ && !airborne_)) {
    ground_z_m_ = z_m;  // disarmed (or not yet known): wherever it rests is the ground
    return;
  }
  const bool still = std::abs(vz_mps) < config_.landed_speed_mps;
  if (!airborne_) {
    if (z_m - *ground_z_m_ > config_.takeoff_height_m) {
      airborne_ = true;
      still_since_ns_ = -1;
      return;
    }
    // On the ground (crawling): the reference follows the floor down at once, and up only
    // while there is no vertical motion, slowly (a take-off climbs faster than this follows).
    if (z_m < *ground_z_m_) {
      ground_z_m_ = z_m;
    } else if (still) {
      const double alpha = std::min(1.0, dt_s / config_.ground_follow_time_s);
      ground_z_m_ = *ground_z_m_ + alpha * (z_m - *ground_z_m_);
    }
    return;
  }
  const bool down =
      z_m - *ground_z_m_ < config_.landed_height_m || throttle < config_.landed_throttle;
  if (!(still && down)) {
    still_since_ns_ = -1;
    return;
  }
  if (still_since_ns_ < 0) still_since_ns_ = now_ns;
  if (now_ns - still_since_ns_ >= config_.landed_time_ns) {
    airborne_ = false;
    ground_z_m_ = z_m;
    still_since_ns_ = -1;
  }
}

}  // namespace hyfcq::actuator_bridge
