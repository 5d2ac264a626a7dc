#include "hyfcq/ground_tracker/speed_map_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/config_checks.hpp"
#include "hyfcq/common/enum_names.hpp"
#include "hyfcq/common/units.hpp"

namespace hyfcq::ground_tracker {
std::string SpeedMapEstimatorConfig::validate() const {
  if (!(is_positive_finite(speed_per_throttle_min_mps) &&
        speed_per_throttle_min_mps <= prior_speed_per_throttle_mps &&
        prior_speed_per_throttle_mps <= speed_per_throttle_max_mps &&
        std::isfinite(speed_per_throttle_max_mps))) {
    return "need 0 < speed_per_throttle_min_mps <= prior <= speed_per_throttle_max_mps";
  }
  if (!std::isfinite(speed_offset_mps)) return "speed_offset_mps must be finite";
  if (!(forgetting_factor > 0.0 && forgetting_factor <= 1.0)) {
    return "forgetting_factor must be in (0, 1]";
  }
  if (!is_positive_finite(initial_covariance)) return "initial_covariance must be finite and > 0";
  if (!(std::isfinite(max_covariance) && max_covariance >= initial_covariance)) {
    return "max_covariance must be finite and >= initial_covariance";
  }
  if (!is_positive_finite(min_throttle_for_update)) return "min_throttle_for_update must be > 0";
  if (!is_positive_finite(speed_time_constant_s)) return "speed_time_constant_s must be > 0";
  if (!is_non_negative_finite(steady_window_s)) return "steady_window_s must be finite and >= 0";
  if (!is_non_negative_finite(steady_throttle_tolerance)) {
    return "steady_throttle_tolerance must be finite and >= 0";
  }
  if (!is_positive_finite(max_measurement_age_s)) return "max_measurement_age_s must be > 0";
  if (!is_positive_finite(outlier_speed_mps)) return "outlier_speed_mps must be > 0";
  if (outlier_reset_count < 1) return "outlier_reset_count must be >= 1";
  return {};
}

const char* to_string(SpeedSampleVerdict verdict) {
  static constexpr std::array kNames{"used",         "non-finite", "no throttle history",
                                     "low throttle", "not steady", "outlier"};
  return enum_name<SpeedSampleVerdict::kOutlier>(verdict, kNames, "unknown");
}

SpeedMapEstimator::SpeedMapEstimator(const SpeedMapEstimatorConfig& config) : config_(config) {
  require_valid(config_, "SpeedMapEstimatorConfig");
  reset();
}

void SpeedMapEstimator::reset() {
  slope_mps_ = config_.prior_speed_per_throttle_mps;
  covariance_ = config_.initial_covariance;
  lagged_throttle_ = 0.0;
  history_.clear();
  outliers_in_row_ = 0;
  used_ = 0;
  refused_ = 0;
  covariance_resets_ = 0;
}

bool SpeedMapEstimator::record_command(int64_t t_ns, double throttle) {
  if (!std::isfinite(throttle)) return false;
  if (!history_.empty() && t_ns <= history_.back().t_ns) return false;
  if (!history_.empty()) {
    // Exact first-order lag over the step, with the previous command held (zero-order hold).
    const double dt_s = static_cast<double>(t_ns - history_.back().t_ns) / kNsPerS;
    const double alpha = 1.0 - std::exp(-dt_s / config_.speed_time_constant_s);
    lagged_throttle_ += alpha * (history_.back().throttle - lagged_throttle_);
  }
  history_.push_back({t_ns, throttle, lagged_throttle_});
  const auto span_ns =
      static_cast<int64_t>((config_.max_measurement_age_s + config_.steady_window_s) * kNsPerS);
  while (history_.size() > 1 && history_.front().t_ns < t_ns - span_ns) history_.pop_front();
  return true;
}

SpeedSampleVerdict SpeedMapEstimator::refuse(SpeedSampleVerdict verdict) {
  ++refused_;
  return verdict;
}

SpeedSampleVerdict SpeedMapEstimator::add_measurement(int64_t stamp_ns, double forward_speed_mps) {
  if (!std::isfinite(forward_speed_mps)) return refuse(SpeedSampleVerdict::kNonFinite);
  if (history_.empty()) return refuse(SpeedSampleVerdict::kNoHistory);
  const auto max_age_ns = static_cast<int64_t>(config_.max_measurement_age_s * kNsPerS);
  if (stamp_ns < history_.front().t_ns || stamp_ns < history_.back().t_ns - max_age_ns) {
    return refuse(SpeedSampleVerdict::kNoHistory);
  }
  // Latest entry at or before the stamp: its F_lag is the lag state at that time (the newest
  // entry serves stamps after it: the command is held until the next tick).
  auto at = std::upper_bound(history_.begin(), history_.end(), stamp_ns,
                             [](int64_t t, const Entry& e) { return t < e.t_ns; });
  --at;  // stamp_ns >= front().t_ns, so `at` was not begin()
  const double lagged = at->lagged;
  // |F_lag|: a throttle is >= 0, a yaw rate (the yaw-gain use) has either sign.
  if (std::abs(lagged) < config_.min_throttle_for_update) {
    return refuse(SpeedSampleVerdict::kLowThrottle);
  }
  // Steadiness of the commands that shaped F_lag: those in [stamp - window, stamp].
  const auto window_ns = static_cast<int64_t>(config_.steady_window_s * kNsPerS);
  if (history_.front().t_ns > stamp_ns - window_ns) return refuse(SpeedSampleVerdict::kNotSteady);
  double lo = at->throttle;
  double hi = at->throttle;
  for (auto it = at; it->t_ns >= stamp_ns - window_ns; --it) {
    lo = std::min(lo, it->throttle);
    hi = std::max(hi, it->throttle);
    if (it == history_.begin()) break;
  }
  if (hi - lo > config_.steady_throttle_tolerance * std::abs(lagged)) {
    return refuse(SpeedSampleVerdict::kNotSteady);
  }
  return update(lagged, forward_speed_mps);
}

SpeedSampleVerdict SpeedMapEstimator::update(double lagged_throttle, double forward_speed_mps) {
  if (!std::isfinite(lagged_throttle) || !std::isfinite(forward_speed_mps)) {
    return refuse(SpeedSampleVerdict::kNonFinite);
  }
  const double f = lagged_throttle;
  if (std::abs(f) < config_.min_throttle_for_update) return refuse(SpeedSampleVerdict::kLowThrottle);
  const double residual = (forward_speed_mps - config_.speed_offset_mps) - slope_mps_ * f;
  if (std::abs(residual) > config_.outlier_speed_mps) {
    if (++outliers_in_row_ < config_.outlier_reset_count) return refuse(SpeedSampleVerdict::kOutlier);
    // Persistent disagreement: the map changed. Restart the covariance and use this sample, so
    // the estimate moves most of the way at once and the next samples pass the gate.
    covariance_ = config_.initial_covariance;
    ++covariance_resets_;
  }
  outliers_in_row_ = 0;
  const double rho = config_.forgetting_factor;
  const double gain = covariance_ * f / (rho + f * covariance_ * f);
  const double slope = slope_mps_ + gain * residual;
  const double covariance = (1.0 - gain * f) * covariance_ / rho;
  // Both are finite for finite inputs (rho > 0, P > 0); keep the old values otherwise.
  if (std::isfinite(slope)) {
    slope_mps_ = std::clamp(slope, config_.speed_per_throttle_min_mps,
                            config_.speed_per_throttle_max_mps);
  }
  if (std::isfinite(covariance)) {
    covariance_ = std::clamp(covariance, 1e-12, config_.max_covariance);
  }
  ++used_;
  return SpeedSampleVerdict::kUsed;
}

SpeedMapEstimatorConfig yaw_gain_estimator_config(const YawGainEstimatorConfig& c) {
  SpeedMapEstimatorConfig m;
  m.prior_speed_per_throttle_mps = c.prior_gain;
  m.speed_offset_mps = 0.0;
  m.speed_per_throttle_min_mps = c.gain_min;
  m.speed_per_throttle_max_mps = c.gain_max;
  m.forgetting_factor = c.forgetting_factor;
  m.initial_covariance = c.initial_covariance;
  m.max_covariance = c.max_covariance;
  m.min_throttle_for_update = c.min_yaw_rate_radps;
  m.speed_time_constant_s = c.yaw_rate_time_constant_s;
  m.steady_window_s = c.steady_window_s;
  m.steady_throttle_tolerance = c.steady_tolerance;
  m.max_measurement_age_s = c.max_measurement_age_s;
  m.outlier_speed_mps = c.outlier_radps;
  m.outlier_reset_count = c.outlier_reset_count;
  return m;
}

}  // namespace hyfcq::ground_tracker
