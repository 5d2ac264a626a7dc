// Unit tests of the turn-capability governor (turn_governor.hpp): the online achievable yaw
// rate, the reference retimer, and the speed limit it hands to the law.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/ground_tracker/ground_controller.hpp"
#include "hyfcq/ground_tracker/turn_governor.hpp"
#include "support/config_cases.hpp"

namespace hyfcq::ground_tracker {
namespace {

using hyfcq::testing::config_with;
using hyfcq::testing::expect_each_rejected;

constexpr int64_t kTickNs = 10'000'000;  // 100 Hz
constexpr double kTickS = 0.01;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Drives the estimator for `seconds` with a constant command; the robot's yaw rate follows
/// the command times `gain` through a 0.2 s lag and is clamped to ±`limit`.
double drive(TurnCapabilityEstimator& est, int64_t& t_ns, double command, double gain,
             double limit, double seconds, double speed_mps = 0.8) {
  double r = 0.0;
  for (int k = 0; k < static_cast<int>(seconds / kTickS); ++k) {
    est.record_command(t_ns, command);
    r += (1.0 - std::exp(-kTickS / 0.2)) * (std::clamp(gain * command, -limit, limit) - r);
    t_ns += kTickNs;
    est.add_measurement(t_ns, r, speed_mps);
  }
  return r;
}

TEST(TurnCapabilityEstimator, LearnsTheLimitOfASaturatedDirectionOnly) {
  TurnCapabilityEstimator est;
  const double prior = est.config().prior_radps;
  int64_t t_ns = 0;
  // Left: commanded at the law's limit (2 rad/s), the robot reaches 0.55 rad/s.
  drive(est, t_ns, 2.0, 0.6, 0.55, 3.0);
  EXPECT_NEAR(est.capability_radps(1.0), 0.55, 0.02);
  EXPECT_GT(est.saturated_count(), 0u);
  EXPECT_DOUBLE_EQ(est.capability_radps(-1.0), prior);
}

TEST(TurnCapabilityEstimator, ASlippingRobotBelowTheCommandLimitIsNotLimited) {
  TurnCapabilityEstimator est;
  int64_t t_ns = 0;
  // Turns at 0.6 x a 1 rad/s command: a larger command would turn it faster.
  drive(est, t_ns, -1.0, 0.6, 5.0, 3.0);
  EXPECT_EQ(est.saturated_count(), 0u);
  EXPECT_DOUBLE_EQ(est.capability_radps(-1.0), est.config().prior_radps);
}

TEST(TurnCapabilityEstimator, ATurnFasterThanBelievedRaisesItAndSlowRobotsDoNotTeach) {
  TurnCapabilityConfig c;
  c.prior_radps = 0.5;
  TurnCapabilityEstimator est(c);
  int64_t t_ns = 0;
  drive(est, t_ns, 0.9, 1.0, 5.0, 2.0);
  EXPECT_NEAR(est.capability_radps(1.0), 0.9, 0.02);
  // Below min_speed_mps the no-pivot limit bounds the turn: no update.
  TurnCapabilityEstimator slow;
  drive(slow, t_ns, 2.0, 0.5, 0.3, 3.0, 0.1);
  EXPECT_EQ(slow.saturated_count(), 0u);
  EXPECT_DOUBLE_EQ(slow.capability_radps(1.0), slow.config().prior_radps);
}

TEST(TurnCapabilityEstimator, RefusesNonFiniteInputAndBadConfig) {
  TurnCapabilityEstimator est;
  est.add_measurement(kTickNs, kNaN, 0.8);
  est.add_measurement(2 * kTickNs, 0.3, kInf);
  EXPECT_EQ(est.refused_count(), 2u);
  EXPECT_DOUBLE_EQ(est.capability_radps(1.0), est.config().prior_radps);
  TurnCapabilityConfig bad;
  bad.prior_radps = 0.1;  // below min_radps
  EXPECT_THROW(TurnCapabilityEstimator{bad}, std::invalid_argument);
  bad = TurnCapabilityConfig{};
  bad.saturated_fraction = 0.0;
  EXPECT_THROW(TurnCapabilityEstimator{bad}, std::invalid_argument);
}

/// Counter-clockwise circle of radius R at speed V from (R, 0).
Setpoint circle_at(double t_s, double radius_m, double speed_mps) {
  const double th = speed_mps / radius_m * t_s;
  Setpoint sp;
  sp.position_m = {radius_m * std::cos(th), radius_m * std::sin(th), 0.0};
  sp.velocity_mps = {-speed_mps * std::sin(th), speed_mps * std::cos(th), 0.0};
  sp.yaw_rad = wrap_angle(th + kPi / 2.0);
  return sp;
}

bool same(const Setpoint& a, const Setpoint& b) {
  return a.position_m == b.position_m && a.velocity_mps == b.velocity_mps &&
         std::memcmp(&a.yaw_rad, &b.yaw_rad, sizeof a.yaw_rad) == 0;
}

TEST(ReferenceRetimer, SpeedLimitIsMarginTimesCapabilityOverCurvature) {
  ReferenceRetimer retimer;  // default: no retiming (max_lag_s 0)
  for (int k = 0; k < 100; ++k) {
    const Setpoint sp = circle_at(k * kTickS, 1.2, 0.8);
    retimer.add_setpoint(k * kTickNs, sp);
    retimer.advance(k * kTickNs, 0.5, 2.0, 1.3, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
    EXPECT_FALSE(retimer.lagging());
    EXPECT_TRUE(same(retimer.setpoint(), sp));
  }
  // κ = 1/1.2: margin · 0.5 · 1.2 (left turn, the left capability).
  EXPECT_NEAR(retimer.speed_limit_mps(), RetimerConfig{}.turn_margin * 0.5 * 1.2, 1e-3);
  EXPECT_NEAR(retimer.reference_yaw_rate_radps(), 0.8 / 1.2, 1e-3);
}

TEST(ReferenceRetimer, LagsWhereTheTurnIsTooTightAndCatchesUpOnAStraight) {
  RetimerConfig c;
  c.max_lag_s = 30.0;
  c.follow_gain = 0.0;  // the robot's position is not part of this test
  c.follow_lead_m = 0.0;
  ReferenceRetimer retimer(c);
  // 5 s of circle needing 0.667 rad/s with a 0.4 rad/s robot: ρ = margin · 0.4 / 0.667.
  int k = 0;
  for (; k < 500; ++k) {
    retimer.add_setpoint(k * kTickNs, circle_at(k * kTickS, 1.2, 0.8));
    retimer.advance(k * kTickNs, 0.4, 0.4, 1.3, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  }
  EXPECT_TRUE(retimer.lagging());
  EXPECT_NEAR(retimer.rate(), c.turn_margin * 0.4 / (0.8 / 1.2), 0.02);
  const double lag_after_circle = retimer.lag_s();
  EXPECT_GT(lag_after_circle, 1.5);
  // The retimed setpoint lies on the circle, behind the newest one.
  EXPECT_NEAR(retimer.setpoint().position_m.head<2>().norm(), 1.2, 1e-3);
  // Then a straight on along the circle's last tangent: the lag closes.
  const Setpoint last = circle_at((k - 1) * kTickS, 1.2, 0.8);
  for (int j = 1; j <= 2500; ++j, ++k) {
    Setpoint sp = last;
    sp.position_m += j * kTickS * last.velocity_mps;
    retimer.add_setpoint(k * kTickNs, sp);
    const Eigen::Vector2d ahead = sp.position_m.head<2>() + 1e3 * last.velocity_mps.head<2>();
    retimer.advance(k * kTickNs, 0.4, 0.4, 1.3, ahead, last.velocity_mps.head<2>());
  }
  EXPECT_FALSE(retimer.lagging());
  EXPECT_DOUBLE_EQ(retimer.lag_s(), 0.0);
}

TEST(ReferenceRetimer, WaitsForARobotThatFallsBehindAndRestartsOnAJump) {
  RetimerConfig c;
  c.max_lag_s = 30.0;
  ReferenceRetimer retimer(c);
  // A straight at 0.8 m/s; the robot stands still at the start: the virtual point stops
  // follow_lead_m ahead of it.
  for (int k = 0; k < 300; ++k) {
    Setpoint sp;
    sp.position_m = {0.8 * k * kTickS, 0.0, 0.0};
    sp.velocity_mps = {0.8, 0.0, 0.0};
    retimer.add_setpoint(k * kTickNs, sp);
    retimer.advance(k * kTickNs, 1.0, 1.0, 0.1, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero());
  }
  ASSERT_TRUE(retimer.lagging());
  EXPECT_LT(retimer.setpoint().position_m.x(), c.follow_lead_m + 0.05);
  // A new plan 2 m away: restart on the newest setpoint.
  Setpoint jumped;
  jumped.position_m = {10.0, 2.0, 0.0};
  jumped.velocity_mps = {0.8, 0.0, 0.0};
  retimer.add_setpoint(300 * kTickNs, jumped);
  EXPECT_FALSE(retimer.lagging());
  EXPECT_TRUE(same(retimer.setpoint(), jumped));
  // Non-finite input empties it.
  jumped.yaw_rad = kNaN;
  retimer.add_setpoint(301 * kTickNs, jumped);
  EXPECT_FALSE(retimer.lagging());
  EXPECT_DOUBLE_EQ(retimer.lag_s(), 0.0);
}

TEST(ReferenceRetimer, RejectsBadConfig) {
  expect_each_rejected<ReferenceRetimer>({
      config_with(&RetimerConfig::turn_margin, 0.0),
      config_with(&RetimerConfig::max_rate, 0.5),
      config_with(&RetimerConfig::max_lag_s, kNaN),
  });
}

TEST(SpeedLimit, CapsTheSpeedTargetAndIsRefusedWhenNaNOrNegative) {
  const GroundController law;
  Setpoint sp;
  sp.position_m = {0.3, 0.0, 0.0};
  sp.velocity_mps = {0.8, 0.0, 0.0};
  const State st;
  Adaptation a;
  const Command free_run = law.compute(sp, st, a);
  EXPECT_NEAR(free_run.speed_target_mps, 0.8 + 2.0 * 0.3, 1e-12);
  a.speed_limit_mps = 0.9;
  const Command limited = law.compute(sp, st, a);
  EXPECT_DOUBLE_EQ(limited.speed_target_mps, 0.9);
  EXPECT_LT(limited.throttle, free_run.throttle);
  a.speed_limit_mps = kNaN;
  EXPECT_EQ(law.compute(sp, st, a).status, Status::kNonFiniteSetpoint);
  a.speed_limit_mps = -1.0;
  EXPECT_EQ(law.compute(sp, st, a).status, Status::kNonFiniteSetpoint);
}

}  // namespace
}  // namespace hyfcq::ground_tracker
