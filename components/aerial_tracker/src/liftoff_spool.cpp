#include "hyfcq/aerial_tracker/liftoff_spool.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/config_checks.hpp"
#include "hyfcq/common/enum_names.hpp"

namespace hyfcq::aerial_tracker {

namespace {
constexpr double kNsPerS = 1e9;

}  // namespace

std::string LiftoffSpoolConfig::validate() const {
  if (!is_positive_finite(gravity_mps2)) return "gravity_mps2 must be > 0";
  if (!(is_positive_finite(start_fraction) && start_fraction <= 1.0)) {
    return "start_fraction must be in (0, 1]";
  }
  if (!is_positive_finite(rate_per_s)) return "rate_per_s must be > 0";
  if (!(is_positive_finite(max_throttle) && max_throttle <= 1.0)) return "max_throttle must be in (0, 1]";
  if (!climb.valid()) return "climb detection needs a threshold > 0, tau >= 0, samples >= 1";
  if (!(std::isfinite(latency_s) && latency_s >= 0.0)) return "latency_s must be >= 0";
  return {};
}

const char* to_string(SpoolPhase phase) {
  static constexpr std::array kNames{"idle", "spooling", "lifted", "failed"};
  return enum_name<SpoolPhase::kFailed>(phase, kNames, "?");
}

LiftoffSpool::LiftoffSpool(const LiftoffSpoolConfig& config)
    : config_(config), climb_(config.climb) {
  require_valid(config_, "LiftoffSpoolConfig");
}

void LiftoffSpool::start(double hover_guess, int64_t now_ns) {
  const double guess = std::isfinite(hover_guess) ? std::clamp(hover_guess, 0.0, 1.0) : 0.0;
  start_throttle_ = std::min(config_.start_fraction * guess, config_.max_throttle);
  climb_.reset();
  start_ns_ = now_ns;
  last_step_ns_ = now_ns;
  throttle_ = start_throttle_;
  liftoff_throttle_ = 0.0;
  measured_hover_throttle_ = 0.0;
  phase_ = SpoolPhase::kSpooling;
}

double LiftoffSpool::step(double vz_mps, int64_t now_ns) {
  if (phase_ == SpoolPhase::kFailed) return 0.0;
  if (phase_ != SpoolPhase::kSpooling) return throttle_;
  const double elapsed_s = static_cast<double>(std::max<int64_t>(now_ns - start_ns_, 0)) / kNsPerS;
  const double dt_s = static_cast<double>(std::max<int64_t>(now_ns - last_step_ns_, 0)) / kNsPerS;
  last_step_ns_ = now_ns;
  throttle_ = start_throttle_ + config_.rate_per_s * elapsed_s;
  if (climb_.update(vz_mps, dt_s)) {
    throttle_ = std::min(throttle_, config_.max_throttle);
    lift_off();
    return throttle_;
  }
  if (throttle_ >= config_.max_throttle) {
    throttle_ = 0.0;
    phase_ = SpoolPhase::kFailed;
    return 0.0;
  }
  return throttle_;
}

SpoolEvent LiftoffSpool::follow(const SpoolRequest& r) {
  switch (phase_) {
    case SpoolPhase::kIdle:
      if (r.setpoint_fresh && r.requested) {
        start(r.hover_guess, r.now_ns);
        return SpoolEvent::kStarted;
      }
      return SpoolEvent::kNone;
    case SpoolPhase::kSpooling:
      if (!r.setpoint_fresh) {
        reset();
        return SpoolEvent::kEndedStale;
      }
      if (r.odometry_stamp_ns != last_odometry_stamp_ns_) {
        last_odometry_stamp_ns_ = r.odometry_stamp_ns;
        step(r.vz_mps, r.now_ns);
      }
      if (phase_ == SpoolPhase::kLifted) return SpoolEvent::kLifted;
      if (phase_ == SpoolPhase::kFailed) return SpoolEvent::kFailed;
      return SpoolEvent::kNone;
    case SpoolPhase::kLifted:
    case SpoolPhase::kFailed:
      if (r.setpoint_fresh && !r.requested) reset();  // ready for the next take-off
      return SpoolEvent::kNone;
  }
  return SpoolEvent::kNone;
}

void LiftoffSpool::lift_off() {
  liftoff_throttle_ = throttle_;
  const double rise_s = std::sqrt(2.0 * config_.climb.speed_threshold_mps * std::max(throttle_, 1e-3) /
                                  (config_.gravity_mps2 * config_.rate_per_s));
  const double back = config_.rate_per_s * (rise_s + config_.latency_s);
  // Never below the start of the ramp: a lift-off right at the start says only "hover ≤ u_0".
  measured_hover_throttle_ = std::max(throttle_ - back, start_throttle_);
  phase_ = SpoolPhase::kLifted;
}

}  // namespace hyfcq::aerial_tracker
