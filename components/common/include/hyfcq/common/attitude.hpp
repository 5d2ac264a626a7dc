#pragma once
/// @file Attitude helpers shared by control, simulation and the recorders (no DDS).
#include <Eigen/Geometry>
#include <cmath>

namespace hyfcq {

/// Yaw [rad] of a body->world quaternion (z-up, ZYX convention).
inline double yaw_of(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

}  // namespace hyfcq
