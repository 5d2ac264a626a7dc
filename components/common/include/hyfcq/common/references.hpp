#pragma once
/// @file The references the mode manager hands to the trackers, shared by the mode manager's
/// state machine and the two control laws (world frame, ENU-like, z up).
#include <Eigen/Core>

namespace hyfcq {

/// Desired ground state (paper: p_d, v_d, psi_d). The ground law uses x-y of p and v.
struct GroundReference {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  double yaw_rad{0.0};
};

/// Desired flat-output state of the aerial tracker (px4ctrl's PositionCommand).
struct AerialReference {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  Eigen::Vector3d acceleration_mps2{Eigen::Vector3d::Zero()};
  Eigen::Vector3d jerk_mps3{Eigen::Vector3d::Zero()};
  double yaw_rad{0.0};
  double yaw_rate_radps{0.0};
};

}  // namespace hyfcq
