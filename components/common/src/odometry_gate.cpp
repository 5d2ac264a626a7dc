#include "hyfcq/common/odometry_gate.hpp"

#include <cmath>
#include <cstdio>

#include "hyfcq/common/enum_names.hpp"
#include "hyfcq/common/units.hpp"

namespace hyfcq {

namespace {


bool all_finite(const OdometrySample& s) {
  return s.position_m.allFinite() && s.orientation_wxyz.allFinite() && s.velocity_mps.allFinite() &&
         s.angular_velocity_radps.allFinite();
}


}  // namespace

const char* to_string(OdometryVerdict verdict) {
  static constexpr std::array kNames{"accepted",       "reanchored",      "non_finite",
                                     "bad_quaternion", "from_the_future", "duplicate",
                                     "out_of_order",   "too_fast",        "jump"};
  return enum_name<OdometryVerdict::kJump>(verdict, kNames, "unknown");
}

OdometryGate::OdometryGate(const OdometryGateConfig& config) : config_(config) {}

uint64_t OdometryGate::rejected() const {
  uint64_t n = 0;
  for (size_t i = static_cast<size_t>(OdometryVerdict::kNonFinite); i < counts_.size(); ++i) {
    n += counts_[i];
  }
  return n;
}

double OdometryGate::step_bound_m(int64_t dt_ns) const {
  return config_.max_speed_mps * ns_to_seconds(dt_ns) + config_.jump_margin_m;
}

OdometryVerdict OdometryGate::reject(OdometryVerdict verdict) {
  ++counts_[static_cast<size_t>(verdict)];
  return verdict;
}

OdometryVerdict OdometryGate::check(const OdometrySample& s, int64_t now_ns) {
  char buf[200];
  if (!all_finite(s)) {
    last_reason_ = "non-finite field";
    return reject(OdometryVerdict::kNonFinite);
  }
  const double qn = s.orientation_wxyz.norm();
  if (std::abs(qn - 1.0) > config_.quaternion_norm_tolerance) {
    std::snprintf(buf, sizeof buf, "quaternion norm %.3f (allowed 1 +- %.3f)", qn,
                  config_.quaternion_norm_tolerance);
    last_reason_ = buf;
    return reject(OdometryVerdict::kBadQuaternion);
  }
  const int64_t ahead_ns = s.stamp_ns - now_ns;
  if (ns_to_seconds(ahead_ns) > config_.max_future_s) {
    std::snprintf(buf, sizeof buf, "stamp %.3f s in the future (limit %.3f s)", ns_to_seconds(ahead_ns),
                  config_.max_future_s);
    last_reason_ = buf;
    return reject(OdometryVerdict::kFromTheFuture);
  }
  if (last_ && s.stamp_ns <= last_->stamp_ns) {
    if (s.stamp_ns == last_->stamp_ns) {
      last_reason_ = "duplicate stamp";
      return reject(OdometryVerdict::kDuplicate);
    }
    std::snprintf(buf, sizeof buf, "out of order: %.3f s older than the last accepted sample",
                  ns_to_seconds(last_->stamp_ns - s.stamp_ns));
    last_reason_ = buf;
    return reject(OdometryVerdict::kOutOfOrder);
  }
  const double speed = s.velocity_mps.norm();
  if (speed > config_.max_speed_mps) {
    std::snprintf(buf, sizeof buf, "speed %.2f m/s above the physical bound %.2f m/s", speed,
                  config_.max_speed_mps);
    last_reason_ = buf;
    return reject(OdometryVerdict::kTooFast);
  }
  OdometryVerdict verdict = OdometryVerdict::kAccepted;
  if (last_) {
    const int64_t dt_ns = s.stamp_ns - last_->stamp_ns;
    const double step = (s.position_m - last_->position_m).norm();
    const double bound = step_bound_m(dt_ns);
    if (s.reset_counter != last_->reset_counter) {
      verdict = OdometryVerdict::kAcceptedReanchored;  // the estimator says it jumped
    } else if (step > bound) {
      // Agreeing with the previous rejected jump (and newer than it) extends the chain.
      if (candidate_ && s.stamp_ns > candidate_->stamp_ns &&
          (s.position_m - candidate_->position_m).norm() <=
              step_bound_m(s.stamp_ns - candidate_->stamp_ns)) {
        ++candidate_count_;
      } else {
        candidate_count_ = 1;
      }
      candidate_ = s;
      if (candidate_count_ < config_.reanchor_after) {
        std::snprintf(buf, sizeof buf, "position jumped %.2f m in %.3f s (limit %.2f m)", step,
                      ns_to_seconds(dt_ns), bound);
        last_reason_ = buf;
        return reject(OdometryVerdict::kJump);
      }
      verdict = OdometryVerdict::kAcceptedReanchored;
    }
  }
  last_ = s;
  candidate_.reset();
  candidate_count_ = 0;
  ++counts_[static_cast<size_t>(verdict)];
  return verdict;
}

}  // namespace hyfcq
