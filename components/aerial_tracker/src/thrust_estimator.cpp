#include "hyfcq/aerial_tracker/thrust_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/config_checks.hpp"

namespace hyfcq::aerial_tracker {

std::string ThrustEstimatorConfig::validate() const {
  if (!(std::isfinite(gravity_mps2) && gravity_mps2 > 0.0)) return "gravity_mps2 must be > 0";
  if (!(forgetting_factor > 0.0 && forgetting_factor <= 1.0)) {
    return "forgetting_factor must be in (0, 1]";
  }
  if (!(std::isfinite(initial_covariance) && initial_covariance > 0.0)) {
    return "initial_covariance must be finite and > 0";
  }
  if (!(std::isfinite(max_covariance) && max_covariance >= initial_covariance)) {
    return "max_covariance must be finite and >= initial_covariance";
  }
  if (!(hover_throttle_min > 0.0 && hover_throttle_min <= hover_throttle_max &&
        hover_throttle_max <= 1.0)) {
    return "need 0 < hover_throttle_min <= hover_throttle_max <= 1";
  }
  if (!(hover_throttle_initial >= hover_throttle_min &&
        hover_throttle_initial <= hover_throttle_max)) {
    return "hover_throttle_initial must lie in [hover_throttle_min, hover_throttle_max]";
  }
  if (!(std::isfinite(min_throttle_for_update) && min_throttle_for_update >= 0.0)) {
    return "min_throttle_for_update must be finite and >= 0";
  }
  return {};
}

ThrustEstimator::ThrustEstimator(const ThrustEstimatorConfig& config) : config_(config) {
  require_valid(config_, "ThrustEstimatorConfig");
  reset();
}

void ThrustEstimator::reset() { reset(config_.hover_throttle_initial); }

void ThrustEstimator::reset(double hover_throttle) {
  const double hover = std::isfinite(hover_throttle)
                           ? std::clamp(hover_throttle, config_.hover_throttle_min,
                                        config_.hover_throttle_max)
                           : config_.hover_throttle_initial;
  thrust_to_acc_mps2_ = config_.gravity_mps2 / hover;
  covariance_ = config_.initial_covariance;
  update_count_ = 0;
}

bool ThrustEstimator::update(double u, double a_z) {
  if (!std::isfinite(u) || !std::isfinite(a_z) || u < config_.min_throttle_for_update) {
    return false;
  }
  const double rho2 = config_.forgetting_factor;
  const double gamma = 1.0 / (rho2 + u * covariance_ * u);
  const double gain = gamma * covariance_ * u;
  thrust_to_acc_mps2_ += gain * (a_z - u * thrust_to_acc_mps2_);
  covariance_ = std::min((1.0 - gain * u) * covariance_ / rho2, config_.max_covariance);
  // Bound the implied hover throttle g / k.
  const double k_min = config_.gravity_mps2 / config_.hover_throttle_max;
  const double k_max = config_.gravity_mps2 / config_.hover_throttle_min;
  thrust_to_acc_mps2_ = std::clamp(thrust_to_acc_mps2_, k_min, k_max);
  ++update_count_;
  return true;
}

}  // namespace hyfcq::aerial_tracker
