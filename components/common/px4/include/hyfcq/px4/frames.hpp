#pragma once
/// @file Frame conversions between PX4 (world NED, body FRD) and hyfcq (world ENU, body FLU).
///
/// This is the ONE place of the project that converts frames; everything else is ENU/FLU.
///
/// - World: NED (x north, y east, z down) <-> ENU (x east, y north, z up):
///   (n, e, d) -> (e, n, -d). The map is its own inverse.
/// - Body: FRD (x forward, y right, z down) <-> FLU (x forward, y left, z up):
///   (x, y, z) -> (x, -y, -z). Also its own inverse. Body rates convert the same way.
/// - Attitude: PX4 q rotates FRD body vectors into NED (w first); ours rotates FLU body vectors
///   into ENU: q_enu_flu = q_enu_ned * q_ned_frd * q_frd_flu.
/// - Yaw: PX4 heading psi is measured from north towards east (about +down); ENU yaw is measured
///   from east towards north (about +up): yaw_enu = pi/2 - psi_ned (wrapped to [-pi, pi)).
/// - Variances (diagonals) only permute; full covariances rotate as R C R^T.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "hyfcq/px4/px4_types.hpp"

namespace hyfcq::px4 {

/// NED vector -> ENU vector (positions, velocities, accelerations).
Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v_ned);
/// ENU vector -> NED vector.
Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v_enu);
/// Body FRD vector -> body FLU vector (also body rates [rad/s]).
Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v_frd);
/// Body FLU vector -> body FRD vector (also body rates [rad/s]).
Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& v_flu);

/// Rotation matrix taking NED coordinates to ENU coordinates (symmetric, orthogonal).
const Eigen::Matrix3d& rotation_enu_from_ned();
/// Rotation matrix taking FRD coordinates to FLU coordinates (diag(1, -1, -1)).
const Eigen::Matrix3d& rotation_flu_from_frd();

/// PX4 attitude (FRD body -> NED) to ours (FLU body -> ENU). Output is normalized.
Eigen::Quaterniond ned_frd_to_enu_flu(const Eigen::Quaterniond& q_ned_frd);
/// Our attitude (FLU body -> ENU) to PX4's (FRD body -> NED). Output is normalized.
Eigen::Quaterniond enu_flu_to_ned_frd(const Eigen::Quaterniond& q_enu_flu);

/// PX4 float[4] quaternion (w, x, y, z) -> Eigen (not normalized, not converted).
Eigen::Quaterniond quaternion_from_px4(const std::array<float, 4>& q_wxyz);
/// Eigen quaternion -> PX4 float[4] (w, x, y, z).
std::array<float, 4> quaternion_to_px4(const Eigen::Quaterniond& q);

/// PX4 heading (NED, from north towards east) [rad] -> ENU yaw (from east towards north) [rad],
/// wrapped to [-pi, pi).
double ned_yaw_to_enu_yaw(double yaw_ned_rad);
/// ENU yaw [rad] -> PX4 heading [rad], wrapped to [-pi, pi).
double enu_yaw_to_ned_yaw(double yaw_enu_rad);

/// Per-axis variances of a world NED vector -> per-axis variances of the ENU vector [unit^2].
Eigen::Vector3d ned_variance_to_enu(const Eigen::Vector3d& var_ned);
/// Per-axis variances of a world ENU vector -> NED [unit^2].
Eigen::Vector3d enu_variance_to_ned(const Eigen::Vector3d& var_enu);
/// Per-axis variances of a body FRD vector (or of roll/pitch/yaw angles) -> FLU [unit^2].
/// Sign flips do not change variances, so this is the identity; it exists to make call sites
/// say what they mean.
Eigen::Vector3d frd_variance_to_flu(const Eigen::Vector3d& var_frd);
/// Full 3x3 covariance of a world NED vector -> ENU: R C R^T.
Eigen::Matrix3d ned_covariance_to_enu(const Eigen::Matrix3d& cov_ned);
/// Full 3x3 covariance of a world ENU vector -> NED.
Eigen::Matrix3d enu_covariance_to_ned(const Eigen::Matrix3d& cov_enu);
/// Full 3x3 covariance of a body FRD vector -> FLU.
Eigen::Matrix3d frd_covariance_to_flu(const Eigen::Matrix3d& cov_frd);

/// Status of an odometry conversion.
enum class OdometryStatus : uint8_t {
  kOk = 0,
  kInvalidPose,          ///< NaN in position or quaternion, or zero-norm quaternion
  kInvalidVelocity,      ///< NaN in velocity or angular velocity
  kUnsupportedFrame,     ///< pose/velocity frame id not NED, FRD or BODY_FRD
};

/// Odometry in hyfcq frames: world ENU, body FLU.
struct OdometryEnu {
  int64_t stamp_ns{0};                                      ///< from timestamp_sample [us]
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};      ///< world ENU
  Eigen::Quaterniond q_enu_flu{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};    ///< world ENU
  Eigen::Vector3d angular_velocity_radps{Eigen::Vector3d::Zero()};  ///< body FLU
  Eigen::Vector3d position_variance_m2{Eigen::Vector3d::Zero()};    ///< world ENU axes
  Eigen::Vector3d orientation_variance_rad2{Eigen::Vector3d::Zero()};  ///< roll, pitch, yaw
  Eigen::Vector3d velocity_variance_m2ps2{Eigen::Vector3d::Zero()};    ///< world ENU axes
  uint8_t reset_counter{0};
  /// True when PX4's pose frame was FRD (earth-fixed, arbitrary heading) rather than NED: the
  /// world frame is then "ENU-like" with an arbitrary heading.
  bool arbitrary_heading{false};
};

/// Converts a PX4 VehicleOdometry to world ENU / body FLU. A BODY_FRD velocity is rotated into
/// the world with the message's own attitude. NaN variances are passed through (unknown).
/// @returns kOk and fills `out`, or the reason the message cannot be used (`out` unchanged).
OdometryStatus convert_odometry(const px4::VehicleOdometry& in, OdometryEnu* out);

}  // namespace hyfcq::px4
