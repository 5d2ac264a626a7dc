#include "hyfcq/metrics/tracking_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "hyfcq/common/angles.hpp"

namespace hyfcq::metrics {

double TrackingMetrics::position_error_m(const Eigen::Vector3d& p_ref_m, const Eigen::Vector3d& p_m,
                                         bool ground) {
  const Eigen::Vector3d e = p_ref_m - p_m;
  return ground ? e.head<2>().norm() : e.norm();
}

void TrackingMetrics::add_position(const Eigen::Vector3d& p_ref_m, const Eigen::Vector3d& p_m,
                                   bool ground) {
  if (!p_ref_m.allFinite() || !p_m.allFinite()) {
    ++ignored_;
    return;
  }
  const double e = position_error_m(p_ref_m, p_m, ground);
  ++position_samples_;
  position_sum_ += e;
  position_max_ = std::max(position_max_, e);
}

void TrackingMetrics::add(const Eigen::Vector3d& p_ref_m, const Eigen::Vector3d& p_m,
                          double yaw_ref_rad, double yaw_rad, bool ground) {
  if (!std::isfinite(yaw_ref_rad) || !std::isfinite(yaw_rad)) {
    ++ignored_;
    return;
  }
  add_position(p_ref_m, p_m, ground);
  const double e = std::abs(angle_diff(yaw_ref_rad, yaw_rad));
  ++yaw_samples_;
  yaw_sum_ += e;
  yaw_max_ = std::max(yaw_max_, e);
}

}  // namespace hyfcq::metrics
