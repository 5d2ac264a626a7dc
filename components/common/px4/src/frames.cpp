#include "hyfcq/px4/frames.hpp"

#include <cmath>

namespace hyfcq::px4 {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHalfSqrt2 = 0.70710678118654752440;

double wrap_pi(double angle_rad) {
  if (!std::isfinite(angle_rad)) return angle_rad;
  double wrapped = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

/// Rotation by pi about (1, 1, 0)/sqrt(2): maps NED <-> ENU.
const Eigen::Quaterniond& q_enu_ned() {
  static const Eigen::Quaterniond q(0.0, kHalfSqrt2, kHalfSqrt2, 0.0);
  return q;
}

/// Rotation by pi about x: maps FRD <-> FLU.
const Eigen::Quaterniond& q_frd_flu() {
  static const Eigen::Quaterniond q(0.0, 1.0, 0.0, 0.0);
  return q;
}

bool all_finite(const std::array<float, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

Eigen::Vector3d to_vec(const std::array<float, 3>& v) {
  return Eigen::Vector3d(static_cast<double>(v[0]), static_cast<double>(v[1]),
                         static_cast<double>(v[2]));
}

}  // namespace

Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v_ned) {
  return Eigen::Vector3d(v_ned.y(), v_ned.x(), -v_ned.z());
}

Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v_enu) {
  return Eigen::Vector3d(v_enu.y(), v_enu.x(), -v_enu.z());
}

Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v_frd) {
  return Eigen::Vector3d(v_frd.x(), -v_frd.y(), -v_frd.z());
}

Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& v_flu) {
  return Eigen::Vector3d(v_flu.x(), -v_flu.y(), -v_flu.z());
}

const Eigen::Matrix3d& rotation_enu_from_ned() {
  static const Eigen::Matrix3d r = (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();
  return r;
}

const Eigen::Matrix3d& rotation_flu_from_frd() {
  static const Eigen::Matrix3d r = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return r;
}

Eigen::Quaterniond ned_frd_to_enu_flu(const Eigen::Quaterniond& q_ned_frd) {
  // Both fixed rotations are involutions, so q_ned_enu == q_enu_ned and q_flu_frd == q_frd_flu.
  Eigen::Quaterniond q = q_enu_ned() * q_ned_frd * q_frd_flu();
  q.normalize();
  return q;
}

Eigen::Quaterniond enu_flu_to_ned_frd(const Eigen::Quaterniond& q_enu_flu) {
  Eigen::Quaterniond q = q_enu_ned() * q_enu_flu * q_frd_flu();
  q.normalize();
  return q;
}

Eigen::Quaterniond quaternion_from_px4(const std::array<float, 4>& q_wxyz) {
  return Eigen::Quaterniond(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]);
}

std::array<float, 4> quaternion_to_px4(const Eigen::Quaterniond& q) {
  return {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
          static_cast<float>(q.z())};
}

double ned_yaw_to_enu_yaw(double yaw_ned_rad) { return wrap_pi(kPi / 2.0 - yaw_ned_rad); }

double enu_yaw_to_ned_yaw(double yaw_enu_rad) { return wrap_pi(kPi / 2.0 - yaw_enu_rad); }

Eigen::Vector3d ned_variance_to_enu(const Eigen::Vector3d& var_ned) {
  return Eigen::Vector3d(var_ned.y(), var_ned.x(), var_ned.z());
}

Eigen::Vector3d enu_variance_to_ned(const Eigen::Vector3d& var_enu) {
  return Eigen::Vector3d(var_enu.y(), var_enu.x(), var_enu.z());
}

Eigen::Vector3d frd_variance_to_flu(const Eigen::Vector3d& var_frd) { return var_frd; }

Eigen::Matrix3d ned_covariance_to_enu(const Eigen::Matrix3d& cov_ned) {
  const Eigen::Matrix3d& r = rotation_enu_from_ned();
  return r * cov_ned * r.transpose();
}

Eigen::Matrix3d enu_covariance_to_ned(const Eigen::Matrix3d& cov_enu) {
  const Eigen::Matrix3d& r = rotation_enu_from_ned();  // its own inverse
  return r * cov_enu * r.transpose();
}

Eigen::Matrix3d frd_covariance_to_flu(const Eigen::Matrix3d& cov_frd) {
  const Eigen::Matrix3d& r = rotation_flu_from_frd();
  return r * cov_frd * r.transpose();
}

OdometryStatus convert_odometry(const px4::VehicleOdometry& in, OdometryEnu* out) {
  if (in.pose_frame != px4::kPoseFrameNed && in.pose_frame != px4::kPoseFrameFrd) {
    return OdometryStatus::kUnsupportedFrame;
  }
  if (in.velocity_frame != px4::kVelocityFrameNed && in.velocity_frame != px4::kVelocityFrameFrd &&
      in.velocity_frame != px4::kVelocityFrameBodyFrd) {
    return OdometryStatus::kUnsupportedFrame;
  }
  const bool q_finite = std::isfinite(in.q[0]) && std::isfinite(in.q[1]) &&
                        std::isfinite(in.q[2]) && std::isfinite(in.q[3]);
  if (!all_finite(in.position) || !q_finite) return OdometryStatus::kInvalidPose;
  const Eigen::Quaterniond q_px4 = quaternion_from_px4(in.q);
  if (q_px4.norm() < 1e-6) return OdometryStatus::kInvalidPose;
  if (!all_finite(in.velocity) || !all_finite(in.angular_velocity)) {
    return OdometryStatus::kInvalidVelocity;
  }

  OdometryEnu odom;
  odom.stamp_ns = static_cast<int64_t>(in.timestamp_sample_us) * 1000;
  odom.position_m = ned_to_enu(to_vec(in.position));
  odom.q_enu_flu = ned_frd_to_enu_flu(q_px4.normalized());
  if (in.velocity_frame == px4::kVelocityFrameBodyFrd) {
    odom.velocity_mps = odom.q_enu_flu * frd_to_flu(to_vec(in.velocity));
  } else {
    odom.velocity_mps = ned_to_enu(to_vec(in.velocity));
  }
  odom.angular_velocity_radps = frd_to_flu(to_vec(in.angular_velocity));
  odom.position_variance_m2 = ned_variance_to_enu(to_vec(in.position_variance));
  odom.orientation_variance_rad2 = frd_variance_to_flu(to_vec(in.orientation_variance));
  if (in.velocity_frame == px4::kVelocityFrameBodyFrd) {
    // Rotate the body covariance into the world; off-diagonals are dropped.
    const Eigen::Matrix3d r = odom.q_enu_flu.toRotationMatrix() * rotation_flu_from_frd();
    const Eigen::Matrix3d cov = r * to_vec(in.velocity_variance).asDiagonal() * r.transpose();
    odom.velocity_variance_m2ps2 = cov.diagonal();
  } else {
    odom.velocity_variance_m2ps2 = ned_variance_to_enu(to_vec(in.velocity_variance));
  }
  odom.reset_counter = in.reset_counter;
  odom.arbitrary_heading = in.pose_frame == px4::kPoseFrameFrd;
  *out = odom;
  return OdometryStatus::kOk;
}

}  // namespace hyfcq::px4
