#pragma once
/// @file Private NED/FRD <-> ENU/FLU helpers of the simulator (the project's official ones live
/// in the actuator bridge; these are not exported).
#include <Eigen/Core>

namespace hyfcq::vehicle_sim::detail {

/// Body FRD <-> body FLU (x kept, y and z flipped); its own inverse.
inline Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }
inline Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& v) { return frd_to_flu(v); }
/// World NED <-> world ENU (x and y swapped, z flipped); its own inverse.
inline Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v) { return {v.y(), v.x(), -v.z()}; }
inline Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v) { return ned_to_enu(v); }

}  // namespace hyfcq::vehicle_sim::detail
