#include "hyfcq/actuator_bridge/command_gate.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace hyfcq::actuator_bridge {
namespace {

constexpr int64_t kMs = 1'000'000;
constexpr int64_t kT0 = 10'000 * kMs;

const VehicleCondition kCrawlGround{LocomotionMode::kCrawl, false};
const VehicleCondition kFlyGround{LocomotionMode::kFly, false};
const VehicleCondition kFlyAir{LocomotionMode::kFly, true};

TrackerCommand cmd(double throttle, Eigen::Vector3d rates_flu, int64_t stamp_ns) {
  return TrackerCommand{throttle, rates_flu, stamp_ns};
}

TEST(CommandGate, ForwardsFreshCommandInPx4Frame) {
  CommandGate gate;
  ASSERT_FALSE(gate.submit(cmd(0.6, {0.1, 0.2, 0.3}, kT0), kT0));
  const GateOutput out = gate.step(kFlyAir, kT0 + 10 * kMs);
  EXPECT_EQ(out.action, GateAction::kSendRates);
  EXPECT_EQ(out.status, GateStatus::kOk);
  EXPECT_FALSE(out.fault);
  EXPECT_FLOAT_EQ(out.rates.roll, 0.1f);
  EXPECT_FLOAT_EQ(out.rates.pitch, -0.2f);
  EXPECT_FLOAT_EQ(out.rates.yaw, -0.3f);
  EXPECT_FLOAT_EQ(out.rates.thrust_body[0], 0.0f);
  EXPECT_FLOAT_EQ(out.rates.thrust_body[1], 0.0f);
  EXPECT_FLOAT_EQ(out.rates.thrust_body[2], -0.6f);
  EXPECT_EQ(out.rates.timestamp_us, static_cast<uint64_t>((kT0 + 10 * kMs) / 1000));
  EXPECT_EQ(gate.stats().accepted, 1u);
}

TEST(CommandGate, ClampsThrottlePerMode) {
  CommandGate gate;
  ASSERT_FALSE(gate.submit(cmd(0.5, Eigen::Vector3d::Zero(), kT0), kT0));
  GateOutput crawl = gate.step(kCrawlGround, kT0);
  EXPECT_EQ(crawl.status, GateStatus::kClamped);
  EXPECT_FLOAT_EQ(crawl.rates.thrust_body[2], -0.2f);
  GateOutput fly = gate.step(kFlyGround, kT0);
  EXPECT_EQ(fly.status, GateStatus::kOk);
  EXPECT_FLOAT_EQ(fly.rates.thrust_body[2], -0.5f);
  ASSERT_FALSE(gate.submit(cmd(1.0, Eigen::Vector3d::Zero(), kT0 + 1), kT0 + 1));
  EXPECT_FLOAT_EQ(gate.step(kFlyAir, kT0 + 1).rates.thrust_body[2], -1.0f);
  EXPECT_EQ(gate.stats().clamped, 1u);
}

TEST(CommandGate, RejectsBadCommandsByReason) {
  CommandGate gate;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(gate.submit(cmd(nan, Eigen::Vector3d::Zero(), kT0), kT0), RejectReason::kNonFinite);
  EXPECT_EQ(gate.submit(cmd(0.3, {0.0, inf, 0.0}, kT0), kT0), RejectReason::kNonFinite);
  EXPECT_EQ(gate.submit(cmd(0.3, Eigen::Vector3d::Zero(), 0), kT0), RejectReason::kNonFinite);
  EXPECT_EQ(gate.submit(cmd(-0.01, Eigen::Vector3d::Zero(), kT0), kT0),
            RejectReason::kThrottleOutOfRange);
  EXPECT_EQ(gate.submit(cmd(1.2, Eigen::Vector3d::Zero(), kT0), kT0),
            RejectReason::kThrottleOutOfRange);
  EXPECT_EQ(gate.submit(cmd(0.3, {0.0, 0.0, -50.0}, kT0), kT0), RejectReason::kRateOutOfRange);
  EXPECT_EQ(gate.submit(cmd(0.3, Eigen::Vector3d::Zero(), kT0 + 1000 * kMs), kT0),
            RejectReason::kStampInFuture);
  ASSERT_FALSE(gate.submit(cmd(0.3, Eigen::Vector3d::Zero(), kT0), kT0));
  EXPECT_EQ(gate.submit(cmd(0.3, Eigen::Vector3d::Zero(), kT0 - kMs), kT0),
            RejectReason::kStampOutOfOrder);

  const CommandGateStats& s = gate.stats();
  EXPECT_EQ(s.rejected[static_cast<int>(RejectReason::kNonFinite)], 3u);
  EXPECT_EQ(s.rejected[static_cast<int>(RejectReason::kThrottleOutOfRange)], 2u);
  EXPECT_EQ(s.rejected[static_cast<int>(RejectReason::kRateOutOfRange)], 1u);
  EXPECT_EQ(s.rejected[static_cast<int>(RejectReason::kStampInFuture)], 1u);
  EXPECT_EQ(s.rejected[static_cast<int>(RejectReason::kStampOutOfOrder)], 1u);
  EXPECT_EQ(s.rejected_total(), 8u);
  EXPECT_EQ(s.accepted, 1u);
  EXPECT_STREQ(to_string(RejectReason::kRateOutOfRange), "rate_out_of_range");
}

TEST(CommandGate, RejectedCommandDoesNotReplaceLastValidOne) {
  CommandGate gate;
  ASSERT_FALSE(gate.submit(cmd(0.1, {0.0, 0.0, 0.4}, kT0), kT0));
  EXPECT_TRUE(gate.submit(cmd(std::nan(""), Eigen::Vector3d::Zero(), kT0 + kMs), kT0 + kMs));
  const GateOutput out = gate.step(kCrawlGround, kT0 + 2 * kMs);
  EXPECT_EQ(out.status, GateStatus::kOk);
  EXPECT_FLOAT_EQ(out.rates.yaw, -0.4f);
  EXPECT_FLOAT_EQ(out.rates.thrust_body[2], -0.1f);
}

TEST(CommandGate, NoCommandOnGroundIsZeroOutput) {
  CommandGate gate;
  const GateOutput out = gate.step(kCrawlGround, kT0);
  EXPECT_EQ(out.action, GateAction::kSendRates);
  EXPECT_EQ(out.status, GateStatus::kNoCommand);
  EXPECT_FLOAT_EQ(out.rates.roll, 0.0f);
  EXPECT_FLOAT_EQ(out.rates.yaw, 0.0f);
  EXPECT_FLOAT_EQ(out.rates.thrust_body[2], 0.0f);
}

TEST(CommandGate, StaleOnGroundZeroesThrottleAndRates) {
  CommandGate gate;  // 100 ms default
  ASSERT_FALSE(gate.submit(cmd(0.15, {0.0, 0.0, 1.0}, kT0), kT0));
  EXPECT_EQ(gate.step(kCrawlGround, kT0 + 100 * kMs).status, GateStatus::kOk);  // at the limit
  const GateOutput out = gate.step(kCrawlGround, kT0 + 101 * kMs);
  EXPECT_EQ(out.action, GateAction::kSendRates);
  EXPECT_EQ(out.status, GateStatus::kStaleOnGround);
  EXPECT_FALSE(out.fault);
  EXPECT_FLOAT_EQ(out.rates.yaw, 0.0f);
  EXPECT_FLOAT_EQ(out.rates.thrust_body[2], 0.0f);
  EXPECT_EQ(gate.stats().stale_steps, 1u);
  // A fresh command resumes forwarding.
  ASSERT_FALSE(gate.submit(cmd(0.15, {0.0, 0.0, 1.0}, kT0 + 150 * kMs), kT0 + 150 * kMs));
  EXPECT_EQ(gate.step(kCrawlGround, kT0 + 160 * kMs).status, GateStatus::kOk);
}

TEST(CommandGate, StaleInAirRequestsHoldAndLatches) {
  CommandGateConfig config;
  config.stale_timeout_ns = 50 * kMs;
  config.hold_retry_interval_ns = 500 * kMs;
  CommandGate gate(config);
  ASSERT_FALSE(gate.submit(cmd(0.5, Eigen::Vector3d::Zero(), kT0), kT0));
  EXPECT_EQ(gate.step(kFlyAir, kT0 + 20 * kMs).status, GateStatus::kOk);

  const GateOutput hold = gate.step(kFlyAir, kT0 + 60 * kMs);
  EXPECT_EQ(hold.action, GateAction::kRequestHold);
  EXPECT_EQ(hold.status, GateStatus::kStaleInAir);
  EXPECT_TRUE(hold.fault);
  EXPECT_EQ(hold.hold_command.command, px4::kCmdDoSetMode);
  EXPECT_FLOAT_EQ(hold.hold_command.param1, 1.0f);
  EXPECT_FLOAT_EQ(hold.hold_command.param2, 4.0f);  // AUTO
  EXPECT_FLOAT_EQ(hold.hold_command.param3, 3.0f);  // LOITER (Hold)
  EXPECT_EQ(hold.hold_command.target_system, 1);
  EXPECT_EQ(hold.hold_command.target_component, 1);
  EXPECT_TRUE(hold.hold_command.from_external);

  // Not repeated before the retry interval, repeated after it.
  EXPECT_EQ(gate.step(kFlyAir, kT0 + 100 * kMs).action, GateAction::kNone);
  EXPECT_EQ(gate.step(kFlyAir, kT0 + 560 * kMs).action, GateAction::kRequestHold);
  EXPECT_EQ(gate.stats().hold_requests, 2u);

  // A fresh command does not override the latched hold while airborne.
  ASSERT_FALSE(gate.submit(cmd(0.5, Eigen::Vector3d::Zero(), kT0 + 600 * kMs), kT0 + 600 * kMs));
  const GateOutput latched = gate.step(kFlyAir, kT0 + 610 * kMs);
  EXPECT_NE(latched.action, GateAction::kSendRates);
  EXPECT_TRUE(latched.fault);
  EXPECT_TRUE(gate.hold_latched());

  gate.clear_hold();
  const GateOutput resumed = gate.step(kFlyAir, kT0 + 620 * kMs);
  EXPECT_EQ(resumed.action, GateAction::kSendRates);
  EXPECT_EQ(resumed.status, GateStatus::kOk);
  EXPECT_FALSE(resumed.fault);
}

TEST(CommandGate, HoldIsNotRepeatedOncePx4LeftOffboard) {
  CommandGateConfig config;
  config.hold_retry_interval_ns = 100 * kMs;
  CommandGate gate(config);
  EXPECT_EQ(gate.step(kFlyAir, kT0).action, GateAction::kRequestHold);
  VehicleCondition holding = kFlyAir;
  holding.px4_offboard = false;  // PX4 switched to Hold (or the pilot took over)
  for (int i = 1; i <= 20; ++i) {
    const GateOutput out = gate.step(holding, kT0 + i * 100 * kMs);
    EXPECT_EQ(out.action, GateAction::kNone);
    EXPECT_TRUE(out.fault);
  }
  EXPECT_EQ(gate.stats().hold_requests, 1u);
}

TEST(CommandGate, NoHoldRequestWhenPx4NotInOffboard) {
  CommandGate gate;
  VehicleCondition pilot = kFlyAir;
  pilot.px4_offboard = false;
  const GateOutput out = gate.step(pilot, kT0);
  EXPECT_EQ(out.action, GateAction::kNone);
  EXPECT_EQ(out.status, GateStatus::kStaleInAir);
  EXPECT_EQ(gate.stats().hold_requests, 0u);
}

TEST(CommandGate, NoCommandInAirRequestsHold) {
  CommandGate gate;
  EXPECT_EQ(gate.step(kFlyAir, kT0).action, GateAction::kRequestHold);
}

TEST(CommandGate, HoldLatchClearsOnGroundWithFreshCommand) {
  CommandGate gate;
  EXPECT_EQ(gate.step(kFlyAir, kT0).action, GateAction::kRequestHold);
  // Landed (PX4 held and landed): stale on the ground keeps zero output and the fault flag.
  const GateOutput landed = gate.step(kFlyGround, kT0 + kMs);
  EXPECT_EQ(landed.status, GateStatus::kNoCommand);
  EXPECT_TRUE(landed.fault);
  ASSERT_FALSE(gate.submit(cmd(0.1, Eigen::Vector3d::Zero(), kT0 + 2 * kMs), kT0 + 2 * kMs));
  const GateOutput out = gate.step(kCrawlGround, kT0 + 3 * kMs);
  EXPECT_EQ(out.status, GateStatus::kOk);
  EXPECT_FALSE(out.fault);
  EXPECT_FALSE(gate.hold_latched());
}

TEST(CommandGate, RejectsInvalidConfig) {
  CommandGateConfig config;
  config.crawl_throttle_max = 0.5;
  config.flight_throttle_max = 0.4;
  EXPECT_THROW(CommandGate{config}, std::invalid_argument);
  config = CommandGateConfig{};
  config.stale_timeout_ns = 0;
  EXPECT_THROW(CommandGate{config}, std::invalid_argument);
}

}  // namespace
}  // namespace hyfcq::actuator_bridge
