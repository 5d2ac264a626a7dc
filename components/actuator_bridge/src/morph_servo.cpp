#include "hyfcq/actuator_bridge/morph_servo.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/enum_names.hpp"

namespace hyfcq::actuator_bridge {
namespace {

constexpr double kArrivalSlack = 1e-9;

double target_position(MorphTarget target) { return target == MorphTarget::kFly ? 1.0 : 0.0; }

}  // namespace

const char* to_string(MorphState state) {
  static constexpr std::array kNames{"unknown", "crawl", "morphing", "fly"};
  return enum_name<MorphState::kFly>(state, kNames, "invalid");
}

MorphServo::MorphServo(Pca9685& pwm, MorphServoConfig config) : pwm_(pwm), config_(config) {
  if (!(config_.travel_time_s > 0.0) || !std::isfinite(config_.travel_time_s)) {
    throw std::invalid_argument("MorphServoConfig: travel_time_s must be positive");
  }
  if (!std::isfinite(config_.crawl_angle_rad) || !std::isfinite(config_.fly_angle_rad)) {
    throw std::invalid_argument("MorphServoConfig: angles must be finite");
  }
  if (config_.channel < 0 || config_.channel >= pca9685::kChannelCount) {
    throw std::invalid_argument("MorphServoConfig: channel not in [0, 15]");
  }
}

double MorphServo::pulse_us(MorphTarget target) const {
  const double angle =
      target == MorphTarget::kFly ? config_.fly_angle_rad : config_.crawl_angle_rad;
  return config_.calibration.angle_to_pulse_us(angle);
}

double MorphServo::position_at(int64_t now_ns) const {
  if (!target_) return 0.0;
  const double goal = target_position(*target_);
  const double elapsed_s = std::max<int64_t>(now_ns - start_ns_, 0) * 1e-9;
  // A little slack so that exactly one travel time lands on the goal despite rounding.
  const double travelled = elapsed_s / config_.travel_time_s + kArrivalSlack;
  if (goal > start_position_) return std::min(goal, start_position_ + travelled);
  return std::max(goal, start_position_ - travelled);
}

void MorphServo::command(MorphTarget target, int64_t now_ns) {
  pwm_.set_pulse_us(config_.channel, pulse_us(target));
  if (target_ && *target_ == target) return;  // already going there
  start_position_ = target_ ? position_at(now_ns) : 1.0 - target_position(target);
  start_ns_ = now_ns;
  target_ = target;
}

MorphEstimate MorphServo::estimate(int64_t now_ns) const {
  MorphEstimate est;
  if (!target_) return est;
  est.target = *target_;
  est.position = position_at(now_ns);
  const double goal = target_position(*target_);
  est.progress = 1.0 - std::abs(goal - est.position);
  if (est.position == goal) {
    est.state = *target_ == MorphTarget::kFly ? MorphState::kFly : MorphState::kCrawl;
  } else {
    est.state = MorphState::kMorphing;
  }
  return est;
}

bool should_repeat_sim_servo_command(MorphTarget commanded, std::optional<MorphState> simulated,
                                     bool in_air, int64_t since_last_publish_ns,
                                     int64_t repeat_period_ns) {
  if (!simulated || in_air) return false;
  const MorphState wanted = commanded == MorphTarget::kFly ? MorphState::kFly : MorphState::kCrawl;
  if (*simulated == wanted || *simulated == MorphState::kMorphing) return false;
  return since_last_publish_ns >= repeat_period_ns;
}

}  // namespace hyfcq::actuator_bridge
