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

CurveConfig random_config(uint64_t seed) {
  CurveConfig c;
  c.shape = "random";
  c.length_m = 8.0;
  c.v_max_mps = 0.9;
  c.lead_in_m = 1.0;
  c.seed = seed;
  c.max_curvature_1pm = 1.0;
  c.start_xy_m = {0.5, -1.0};
  c.start_yaw_rad = 0.3;
  return c;
}

TEST(ReferenceCurve, RandomCurveHasBoundedCurvatureFromItsPositionsAlone) {
  for (uint64_t seed : {1u, 2u, 3u, 17u, 1000u}) {
    const ReferenceCurve curve(random_config(seed));
    EXPECT_NEAR(curve.perimeter_m(), 8.0, 1e-3) << seed;
    // Chord directions of samples 2 cm apart along the curve (constant speed on the curve):
    // turning angle / mean chord <= the bound, measured on positions only.
    const double dt = 0.02 / 0.9;
    double worst = 0.0, peak_speed = 0.0;
    for (double t = curve.curve_start_time_s(); t + 2.0 * dt <= curve.curve_end_time_s(); t += dt) {
      const Eigen::Vector2d a = curve.sample(t).position_m.head<2>();
      const Eigen::Vector2d b = curve.sample(t + dt).position_m.head<2>();
      const Eigen::Vector2d c = curve.sample(t + 2.0 * dt).position_m.head<2>();
      const double turn = std::abs(wrap_angle(std::atan2((c - b).y(), (c - b).x()) - std::atan2((b - a).y(), (b - a).x())));
      worst = std::max(worst, turn / (0.5 * ((b - a).norm() + (c - b).norm())));
      peak_speed = std::max(peak_speed, curve.sample(t).speed_mps);
    }
    EXPECT_LE(worst, 1.0 * 1.01) << seed;
    EXPECT_GT(worst, 0.3) << seed << ": a random curve that hardly turns";
    EXPECT_NEAR(peak_speed, 0.9, 1e-9) << seed;
    for (double s = 0.0; s <= 8.0; s += 0.01) EXPECT_LE(std::abs(curve.curvature_1pm(s)), 1.0 + 1e-12);
  }
}

TEST(ReferenceCurve, RandomCurveIsC1IncludingTheLeadInAndLeadOut) {
  const ReferenceCurve curve(random_config(7));
  const double dt = 1e-3;
  ReferenceSample prev = curve.sample(curve.start_time_s());
  EXPECT_NEAR(prev.position_m.x(), 0.5, 1e-12);
  EXPECT_NEAR(prev.yaw_rad, 0.3, 1e-12);
  for (double t = curve.start_time_s() + dt; t <= curve.end_time_s(); t += dt) {
    const ReferenceSample s = curve.sample(t);
    // Position continuous (no jump beyond the distance the speed covers) and tangent continuous
    // (heading turns by at most kappa_max * distance), also across the curve's two junctions.
    const double step = (s.position_m - prev.position_m).norm();
    ASSERT_LE(step, 0.9 * dt * 1.001 + 1e-9) << "t " << t;
    ASSERT_LE(std::abs(wrap_angle(s.yaw_rad - prev.yaw_rad)), 1.0 * step * 1.01 + 1e-9) << "t " << t;
    // Velocity is the derivative of position.
    if (t > curve.start_time_s() + 0.01 && t < curve.end_time_s() - 0.01) {
      const Eigen::Vector3d numeric = (curve.sample(t + 1e-5).position_m - curve.sample(t - 1e-5).position_m) / 2e-5;
      ASSERT_NEAR((numeric - s.velocity_mps).norm(), 0.0, 1e-3) << "t " << t;
    }
    prev = s;
  }
}

TEST(ReferenceCurve, RandomCurveIsTheSameForTheSameSeedAndDiffersForAnother) {
  const ReferenceCurve a(random_config(5)), b(random_config(5)), c(random_config(6));
  double max_same = 0.0, max_other = 0.0;
  for (double t = a.start_time_s(); t <= a.end_time_s(); t += 0.1) {
    max_same = std::max(max_same, (a.sample(t).position_m - b.sample(t).position_m).norm());
    max_other = std::max(max_other, (a.sample(t).position_m - c.sample(t).position_m).norm());
  }
  EXPECT_EQ(max_same, 0.0);
  EXPECT_GT(max_other, 0.5);
  // The generator is portable: fixed outputs of splitmix64 from seed 0 (published test vector).
  SeededRandom rng(0);
  EXPECT_EQ(rng.next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(rng.next(), 0x6e789e6aa1b965f4ULL);
}

TEST(ReferenceCurve, RandomCurveMustBeTravelledOnce) {
  CurveConfig c = random_config(1);
  c.laps = 2.0;
  EXPECT_THROW(ReferenceCurve{c}, std::invalid_argument);
  c.laps = 1.0;
  c.max_curvature_1pm = 0.0;
  EXPECT_THROW(ReferenceCurve{c}, std::invalid_argument);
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
