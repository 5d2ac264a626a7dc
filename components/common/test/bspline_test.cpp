#include "hyfcq/common/bspline.hpp"

#include <gtest/gtest.h>

#include "hyfcq/common/angles.hpp"

namespace hyfcq {
namespace {

TEST(Angles, WrapIntoHalfOpenRange) {
  EXPECT_NEAR(wrap_angle(3.0 * kPi / 2.0), -kPi / 2.0, 1e-12);
  EXPECT_NEAR(wrap_angle(-3.0 * kPi / 2.0), kPi / 2.0, 1e-12);
  EXPECT_NEAR(wrap_angle(kPi), -kPi, 1e-12);
  EXPECT_NEAR(angle_diff(0.1, 2.0 * kPi - 0.1), 0.2, 1e-12);
}

TEST(UniformBspline, RejectsBadInput) {
  EXPECT_THROW(UniformBspline({Eigen::Vector3d::Zero()}, 0.1), std::invalid_argument);
  std::vector<Eigen::Vector3d> four(4, Eigen::Vector3d::Zero());
  EXPECT_THROW(UniformBspline(four, 0.0), std::invalid_argument);
  four[2].x() = std::nan("");
  EXPECT_THROW(UniformBspline(four, 0.1), std::invalid_argument);
}

TEST(UniformBspline, CollinearEvenlySpacedPointsGiveConstantVelocity) {
  std::vector<Eigen::Vector3d> ctrl;
  for (int i = 0; i < 8; ++i) ctrl.emplace_back(0.5 * i, 0.0, 0.0);
  const UniformBspline spline(ctrl, 0.5);
  EXPECT_EQ(spline.segment_count(), 5);
  EXPECT_DOUBLE_EQ(spline.duration_s(), 2.5);
  for (double t = 0.0; t <= 2.5; t += 0.1) {
    EXPECT_NEAR(spline.velocity(t).x(), 1.0, 1e-9);
    EXPECT_NEAR(spline.acceleration(t).norm(), 0.0, 1e-9);
  }
  EXPECT_NEAR(spline.position(0.0).x(), 0.5, 1e-12);  // (P0 + 4 P1 + P2) / 6
}

TEST(UniformBspline, DerivativesMatchFiniteDifferences) {
  std::vector<Eigen::Vector3d> ctrl = {{0, 0, 0}, {1, 2, 0}, {2, -1, 1}, {4, 0, 2}, {5, 3, 1}, {6, 1, 0}};
  const UniformBspline spline(ctrl, 0.4);
  const double h = 1e-5;
  for (double t = 0.05; t < spline.duration_s() - 0.05; t += 0.13) {
    const Eigen::Vector3d fd_v = (spline.position(t + h) - spline.position(t - h)) / (2 * h);
    const Eigen::Vector3d fd_a = (spline.velocity(t + h) - spline.velocity(t - h)) / (2 * h);
    EXPECT_LT((fd_v - spline.velocity(t)).norm(), 1e-5);
    EXPECT_LT((fd_a - spline.acceleration(t)).norm(), 1e-4);
  }
}

TEST(UniformBspline, FitPassesThroughPointsAndBoundaryDerivatives) {
  std::vector<Eigen::Vector3d> points = {{0, 0, 0}, {0.3, 0.1, 0}, {0.7, 0.3, 0}, {1.2, 0.4, 0.1}, {1.8, 0.4, 0.3}};
  const Eigen::Vector3d v0(0.5, 0.0, 0.0), v1(1.0, 0.0, 0.5);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const UniformBspline spline = UniformBspline::fit(points, 0.5, v0, v1, zero, zero);
  // The least-squares fit is close at the samples (exact when consistent).
  for (size_t i = 0; i < points.size(); ++i) {
    EXPECT_LT((spline.position(0.5 * i) - points[i]).norm(), 0.05) << i;
  }
  EXPECT_LT((spline.velocity(0.0) - v0).norm(), 0.1);
}

TEST(HybridTrajectory, ClassifiesSegmentsByHeight) {
  std::vector<Eigen::Vector3d> ctrl;
  for (int i = 0; i < 10; ++i) ctrl.emplace_back(0.3 * i, 0.0, i < 5 ? 0.0 : 1.0);
  HybridTrajectory traj;
  traj.spline = UniformBspline(ctrl, 0.3);
  traj.z_threshold_m = 0.2;
  traj.classify_segments();
  ASSERT_EQ(traj.segment_modes.size(), 7u);
  EXPECT_EQ(traj.segment_modes.front(), SegmentMode::kGround);
  EXPECT_EQ(traj.segment_modes.back(), SegmentMode::kAir);
  EXPECT_EQ(traj.mode_at(0.0), SegmentMode::kGround);
  EXPECT_EQ(traj.mode_at(100.0), SegmentMode::kAir);
}

}  // namespace
}  // namespace hyfcq
