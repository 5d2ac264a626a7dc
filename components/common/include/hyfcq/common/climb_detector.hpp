#pragma once
/// @file Sees a vehicle start to climb in a noisy vertical-speed stream (the lift-off of a
/// take-off): the speed, low-passed with time constant filter_tau_s, at or above
/// speed_threshold_mps on `samples` samples in a row. Used by the aerial tracker's lift-off
/// spool and by the mode manager's take-off, so both call the same moment a lift-off.
/// Pure, no clocks.
#include <algorithm>
#include <cmath>

namespace hyfcq {

/// Thresholds of the climb detection (estimates: ~6 sigma of vehicle_sim's 0.02 m/s velocity
/// noise after the filter).
struct ClimbDetectorConfig {
  double speed_threshold_mps{0.05};  ///< filtered vertical speed that counts as climbing [m/s]
  double filter_tau_s{0.03};         ///< low-pass time constant, 0 = no filter [s]
  int samples{2};                    ///< samples in a row at or above the threshold

  /// True if every value is usable.
  bool valid() const {
    return std::isfinite(speed_threshold_mps) && speed_threshold_mps > 0.0 &&
           std::isfinite(filter_tau_s) && filter_tau_s >= 0.0 && samples >= 1;
  }
};

/// Climb detector over one stream of vertical-speed samples. Not thread-safe.
class ClimbDetector {
 public:
  explicit ClimbDetector(const ClimbDetectorConfig& config = ClimbDetectorConfig{})
      : config_(config) {}

  /// Forgets the history (filter back to 0 m/s).
  void reset() {
    filtered_mps_ = 0.0;
    above_ = 0;
  }

  /// One sample vz_mps [m/s], dt_s [s] after the previous one; non-finite samples are
  /// ignored. Returns climbing().
  bool update(double vz_mps, double dt_s) {
    if (!std::isfinite(vz_mps) || !std::isfinite(dt_s)) return climbing();
    const double alpha =
        config_.filter_tau_s > 0.0 ? 1.0 - std::exp(-std::max(dt_s, 0.0) / config_.filter_tau_s)
                                   : 1.0;
    filtered_mps_ += alpha * (vz_mps - filtered_mps_);
    above_ = filtered_mps_ >= config_.speed_threshold_mps ? above_ + 1 : 0;
    return climbing();
  }

  bool climbing() const { return above_ >= config_.samples; }
  double filtered_speed_mps() const { return filtered_mps_; }
  const ClimbDetectorConfig& config() const { return config_; }

 private:
  ClimbDetectorConfig config_;
  double filtered_mps_{0.0};
  int above_{0};
};

}  // namespace hyfcq
