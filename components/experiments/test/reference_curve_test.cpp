#include "hyfcq/experiments/reference_curve.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hyfcq::experiments {
namespace {

TEST(ReferenceCurve, CircleStartsAtTheStartPoseAlongTheHeadingAndHasTheRightPerimeter) {
  CurveConfig c;
  c.start_xy_m = {1.0, 2.0};
  c.start_yaw_rad = 0.5;
  const ReferenceCurve curve(c);
  EXPECT_NEAR(curve.perimeter_m(), 2.0 * M_PI * 1.2, 1e-4);
  const ReferenceSample s0 = curve.sample(0.0);
  EXPECT_NEAR(s0.position_m.x(), 1.0, 1e-9);
  EXPECT_NEAR(s0.position_m.y(), 2.0, 1e-9);
  EXPECT_NEAR(s0.yaw_rad, 0.5, 1e-9);
  EXPECT_EQ(s0.speed_mps, 0.0);
  EXPECT_FALSE(s0.moving);
  // Every point lies on the circle, speed never exceeds v_max, the end is back at the start.
  const Eigen::Vector2d centre = Eigen::Vector2d(1.0, 2.0) + 1.2 * Eigen::Vector2d(-std::sin(0.5), std::cos(0.5));
  for (double t = 0.0; t < curve.end_time_s() + 1.0; t += 0.05) {
    const ReferenceSample s = curve.sample(t);
    EXPECT_NEAR((s.position_m.head<2>() - centre).norm(), 1.2, 1e-3);
    EXPECT_LE(s.speed_mps, 0.8 + 1e-12);
    EXPECT_NEAR(s.velocity_mps.norm(), s.speed_mps, 1e-9);
  }
  const ReferenceSample mid = curve.sample(0.5 * (curve.start_time_s() + curve.end_time_s()));
  EXPECT_NEAR(mid.speed_mps, 0.8, 1e-12);
  EXPECT_NEAR(curve.parameter(curve.end_time_s()), 2.0 * M_PI, 1e-9);
  const ReferenceSample end = curve.sample(curve.end_time_s() + 0.5);
  EXPECT_NEAR(end.position_m.x(), 1.0, 1e-9);
  EXPECT_NEAR(end.position_m.y(), 2.0, 1e-9);
  EXPECT_FALSE(end.moving);
}

TEST(ReferenceCurve, LemniscateHasTheRequestedExtentsAndVelocityIsTheDerivativeOfPosition) {
  CurveConfig c;
  c.shape = "lemniscate";
  c.v_max_mps = 1.0;
  const ReferenceCurve curve(c);
  double max_dist = 0.0, max_speed = 0.0;
  for (double t = curve.start_time_s(); t < curve.end_time_s(); t += 0.01) {
    const ReferenceSample s = curve.sample(t);
    max_dist = std::max(max_dist, s.position_m.norm());
    max_speed = std::max(max_speed, s.speed_mps);
    EXPECT_LE(s.speed_mps, 1.0 + 1e-9);
  }
  EXPECT_NEAR(max_dist, 1.8, 0.01);  // the far tips are 3.6 / 2 from the crossing point
  EXPECT_NEAR(max_speed, 1.0, 1e-3);  // v_max is reached (at the crossing, while cruising)
  EXPECT_NEAR(curve.perimeter_m(), 9.823, 0.005);  // numerical integral of |p'(u)|
  for (double t = curve.start_time_s() + 0.1; t < curve.end_time_s() - 0.1; t += 0.37) {
    const Eigen::Vector3d numeric = (curve.sample(t + 1e-5).position_m - curve.sample(t - 1e-5).position_m) / 2e-5;
    EXPECT_NEAR((numeric - curve.sample(t).velocity_mps).norm(), 0.0, 1e-4);
  }
}

TEST(ReferenceCurve, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3.0 * M_PI / 2.0), -M_PI / 2.0, 1e-12);
  EXPECT_NEAR(wrap_angle(-3.0 * M_PI / 2.0), M_PI / 2.0, 1e-12);
  EXPECT_NEAR(wrap_angle(0.1), 0.1, 1e-12);
}

TEST(ReferenceCurve, BadConfigIsRejected) {
  CurveConfig c;
  c.shape = "square";
  EXPECT_THROW(ReferenceCurve{c}, std::invalid_argument);
}

}  // namespace
}  // namespace hyfcq::experiments
