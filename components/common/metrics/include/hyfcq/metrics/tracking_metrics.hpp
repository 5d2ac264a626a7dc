#pragma once
/// @file Tracking metrics of the paper (Sect. VI, Tables II-III): position error
/// ||p_ref(t) - p(t)|| (ground: x-y only) and wrapped yaw error; E_ap / E_mp (average / max
/// position error), E_ay / E_my (average / max yaw error). Pure, no DDS.
#include <Eigen/Core>
#include <cstdint>

namespace hyfcq::metrics {

/// Accumulates errors over a run.
class TrackingMetrics {
 public:
  /// Adds one sample. `ground` selects the x-y error (paper's ground metric).
  /// Non-finite inputs are ignored and counted.
  void add(const Eigen::Vector3d& p_ref_m, const Eigen::Vector3d& p_m, double yaw_ref_rad,
           double yaw_rad, bool ground);
  /// Adds a position-only sample (no yaw reference, e.g. in flight).
  void add_position(const Eigen::Vector3d& p_ref_m, const Eigen::Vector3d& p_m, bool ground);

  uint64_t samples() const { return position_samples_; }
  uint64_t yaw_samples() const { return yaw_samples_; }
  uint64_t ignored() const { return ignored_; }
  double e_ap_m() const { return position_samples_ ? position_sum_ / position_samples_ : 0.0; }
  double e_mp_m() const { return position_max_; }
  double e_ay_rad() const { return yaw_samples_ ? yaw_sum_ / yaw_samples_ : 0.0; }
  double e_my_rad() const { return yaw_max_; }

  /// Position error of one sample [m].
  static double position_error_m(const Eigen::Vector3d& p_ref_m, const Eigen::Vector3d& p_m,
                                 bool ground);

 private:
  uint64_t position_samples_{0}, yaw_samples_{0}, ignored_{0};
  double position_sum_{0.0}, position_max_{0.0}, yaw_sum_{0.0}, yaw_max_{0.0};
};

}  // namespace hyfcq::metrics
