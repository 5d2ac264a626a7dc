#include <gtest/gtest.h>

#include <cmath>

#include "hyfcq/vehicle_sim/flight_dynamics.hpp"
#include "support/config_cases.hpp"

namespace hyfcq::vehicle_sim {
namespace {

using hyfcq::testing::config_with;
using hyfcq::testing::expect_each_rejected;

constexpr double kDt_s = 0.001;

FlightState hovering_at(double z_m, const FlightConfig& config) {
  FlightState s;
  s.position_m = Eigen::Vector3d(0.0, 0.0, z_m);
  s.landed = false;
  s.motor_throttle = config.hover_throttle;
  return s;
}

/// The default vehicle hovering at `z_m` under a hover-throttle command (no body rates).
struct HoverRig {
  FlightConfig config;
  FlightDynamics dynamics{config};
  FlightState state;
  FlightCommand command;

  explicit HoverRig(double z_m) : state(hovering_at(z_m, config)) {
    command.throttle = config.hover_throttle;
  }
  /// Steps the dynamics `steps` times by kDt_s with the current command, lift-off allowed.
  void run(int steps) {
    for (int i = 0; i < steps; ++i) dynamics.step(state, command, kDt_s, true);
  }
};

TEST(ThrustCurve, HoverThrottleLiftsTheMassAndInverts) {
  const FlightConfig config;
  const ThrustCurve curve(config);
  EXPECT_NEAR(curve.thrust_n(config.hover_throttle), config.mass_kg * config.gravity_mps2, 1e-9);
  // 1.6 kg at 0.45 hover with K3 0.68: about 56 N total, i.e. T/W about 3.5 (5" on 4S).
  EXPECT_GT(curve.max_thrust_n() / (config.mass_kg * config.gravity_mps2), 3.0);
  EXPECT_LT(curve.max_thrust_n() / (config.mass_kg * config.gravity_mps2), 4.0);
  for (double u : {0.0, 0.1, 0.45, 0.8, 1.0}) {
    EXPECT_NEAR(curve.throttle_for(curve.thrust_n(u)), u, 1e-9);
  }
  EXPECT_DOUBLE_EQ(curve.throttle_for(1e6), 1.0);
}

TEST(FlightDynamics, HoverThrottleHoldsAltitudeFor10s) {
  HoverRig rig(1.5);
  rig.run(10000);
  const FlightState& s = rig.state;
  EXPECT_NEAR(s.position_m.z(), 1.5, 0.005);
  EXPECT_LT(s.position_m.head<2>().norm(), 1e-6);
  EXPECT_LT(s.velocity_mps.norm(), 1e-3);
  EXPECT_FALSE(s.landed);
  EXPECT_NEAR(s.attitude.norm(), 1.0, 1e-12);
}

TEST(FlightDynamics, ClimbsAboveAndFallsBelowHoverThenTouchesDown) {
  const FlightConfig config;
  const FlightDynamics dynamics(config);
  FlightState s = hovering_at(1.0, config);
  FlightCommand c;
  c.throttle = 0.55;
  for (int i = 0; i < 1000; ++i) dynamics.step(s, c, kDt_s, true);
  EXPECT_GT(s.position_m.z(), 1.3);
  EXPECT_GT(s.velocity_mps.z(), 0.5);
  c.throttle = 0.2;
  bool touched = false;
  double impact_speed = 0.0;
  for (int i = 0; i < 5000 && !touched; ++i) {
    const FlightStepResult r = dynamics.step(s, c, kDt_s, true);
    touched = r.touched_down;
    impact_speed = r.touchdown_vertical_speed_mps;
  }
  ASSERT_TRUE(touched);
  EXPECT_LT(impact_speed, -0.5);
  EXPECT_TRUE(s.landed);
  EXPECT_DOUBLE_EQ(s.position_m.z(), 0.0);
  EXPECT_DOUBLE_EQ(s.velocity_mps.z(), 0.0);
  // Stays on the ground below hover throttle.
  for (int i = 0; i < 1000; ++i) dynamics.step(s, c, kDt_s, true);
  EXPECT_DOUBLE_EQ(s.position_m.z(), 0.0);
}

TEST(FlightDynamics, BodyRateIsFirstOrderWithTau) {
  HoverRig rig(2.0);
  const FlightState& s = rig.state;
  rig.command.body_rates_radps = Eigen::Vector3d(0.0, 0.0, 1.0);
  rig.run(static_cast<int>(std::lround(rig.config.rate_time_constant_s / kDt_s)));
  EXPECT_NEAR(s.body_rates_radps.z(), 1.0 - std::exp(-1.0), 1e-3);
  rig.run(500);
  EXPECT_NEAR(s.body_rates_radps.z(), 1.0, 1e-6);
  EXPECT_GT(yaw_of(s.attitude), 0.4);  // ~0.525 - tau
  // Commanded rates are clamped.
  rig.command.body_rates_radps = Eigen::Vector3d(0.0, 0.0, 100.0);
  rig.run(500);
  EXPECT_NEAR(s.body_rates_radps.z(), rig.config.max_body_rate_radps, 1e-3);
}

TEST(FlightDynamics, RollRateTiltsAndAcceleratesSideways) {
  HoverRig rig(2.0);
  // Roll right-side up -> thrust to -y.
  rig.command.body_rates_radps = Eigen::Vector3d(0.5, 0.0, 0.0);
  rig.run(300);
  rig.command.body_rates_radps.setZero();
  rig.run(500);
  EXPECT_LT(rig.state.velocity_mps.y(), -0.1);
  EXPECT_NEAR(rig.state.velocity_mps.x(), 0.0, 1e-9);
}

TEST(FlightDynamics, LiftOffOnlyWhenAllowedAndAboveWeight) {
  const FlightConfig config;
  const FlightDynamics dynamics(config);
  FlightState s;  // landed at the origin
  FlightCommand c;
  c.throttle = 0.9;
  for (int i = 0; i < 1000; ++i) dynamics.step(s, c, kDt_s, /*liftoff_allowed=*/false);
  EXPECT_TRUE(s.landed);
  EXPECT_DOUBLE_EQ(s.position_m.z(), 0.0);
  bool lifted = false;
  for (int i = 0; i < 1000; ++i) lifted = dynamics.step(s, c, kDt_s, true).lifted_off || lifted;
  EXPECT_TRUE(lifted);
  EXPECT_FALSE(s.landed);
  EXPECT_GT(s.position_m.z(), 1.0);
  // At exactly hover throttle the landed vehicle does not lift off.
  FlightState g;
  g.motor_throttle = config.hover_throttle;
  c.throttle = config.hover_throttle;
  for (int i = 0; i < 1000; ++i) dynamics.step(g, c, kDt_s, true);
  EXPECT_TRUE(g.landed);
}

TEST(FlightDynamics, GroundFrictionStopsSliding) {
  const FlightConfig config;
  const FlightDynamics dynamics(config);
  FlightState s;
  s.velocity_mps = Eigen::Vector3d(1.0, 0.0, 0.0);
  FlightCommand c;
  for (int i = 0; i < 1000; ++i) dynamics.step(s, c, kDt_s, true);
  EXPECT_DOUBLE_EQ(s.velocity_mps.norm(), 0.0);
  // v^2 / (2 mu g)
  EXPECT_NEAR(s.position_m.x(), 1.0 / (2.0 * config.ground_friction_coeff * config.gravity_mps2),
              0.01);
}

TEST(FlightDynamics, RejectsBadConfigAndSanitizesCommands) {
  expect_each_rejected<FlightDynamics>({
      config_with(&FlightConfig::mass_kg, 0.0),
      config_with(&FlightConfig::hover_throttle, 1.2),
  });
  HoverRig rig(1.0);
  rig.command.throttle = std::nan("");
  rig.command.body_rates_radps = Eigen::Vector3d(std::nan(""), 0.0, 0.0);
  rig.run(1);
  EXPECT_TRUE(rig.state.position_m.allFinite());
  EXPECT_TRUE(rig.state.body_rates_radps.allFinite());
}

}  // namespace
}  // namespace hyfcq::vehicle_sim
