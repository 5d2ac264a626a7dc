#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/ground_tracker/ground_controller.hpp"
#include "support/config_cases.hpp"

namespace hyfcq::ground_tracker {
namespace {

using hyfcq::testing::config_with;
using hyfcq::testing::expect_each_rejected;

constexpr double kTol = 1e-9;

/// Round gains for the hand-computed expectations below (K_y 2, K_p 1, λ_p 0.3, hard switch,
/// no turn-around creep); the tuned defaults are checked separately.
Config example_config() {
  Config c;
  c.yaw_gain_k_y = 2.0;
  c.position_gain_k_p = 1.0;
  c.lambda_p_small_error = 0.3;
  c.weight_blend_width_m = 0.0;
  c.turn_min_speed_mps = 0.0;
  return c;
}

/// The controller of example_config() with the one setting `field` changed to `value`.
template <typename Field>
GroundController example_controller_with(Field Config::*field, Field value) {
  Config c = example_config();
  c.*field = value;
  return GroundController(c);
}

Setpoint make_setpoint(double x, double y, double vx, double vy, double yaw) {
  Setpoint sp;
  sp.position_m = {x, y, 0.0};
  sp.velocity_mps = {vx, vy, 0.0};
  sp.yaw_rad = yaw;
  return sp;
}

State make_state(double x, double y, double yaw) {
  State s;
  s.position_m = {x, y, 0.0};
  s.yaw_rad = yaw;
  return s;
}

TEST(GroundController, DefaultsCarryThePaperMap) {
  const Config c;
  EXPECT_DOUBLE_EQ(c.speed_per_throttle_mps, 6.838);
  EXPECT_DOUBLE_EQ(c.speed_offset_mps, 0.0016);
  EXPECT_DOUBLE_EQ(c.throttle_max, 0.2);
  EXPECT_TRUE(c.validate().empty());
}

TEST(GroundController, RejectsInvalidConfig) {
  expect_each_rejected<GroundController>({
      config_with(&Config::lambda_p_large_error, 1.5),
      config_with(&Config::speed_per_throttle_mps, 0.0),
      config_with(&Config::position_error_threshold_m, 0.01),  // below the deadband
  });
}

// Small error (in the band between deadband and threshold): λ_p = 0.3, λ_d = 0.7.
//   p_e = (0.1, 0), ψ_d^e = 0.2, ψ_p^e = 0 - 0 = 0
//   ψ̇ = 2.0 · (0.7 · 0.2 + 0.3 · 0) = 0.28
//   V_t = ‖(0.3 + 1.0·0.1, 0)‖ = 0.4;  F = (0.4 - 0.0016) / 6.838 = 0.0582626...
TEST(GroundController, KnownSmallErrorGivesKnownCommand) {
  const GroundController ctrl(example_config());
  const Command cmd =
      ctrl.compute(make_setpoint(1.0, 0.5, 0.3, 0.0, 0.2), make_state(0.9, 0.5, 0.0));
  EXPECT_EQ(cmd.status, Status::kOk);
  EXPECT_NEAR(cmd.lambda_p, 0.3, kTol);
  EXPECT_NEAR(cmd.lambda_d, 0.7, kTol);
  EXPECT_NEAR(cmd.body_rates_radps.z(), 0.28, kTol);
  EXPECT_NEAR(cmd.body_rates_radps.x(), 0.0, kTol);
  EXPECT_NEAR(cmd.body_rates_radps.y(), 0.0, kTol);
  EXPECT_NEAR(cmd.speed_target_mps, 0.4, kTol);
  EXPECT_NEAR(cmd.throttle, (0.4 - 0.0016) / 6.838, kTol);
  EXPECT_NEAR(cmd.throttle, 0.05826265, 1e-7);
}

// Large error: λ_p = 0.8, λ_d = 0.2.
//   p_e = (0.3, 0.4), ‖p_e‖ = 0.5; ψ̂ = 0.1, ψ_d = 0
//   ψ_d^e = -0.1; ψ_p^e = atan2(0.4, 0.3) - 0.1 = 0.9272952 - 0.1 = 0.8272952
//   ψ̇ = 2 · (0.2 · -0.1 + 0.8 · 0.8272952) = 1.2836723
//   u = (0.2 + 0.3, 0.4) → V_t = 0.6403124; heading error 0.6747409 - 0.1 = 0.5747 < 0.6 → scale 1
//   F = (0.6403124 - 0.0016) / 6.838 = 0.0934063
TEST(GroundController, KnownLargeErrorGivesKnownCommand) {
  const GroundController ctrl(example_config());
  const Command cmd =
      ctrl.compute(make_setpoint(0.3, 0.4, 0.2, 0.0, 0.0), make_state(0.0, 0.0, 0.1));
  EXPECT_NEAR(cmd.position_error_m, 0.5, kTol);
  EXPECT_NEAR(cmd.lambda_p, 0.8, kTol);
  EXPECT_NEAR(cmd.yaw_error_desired_rad, -0.1, kTol);
  EXPECT_NEAR(cmd.yaw_error_position_rad, 0.8272952, 1e-6);
  EXPECT_NEAR(cmd.body_rates_radps.z(), 1.2836723, 1e-6);
  EXPECT_NEAR(cmd.speed_target_mps, 0.6403124, 1e-6);
  EXPECT_DOUBLE_EQ(cmd.turn_scale, 1.0);
  EXPECT_NEAR(cmd.throttle, 0.0934063, 1e-6);
}

TEST(GroundController, TinyPositionErrorIgnoresPositionYaw) {
  const GroundController ctrl(example_config());
  // p_e = (0, 0.01): ψ_p^e would be π/2, but ‖p_e‖ < deadband → only ψ_d^e counts.
  const Command cmd =
      ctrl.compute(make_setpoint(0.0, 0.01, 0.0, 0.0, 0.1), make_state(0.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(cmd.lambda_p, 0.0);
  EXPECT_DOUBLE_EQ(cmd.yaw_error_position_rad, 0.0);
  EXPECT_NEAR(cmd.body_rates_radps.z(), 2.0 * 0.1, kTol);
}

TEST(GroundController, SmallOvershootDoesNotSpinTheRobot) {
  const GroundController ctrl(example_config());
  // Robot 0.1 m past a stop point (v_d = 0): bearing of p_e is π behind → ψ_p^e ignored,
  // yaw rate from ψ_d^e only (2.0 · 0.05), and u = K_p p_e points backwards → throttle 0.
  const Command cmd =
      ctrl.compute(make_setpoint(0.0, 0.0, 0.0, 0.0, 0.05), make_state(0.1, 0.0, 0.0));
  EXPECT_TRUE(cmd.small_error_behind);
  EXPECT_DOUBLE_EQ(cmd.lambda_p, 0.0);
  EXPECT_NEAR(cmd.body_rates_radps.z(), 0.1, kTol);
  EXPECT_DOUBLE_EQ(cmd.throttle, 0.0);
  // Running 0.1 m ahead of a moving setpoint: still driving, just slower (V_t = 0.5 - 0.1).
  const Command ahead =
      ctrl.compute(make_setpoint(0.0, 0.0, 0.5, 0.0, 0.0), make_state(0.1, 0.0, 0.0));
  EXPECT_NEAR(ahead.body_rates_radps.z(), 0.0, kTol);
  EXPECT_NEAR(ahead.throttle, (0.4 - 0.0016) / 6.838, kTol);
  // The paper's law without the addition turns towards the point behind.
  const Command paper =
      example_controller_with(&Config::ignore_small_error_behind, false)
          .compute(make_setpoint(0.0, 0.0, 0.0, 0.0, 0.05), make_state(0.1, 0.0, 0.0));
  EXPECT_NEAR(paper.lambda_p, 0.3, kTol);
  EXPECT_GT(std::abs(paper.body_rates_radps.z()), 1.0);
  // Beyond the threshold the goal-behind turn-around still applies (see GoalBehind… below).
}

TEST(GroundController, WeightScheduleSwitchesAtThresholds) {
  const GroundController hard(example_config());
  EXPECT_DOUBLE_EQ(hard.lambda_p(0.0), 0.0);
  EXPECT_DOUBLE_EQ(hard.lambda_p(0.02), 0.0);
  EXPECT_DOUBLE_EQ(hard.lambda_p(0.021), 0.3);
  EXPECT_DOUBLE_EQ(hard.lambda_p(0.15), 0.3);
  EXPECT_DOUBLE_EQ(hard.lambda_p(0.151), 0.8);
  EXPECT_DOUBLE_EQ(hard.lambda_p(10.0), 0.8);
  Config c = example_config();
  c.weight_blend_width_m = 0.04;
  const GroundController smooth(c);
  EXPECT_NEAR(smooth.lambda_p(0.04), 0.15, kTol);  // half-way up the first ramp
  EXPECT_NEAR(smooth.lambda_p(0.17), 0.55, kTol);  // half-way up the second ramp
  EXPECT_NEAR(smooth.lambda_p(1.0), 0.8, kTol);
}

TEST(GroundController, ThrottleCappedAtPointTwo) {
  const GroundController ctrl(example_config());
  // V_t = 2.0 m/s → raw F = 0.2922 > 0.2.
  const Command cmd =
      ctrl.compute(make_setpoint(0.0, 0.0, 2.0, 0.0, 0.0), make_state(0.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(cmd.throttle, 0.2);
  EXPECT_TRUE(cmd.throttle_saturated);
  // Zero demanded speed: raw F is slightly negative (offset) → clamped to 0.
  const Command idle =
      ctrl.compute(make_setpoint(0.0, 0.0, 0.0, 0.0, 0.0), make_state(0.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(idle.throttle, 0.0);
}

TEST(GroundController, YawRateLimited) {
  const GroundController ctrl = example_controller_with(&Config::yaw_rate_max_radps, 0.5);
  const Command cmd =
      ctrl.compute(make_setpoint(0.0, 0.0, 0.0, 0.0, 1.0), make_state(0.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(cmd.body_rates_radps.z(), 0.5);
  EXPECT_TRUE(cmd.yaw_rate_saturated);
  const Command neg =
      ctrl.compute(make_setpoint(0.0, 0.0, 0.0, 0.0, -1.0), make_state(0.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(neg.body_rates_radps.z(), -0.5);
}

TEST(GroundController, YawErrorWrapsNearPi) {
  const GroundController ctrl(example_config());
  // ψ̂ = 3.1, ψ_d = -3.1: the short way is +0.0831853 rad, not -6.2.
  const Command cmd =
      ctrl.compute(make_setpoint(0.0, 0.0, 0.0, 0.0, -3.1), make_state(0.0, 0.0, 3.1));
  EXPECT_NEAR(cmd.yaw_error_desired_rad, 2.0 * kPi - 6.2, 1e-12);
  EXPECT_NEAR(cmd.body_rates_radps.z(), 2.0 * (2.0 * kPi - 6.2), 1e-12);
  // Position direction 3.0 rad seen from ψ̂ = -3.0: wrap(6.0) = 6 - 2π = -0.2831853.
  const double r = 0.5;
  const Command pos = ctrl.compute(make_setpoint(r * std::cos(3.0), r * std::sin(3.0), 0, 0, -3.0),
                                   make_state(0.0, 0.0, -3.0));
  EXPECT_NEAR(pos.yaw_error_position_rad, 6.0 - 2.0 * kPi, 1e-12);
  EXPECT_NEAR(pos.yaw_error_desired_rad, 0.0, 1e-12);
  EXPECT_NEAR(pos.body_rates_radps.z(), 2.0 * 0.8 * (6.0 - 2.0 * kPi), 1e-12);
  EXPECT_GT(pos.throttle, 0.0);  // heading error is only 0.28 rad
}

TEST(GroundController, GoalBehindTurnsAroundBeforeDriving) {
  const GroundController ctrl(example_config());
  const double yaw_to_goal = std::atan2(0.05, -1.0);
  const Command cmd =
      ctrl.compute(make_setpoint(-1.0, 0.05, 0.0, 0.0, yaw_to_goal), make_state(0.0, 0.0, 0.0));
  EXPECT_GT(cmd.body_rates_radps.z(), 0.0);  // turns left (the short way to +3.09 rad)
  EXPECT_DOUBLE_EQ(cmd.body_rates_radps.z(), ctrl.config().yaw_rate_max_radps);
  EXPECT_GT(std::abs(cmd.heading_error_rad), 3.0);
  EXPECT_DOUBLE_EQ(cmd.turn_scale, 0.0);
  EXPECT_DOUBLE_EQ(cmd.throttle, 0.0);
  // Half-way through the ramp (heading error 1.05 rad): throttle halved.
  const double yaw = -(0.6 + 1.5) / 2.0;  // goal straight ahead in world x, robot turned away
  const Command half =
      ctrl.compute(make_setpoint(1.0, 0.0, 0.0, 0.0, 0.0), make_state(0.0, 0.0, yaw));
  EXPECT_NEAR(half.turn_scale, 0.5, 1e-9);
  EXPECT_NEAR(half.throttle, 0.5 * (1.0 - 0.0016) / 6.838, 1e-9);
}

TEST(GroundController, NonFiniteInputsGiveZeroCommand) {
  const GroundController ctrl(example_config());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Command cmd = ctrl.compute(make_setpoint(nan, 0.0, 0.0, 0.0, 0.0), make_state(0.0, 0.0, 0.0));
  EXPECT_EQ(cmd.status, Status::kNonFiniteSetpoint);
  EXPECT_DOUBLE_EQ(cmd.throttle, 0.0);
  EXPECT_TRUE(cmd.body_rates_radps.isZero());
  cmd = ctrl.compute(make_setpoint(1.0, 0.0, 0.5, 0.0, inf), make_state(0.0, 0.0, 0.0));
  EXPECT_EQ(cmd.status, Status::kNonFiniteSetpoint);
  State s = make_state(0.0, 0.0, nan);
  cmd = ctrl.compute(make_setpoint(1.0, 0.0, 0.5, 0.0, 0.0), s);
  EXPECT_EQ(cmd.status, Status::kNonFiniteState);
  EXPECT_DOUBLE_EQ(cmd.throttle, 0.0);
  EXPECT_TRUE(cmd.body_rates_radps.isZero());
  s = make_state(0.0, 0.0, 0.0);
  s.velocity_mps.y() = inf;
  EXPECT_EQ(ctrl.compute(make_setpoint(1.0, 0.0, 0.5, 0.0, 0.0), s).status,
            Status::kNonFiniteState);
  EXPECT_STREQ(to_string(Status::kNonFiniteState), "non-finite state");
}

// ---- Closed loop with a unicycle crawler model -------------------------------------------

/// Unicycle with first-order speed and yaw-rate lags; commanded speed from the paper's map
/// V = 6.838 F + 0.0016 (no motion at zero throttle).
struct Crawler {
  double x{0.0}, y{0.0}, yaw{0.0}, speed{0.0}, yaw_rate{0.0};
  static constexpr double kTauSpeedS = 0.2;
  static constexpr double kTauYawRateS = 0.1;

  void step(const Command& cmd, double dt) {
    const double v_cmd = cmd.throttle > 0.0 ? 6.838 * cmd.throttle + 0.0016 : 0.0;
    speed += (v_cmd - speed) * dt / kTauSpeedS;
    yaw_rate += (cmd.body_rates_radps.z() - yaw_rate) * dt / kTauYawRateS;
    yaw = wrap_angle(yaw + yaw_rate * dt);
    x += speed * std::cos(yaw) * dt;
    y += speed * std::sin(yaw) * dt;
  }
  State state() const {
    State s;
    s.position_m = {x, y, 0.0};
    s.velocity_mps = {speed * std::cos(yaw), speed * std::sin(yaw), 0.0};
    s.yaw_rad = yaw;
    return s;
  }
};

constexpr double kDt = 0.01;  // 100 Hz control

TEST(GroundControllerClosedLoop, TracksStraightLineFromLateralOffset) {
  const GroundController ctrl(example_config());
  Crawler robot;
  robot.y = -0.2;  // 0.2 m beside the line
  const double v = 0.5;
  double max_err_late = 0.0;
  for (int k = 0; k <= 1500; ++k) {
    const double t = k * kDt;
    const Setpoint sp = make_setpoint(v * t, 0.0, v, 0.0, 0.0);
    const Command cmd = ctrl.compute(sp, robot.state());
    ASSERT_EQ(cmd.status, Status::kOk);
    ASSERT_LE(cmd.throttle, 0.2);
    if (t > 8.0)
      max_err_late = std::max(max_err_late,
                              std::hypot(sp.position_m.x() - robot.x, sp.position_m.y() - robot.y));
    robot.step(cmd, kDt);
  }
  EXPECT_LT(max_err_late, 0.05);
  EXPECT_LT(std::abs(robot.yaw), 0.05);
}

TEST(GroundControllerClosedLoop, TracksPaperCircleWithBoundedError) {
  // The paper's circle: r = 1.2 m at 0.8 m/s.
  const GroundController ctrl(example_config());
  const double r = 1.2, v = 0.8, w = v / r;
  Crawler robot;
  robot.x = r;
  robot.yaw = kPi / 2.0;
  double sum_err = 0.0, max_err = 0.0, max_yaw_err = 0.0;
  int n = 0;
  for (int k = 0; k <= 3000; ++k) {
    const double t = k * kDt;
    const double th = w * t;
    const Setpoint sp = make_setpoint(r * std::cos(th), r * std::sin(th), -v * std::sin(th),
                                      v * std::cos(th), wrap_angle(th + kPi / 2.0));
    const Command cmd = ctrl.compute(sp, robot.state());
    ASSERT_EQ(cmd.status, Status::kOk);
    if (t > 3.0) {
      const double e = std::hypot(sp.position_m.x() - robot.x, sp.position_m.y() - robot.y);
      sum_err += e;
      max_err = std::max(max_err, e);
      max_yaw_err = std::max(max_yaw_err, std::abs(angle_diff(sp.yaw_rad, robot.yaw)));
      ++n;
    }
    robot.step(cmd, kDt);
  }
  EXPECT_LT(sum_err / n, 0.10);
  EXPECT_LT(max_err, 0.15);
  EXPECT_LT(max_yaw_err, 0.5);
}

TEST(GroundControllerClosedLoop, StopsAtHoldPointWithoutSpinning) {
  // What the mode manager does at a ground-air junction: hold the current position, v = 0.
  const GroundController ctrl(example_config());
  Crawler robot;
  robot.speed = 0.5;
  const Setpoint hold = make_setpoint(0.0, 0.0, 0.0, 0.0, 0.0);
  double max_abs_yaw = 0.0;
  for (int k = 0; k <= 500; ++k) {
    robot.step(ctrl.compute(hold, robot.state()), kDt);
    max_abs_yaw = std::max(max_abs_yaw, std::abs(robot.yaw));
  }
  EXPECT_LT(robot.speed, 1e-3);
  EXPECT_LT(robot.x, 0.15);  // coasted one speed-lag distance (0.5 m/s · 0.2 s) at most
  EXPECT_LT(max_abs_yaw, 0.05);
}

TEST(GroundControllerClosedLoop, GoalBehindIsReachedAfterTurningAround) {
  const GroundController ctrl(example_config());
  Crawler robot;  // at the origin facing +x
  const Setpoint sp = make_setpoint(-1.0, 0.05, 0.0, 0.0, std::atan2(0.05, -1.0));
  double min_x_while_turning = 0.0;
  for (int k = 0; k <= 2000; ++k) {
    const Command cmd = ctrl.compute(sp, robot.state());
    robot.step(cmd, kDt);
    if (std::abs(angle_diff(robot.yaw, 0.0)) < kPi / 2.0) {
      min_x_while_turning = std::max(min_x_while_turning, robot.x);
    }
  }
  EXPECT_LT(min_x_while_turning, 0.05);  // it never drove away from the goal
  // A stationary target leaves a small parking offset: near it the yaw settles between ψ_d and
  // the bearing (λ_d = 0.7), so the bearing ends up beside the robot and the turn scaling stops
  // it. About 5 cm here — inside any goal tolerance of the mission.
  EXPECT_LT(std::hypot(robot.x + 1.0, robot.y - 0.05), 0.06);
}

}  // namespace
}  // namespace hyfcq::ground_tracker

namespace hyfcq::ground_tracker {
namespace {

// A moving setpoint beside-and-behind (|ψ_p^e| = 2 rad < 3π/4) keeps the paper's bearing
// term; straight behind (π) it is ignored like for a setpoint at rest.
TEST(GroundController, MovingSetpointBesideAndBehindKeepsTheBearingTerm) {
  Config c = example_config();
  const GroundController ctrl(c);
  const double yaw = 0.0;
  const Eigen::Vector2d offset(0.1 * std::cos(2.0), 0.1 * std::sin(2.0));  // 0.1 m at 2 rad
  const Command beside =
      ctrl.compute(make_setpoint(offset.x(), offset.y(), 0.5, 0.0, yaw), make_state(0.0, 0.0, yaw));
  EXPECT_FALSE(beside.small_error_behind);
  EXPECT_NEAR(beside.yaw_error_position_rad, 2.0, 1e-9);
  EXPECT_NEAR(beside.body_rates_radps.z(), 2.0 * 0.3 * 2.0, 1e-9);
  // The same point for a setpoint at rest counts as behind (> π/2): no spin.
  const Command rest =
      ctrl.compute(make_setpoint(offset.x(), offset.y(), 0.0, 0.0, yaw), make_state(0.0, 0.0, yaw));
  EXPECT_TRUE(rest.small_error_behind);
  EXPECT_NEAR(rest.body_rates_radps.z(), 0.0, 1e-9);
}

// Turn-around of a crawler that cannot pivot: a large error behind gives the creep speed (so
// the robot turns on its tightest circle), a small one still gives 0.
TEST(GroundController, LargeErrorBehindCreepsInsteadOfStopping) {
  Config c = example_config();
  c.turn_min_speed_mps = 0.15;
  const GroundController ctrl(c);
  const Command large =
      ctrl.compute(make_setpoint(0.0, 1.0, 0.0, 0.0, 0.0), make_state(0.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(large.turn_scale, 0.0);
  EXPECT_TRUE(large.turn_creep);
  EXPECT_NEAR(large.throttle, (0.15 - 0.0016) / 6.838, 1e-12);
  EXPECT_GT(large.body_rates_radps.z(), 0.0);  // turning left, towards the goal
  const Command small =
      ctrl.compute(make_setpoint(0.0, 0.1, 0.0, 0.0, 0.0), make_state(0.0, 0.0, 0.0));
  EXPECT_FALSE(small.turn_creep);
  EXPECT_DOUBLE_EQ(small.throttle, 0.0);
  // Never more than the unscaled command: a goal 0.16 m behind asks for V_t = 0.16 only.
  c.turn_min_speed_mps = 1.0;
  const Command capped = GroundController(c).compute(make_setpoint(-0.16, 0.0, 0.0, 0.0, 0.0),
                                                     make_state(0.0, 0.0, 0.0));
  EXPECT_NEAR(capped.throttle, (0.16 - 0.0016) / 6.838, 1e-12);
}

TEST(GroundController, TunedDefaultsAreValidAndSmooth) {
  const Config c;
  EXPECT_TRUE(c.validate().empty());
  const GroundController ctrl(c);
  // Continuous weight schedule: no jump of λ_p anywhere.
  for (double e = 0.0; e < 0.5; e += 1e-3) {
    EXPECT_LE(std::abs(ctrl.lambda_p(e + 1e-3) - ctrl.lambda_p(e)), 0.8 * 1e-3 / c.weight_blend_width_m + 1e-12);
  }
  Config bad = c;
  bad.behind_angle_moving_rad = 1.0;
  EXPECT_FALSE(bad.validate().empty());
  bad = c;
  bad.turn_min_speed_mps = -0.1;
  EXPECT_FALSE(bad.validate().empty());
}

}  // namespace
}  // namespace hyfcq::ground_tracker
