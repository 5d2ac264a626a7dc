#include "hyfcq/px4/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace hyfcq::px4 {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

void expect_vec_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-12) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << "a = " << a.transpose() << ", b = " << b.transpose();
}

/// Same rotation (q and -q are the same attitude).
void expect_same_rotation(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                          double tol = 1e-9) {
  EXPECT_NEAR(std::abs(a.dot(b)), 1.0, tol) << a.coeffs().transpose() << " vs "
                                            << b.coeffs().transpose();
}

Eigen::Quaterniond random_quaternion(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q;
}

TEST(Frames, NedToEnuKnownVector) {
  expect_vec_near(ned_to_enu({1.0, 2.0, 3.0}), {2.0, 1.0, -3.0});
  expect_vec_near(enu_to_ned({2.0, 1.0, -3.0}), {1.0, 2.0, 3.0});
  // North is ENU +y, east is ENU +x, down is ENU -z.
  expect_vec_near(ned_to_enu(Eigen::Vector3d::UnitX()), Eigen::Vector3d::UnitY());
  expect_vec_near(ned_to_enu(Eigen::Vector3d::UnitY()), Eigen::Vector3d::UnitX());
  expect_vec_near(ned_to_enu(Eigen::Vector3d::UnitZ()), -Eigen::Vector3d::UnitZ());
  expect_vec_near(rotation_enu_from_ned() * Eigen::Vector3d(1, 2, 3), {2, 1, -3});
}

TEST(Frames, FrdToFluKnownVector) {
  expect_vec_near(frd_to_flu({1.0, 2.0, 3.0}), {1.0, -2.0, -3.0});
  expect_vec_near(flu_to_frd({1.0, -2.0, -3.0}), {1.0, 2.0, 3.0});
  // A positive FLU yaw rate (counter-clockwise seen from above) is a negative FRD yaw rate.
  expect_vec_near(flu_to_frd({0.0, 0.0, 0.5}), {0.0, 0.0, -0.5});
  // Positive FLU pitch rate (nose down about +y left) is negative FRD pitch rate.
  expect_vec_near(flu_to_frd({0.0, 0.3, 0.0}), {0.0, -0.3, 0.0});
}

TEST(Frames, VectorRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d v(u(rng), u(rng), u(rng));
    expect_vec_near(enu_to_ned(ned_to_enu(v)), v);
    expect_vec_near(flu_to_frd(frd_to_flu(v)), v);
  }
}

TEST(Frames, IdentityPx4AttitudeFacesNorth) {
  // PX4 identity: FRD body aligned with NED, i.e. nose north, level.
  const Eigen::Quaterniond q = ned_frd_to_enu_flu(Eigen::Quaterniond::Identity());
  // Body forward (FLU x) points north = ENU +y; body left points west = ENU -x; up is up.
  expect_vec_near(q * Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 1e-12);
  expect_vec_near(q * Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitX(), 1e-12);
  expect_vec_near(q * Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), 1e-12);
  // That is an ENU yaw of +90 deg about +z.
  expect_same_rotation(q, Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ())));
}

TEST(Frames, HeadingEastIsEnuYawZero) {
  EXPECT_NEAR(ned_yaw_to_enu_yaw(90.0 * kDeg), 0.0, 1e-12);
  EXPECT_NEAR(ned_yaw_to_enu_yaw(0.0), 90.0 * kDeg, 1e-12);
  EXPECT_NEAR(std::abs(ned_yaw_to_enu_yaw(-90.0 * kDeg)), 180.0 * kDeg, 1e-12);
  EXPECT_NEAR(enu_yaw_to_ned_yaw(0.0), 90.0 * kDeg, 1e-12);
  // Quaternion path agrees: PX4 heading +90 deg (about +down) -> body forward points east.
  const Eigen::Quaterniond q_ned_frd(Eigen::AngleAxisd(90.0 * kDeg, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond q = ned_frd_to_enu_flu(q_ned_frd);
  expect_vec_near(q * Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(), 1e-12);
  expect_same_rotation(q, Eigen::Quaterniond::Identity());
}

TEST(Frames, YawRoundTripsAndMatchesQuaternions) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (int i = 0; i < 200; ++i) {
    const double psi = u(rng);
    const double yaw = ned_yaw_to_enu_yaw(psi);
    EXPECT_GE(yaw, -kPi);
    EXPECT_LT(yaw, kPi);
    EXPECT_NEAR(std::remainder(enu_yaw_to_ned_yaw(yaw) - psi, 2 * kPi), 0.0, 1e-12);
    // The yaw extracted from the converted quaternion equals the converted yaw.
    const Eigen::Quaterniond q = ned_frd_to_enu_flu(
        Eigen::Quaterniond(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ())));
    const Eigen::Vector3d fwd = q * Eigen::Vector3d::UnitX();
    EXPECT_NEAR(std::remainder(std::atan2(fwd.y(), fwd.x()) - yaw, 2 * kPi), 0.0, 1e-9);
  }
}

TEST(Frames, RandomQuaternionRoundTripsAndVectorConsistency) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Quaterniond q_ned_frd = random_quaternion(rng);
    const Eigen::Quaterniond q_enu_flu = ned_frd_to_enu_flu(q_ned_frd);
    EXPECT_NEAR(q_enu_flu.norm(), 1.0, 1e-12);
    expect_same_rotation(enu_flu_to_ned_frd(q_enu_flu), q_ned_frd);
    // Rotating a body vector must commute with the frame maps:
    // ENU(R_ned_frd * v_frd) == R_enu_flu * FLU(v_frd).
    const Eigen::Vector3d v_frd(u(rng), u(rng), u(rng));
    expect_vec_near(ned_to_enu(q_ned_frd * v_frd), q_enu_flu * frd_to_flu(v_frd), 1e-9);
  }
}

TEST(Frames, Px4QuaternionArrayIsWFirst) {
  const std::array<float, 4> arr{0.5f, 0.1f, 0.2f, 0.3f};
  const Eigen::Quaterniond q = quaternion_from_px4(arr);
  EXPECT_FLOAT_EQ(static_cast<float>(q.w()), 0.5f);
  EXPECT_FLOAT_EQ(static_cast<float>(q.x()), 0.1f);
  EXPECT_FLOAT_EQ(static_cast<float>(q.z()), 0.3f);
  EXPECT_EQ(quaternion_to_px4(q), arr);
}

TEST(Frames, VarianceAndCovarianceMapping) {
  expect_vec_near(ned_variance_to_enu({1.0, 4.0, 9.0}), {4.0, 1.0, 9.0});
  expect_vec_near(enu_variance_to_ned({4.0, 1.0, 9.0}), {1.0, 4.0, 9.0});
  expect_vec_near(frd_variance_to_flu({1.0, 4.0, 9.0}), {1.0, 4.0, 9.0});
  Eigen::Matrix3d cov_ned;
  cov_ned << 1.0, 0.1, 0.2,
             0.1, 4.0, 0.3,
             0.2, 0.3, 9.0;
  const Eigen::Matrix3d cov_enu = ned_covariance_to_enu(cov_ned);
  EXPECT_DOUBLE_EQ(cov_enu(0, 0), 4.0);   // east-east
  EXPECT_DOUBLE_EQ(cov_enu(1, 1), 1.0);   // north-north
  EXPECT_DOUBLE_EQ(cov_enu(2, 2), 9.0);
  EXPECT_DOUBLE_EQ(cov_enu(0, 1), 0.1);   // east-north == north-east
  EXPECT_DOUBLE_EQ(cov_enu(0, 2), -0.3);  // east-up = -(east-down)
  EXPECT_DOUBLE_EQ(cov_enu(1, 2), -0.2);  // north-up = -(north-down)
  EXPECT_TRUE(enu_covariance_to_ned(cov_enu).isApprox(cov_ned, 1e-15));
  const Eigen::Matrix3d cov_flu = frd_covariance_to_flu(cov_ned);
  EXPECT_DOUBLE_EQ(cov_flu(0, 1), -0.1);
  EXPECT_DOUBLE_EQ(cov_flu(1, 2), 0.3);
  EXPECT_TRUE(frd_covariance_to_flu(cov_flu).isApprox(cov_ned, 1e-15));
  // Covariance of a mapped random vector matches the mapped covariance.
  const Eigen::Vector3d diag = ned_covariance_to_enu(Eigen::Vector3d(1, 4, 9).asDiagonal()).diagonal();
  expect_vec_near(diag, ned_variance_to_enu({1, 4, 9}));
}

TEST(Frames, ConvertOdometryNed) {
  px4::VehicleOdometry odom;
  odom.timestamp_sample_us = 1'500'000;
  odom.position = {1.0f, 2.0f, -3.0f};  // 3 m above ground
  const Eigen::Quaterniond q_ned_frd(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
  odom.q = quaternion_to_px4(q_ned_frd);  // heading east
  odom.velocity = {0.5f, 0.0f, -1.0f};    // north, climbing
  odom.angular_velocity = {0.1f, 0.2f, 0.3f};
  odom.position_variance = {0.01f, 0.04f, 0.09f};
  OdometryEnu out;
  ASSERT_EQ(convert_odometry(odom, &out), OdometryStatus::kOk);
  EXPECT_EQ(out.stamp_ns, 1'500'000'000);
  expect_vec_near(out.position_m, {2.0, 1.0, 3.0}, 1e-6);
  expect_vec_near(out.velocity_mps, {0.0, 0.5, 1.0}, 1e-6);
  expect_vec_near(out.angular_velocity_radps, {0.1, -0.2, -0.3}, 1e-6);
  expect_vec_near(out.position_variance_m2, {0.04, 0.01, 0.09}, 1e-6);
  expect_same_rotation(out.q_enu_flu, Eigen::Quaterniond::Identity(), 1e-6);
  EXPECT_FALSE(out.arbitrary_heading);
}

TEST(Frames, ConvertOdometryBodyVelocity) {
  px4::VehicleOdometry odom;
  odom.q = quaternion_to_px4(
      Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ())));  // east
  odom.velocity_frame = px4::kVelocityFrameBodyFrd;
  odom.velocity = {1.0f, 0.0f, 0.0f};  // forward
  OdometryEnu out;
  ASSERT_EQ(convert_odometry(odom, &out), OdometryStatus::kOk);
  expect_vec_near(out.velocity_mps, {1.0, 0.0, 0.0}, 1e-6);  // east
}

TEST(Frames, ConvertOdometryRejectsInvalid) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  OdometryEnu out;
  out.position_m = {7, 7, 7};
  px4::VehicleOdometry bad_pos;
  bad_pos.position[1] = nan;
  EXPECT_EQ(convert_odometry(bad_pos, &out), OdometryStatus::kInvalidPose);
  px4::VehicleOdometry bad_q;
  bad_q.q = {0.0f, 0.0f, 0.0f, 0.0f};
  EXPECT_EQ(convert_odometry(bad_q, &out), OdometryStatus::kInvalidPose);
  px4::VehicleOdometry bad_vel;
  bad_vel.angular_velocity[2] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(convert_odometry(bad_vel, &out), OdometryStatus::kInvalidVelocity);
  px4::VehicleOdometry bad_frame;
  bad_frame.pose_frame = 0;
  EXPECT_EQ(convert_odometry(bad_frame, &out), OdometryStatus::kUnsupportedFrame);
  expect_vec_near(out.position_m, {7, 7, 7});  // untouched
}

}  // namespace
}  // namespace hyfcq::px4
