#include "hyfcq/aerial_tracker/latency_compensation.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hyfcq::aerial_tracker {
namespace {

constexpr int64_t kMs = 1'000'000;
constexpr double kG = 9.81;

TEST(StatePredictor, WithoutHistoryMovesAtTheMeasuredVelocityAndRate) {
  StatePredictor p;
  State s;
  s.position_m = {1.0, 2.0, 3.0};
  s.velocity_mps = {1.0, 0.0, -0.5};
  const State out = p.predict(s, Eigen::Vector3d(0.0, 0.0, 1.0), 0, 50 * kMs);
  EXPECT_NEAR(out.position_m.x(), 1.05, 1e-9);
  EXPECT_NEAR(out.position_m.z(), 2.975, 1e-9);
  EXPECT_NEAR(yaw_of(out.orientation), 0.05, 1e-9);
  // A stamp at or after now: unchanged.
  const State same = p.predict(s, Eigen::Vector3d(0.0, 0.0, 1.0), 60 * kMs, 50 * kMs);
  EXPECT_EQ(same.position_m, s.position_m);
}

TEST(StatePredictor, HoverThrustKeepsTheVehicleStill) {
  StatePredictor p;
  for (int i = 0; i <= 10; ++i) p.record_command(10 * i * kMs, Eigen::Vector3d::Zero(), kG);
  State s;
  s.position_m = {0.0, 0.0, 1.0};
  const State out = p.predict(s, Eigen::Vector3d::Zero(), 20 * kMs, 90 * kMs);
  EXPECT_NEAR((out.position_m - s.position_m).norm(), 0.0, 1e-9);
  EXPECT_NEAR(out.velocity_mps.norm(), 0.0, 1e-9);
}

TEST(StatePredictor, IntegratesTheCommandedThrustAndRatesPiecewise) {
  StatePredictor p;
  // 0..30 ms: hover thrust, yaw rate 1 rad/s; from 30 ms: 2 g collective, no rate.
  p.record_command(0, Eigen::Vector3d(0.0, 0.0, 1.0), kG);
  p.record_command(30 * kMs, Eigen::Vector3d::Zero(), 2.0 * kG);
  State s;
  const State out = p.predict(s, Eigen::Vector3d::Zero(), 10 * kMs, 70 * kMs);
  // Yaw: 20 ms at 1 rad/s; level, so the thrust is vertical: 40 ms at +g.
  EXPECT_NEAR(yaw_of(out.orientation), 0.02, 1e-9);
  EXPECT_NEAR(out.velocity_mps.z(), kG * 0.04, 1e-9);
  EXPECT_NEAR(out.position_m.z(), 0.5 * kG * 0.04 * 0.04, 1e-9);
  EXPECT_NEAR(out.position_m.x(), 0.0, 1e-12);
}

TEST(StatePredictor, TiltedThrustAcceleratesSideways) {
  StatePredictor p;
  p.record_command(0, Eigen::Vector3d::Zero(), kG / std::cos(0.2));
  State s;
  s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()));  // pitch
  const State out = p.predict(s, Eigen::Vector3d::Zero(), 0, 100 * kMs);
  EXPECT_NEAR(out.velocity_mps.x(), kG * std::tan(0.2) * 0.1, 1e-9);  // body z tilted toward +x
  EXPECT_NEAR(out.velocity_mps.z(), 0.0, 1e-9);
}

TEST(StatePredictor, HorizonIsCapped) {
  PredictorConfig c;
  c.max_horizon_s = 0.1;
  StatePredictor p(c);
  State s;
  s.velocity_mps = {1.0, 0.0, 0.0};
  const State out = p.predict(s, Eigen::Vector3d::Zero(), 0, 5000 * kMs);
  EXPECT_NEAR(out.position_m.x(), 0.1, 1e-9);
}

TEST(StatePredictor, IgnoresNonFiniteAndOlderCommands) {
  StatePredictor p;
  p.record_command(10 * kMs, Eigen::Vector3d::Zero(), kG);
  p.record_command(5 * kMs, Eigen::Vector3d::Zero(), kG);
  p.record_command(20 * kMs, Eigen::Vector3d(NAN, 0.0, 0.0), kG);
  EXPECT_EQ(p.history_size(), 1u);
}

TEST(ExtrapolateSetpoint, FollowsTheReferenceDerivatives) {
  Setpoint sp;
  sp.position_m = {1.0, 0.0, 1.0};
  sp.velocity_mps = {1.0, 0.0, 0.0};
  sp.acceleration_mps2 = {0.0, 2.0, 0.0};
  sp.jerk_mps3 = {0.0, 0.0, 6.0};
  sp.yaw_rad = 0.1;
  sp.yaw_rate_radps = 0.5;
  const Setpoint out = extrapolate_setpoint(sp, 0, 100 * kMs, 1.0);
  EXPECT_NEAR(out.position_m.x(), 1.1, 1e-12);
  EXPECT_NEAR(out.position_m.y(), 0.01, 1e-12);
  EXPECT_NEAR(out.position_m.z(), 1.001, 1e-12);
  EXPECT_NEAR(out.velocity_mps.y(), 0.2, 1e-12);
  EXPECT_NEAR(out.velocity_mps.z(), 0.03, 1e-12);
  EXPECT_NEAR(out.acceleration_mps2.z(), 0.6, 1e-12);
  EXPECT_NEAR(out.yaw_rad, 0.15, 1e-12);
  // Capped, and never backwards.
  EXPECT_NEAR(extrapolate_setpoint(sp, 0, 5000 * kMs, 0.1).position_m.x(), 1.1, 1e-12);
  EXPECT_EQ(extrapolate_setpoint(sp, 100 * kMs, 0, 1.0).position_m, sp.position_m);
}

}  // namespace
}  // namespace hyfcq::aerial_tracker
