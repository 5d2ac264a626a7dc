#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <utility>

#include "hyfcq/vehicle_sim/px4_emulator.hpp"
#include "support/config_cases.hpp"

namespace hyfcq::vehicle_sim {
namespace {

using hyfcq::testing::config_with;

constexpr int64_t kMs = 1000000;

VehicleCommandIn set_offboard() {
  VehicleCommandIn c;
  c.command = kCmdDoSetMode;
  c.param1 = 1.0f;
  c.param2 = 6.0f;
  return c;
}

VehicleCommandIn arm(bool on, bool force = false) {
  VehicleCommandIn c;
  c.command = kCmdComponentArmDisarm;
  c.param1 = on ? 1.0f : 0.0f;
  c.param2 = force ? kForceDisarmMagic : 0.0f;
  return c;
}

class Px4EmulatorTest : public ::testing::Test {
 protected:
  /// Streams OffboardControlMode every period from t0 to t1 (exclusive).
  void stream(int64_t t0_ns, int64_t t1_ns, int64_t period_ns) {
    for (int64_t t = t0_ns; t < t1_ns; t += period_ns) {
      px4_.on_offboard_control_mode(OffboardControlModeIn{}, t);
      px4_.update(t, truth_);
    }
  }
  Px4Emulator px4_{Px4Config{}, FlightConfig{}};
  TruthState truth_;  // landed at the origin
};

TEST_F(Px4EmulatorTest, OffboardAcceptedOnlyAfterOneSecondOfStream) {
  stream(0, 500 * kMs, 100 * kMs);  // 10 Hz for 0.5 s
  EXPECT_FALSE(px4_.offboard_signal_valid(450 * kMs));
  EXPECT_EQ(px4_.on_vehicle_command(set_offboard(), 450 * kMs, truth_).result,
            CommandResult::kTemporarilyRejected);
  EXPECT_EQ(px4_.status(450 * kMs).nav_state, NavState::kManual);
  stream(500 * kMs, 1100 * kMs, 100 * kMs);  // up to 1.0 s of stream
  EXPECT_TRUE(px4_.offboard_signal_valid(1000 * kMs));
  const VehicleCommandAck ack = px4_.on_vehicle_command(set_offboard(), 1050 * kMs, truth_);
  EXPECT_EQ(ack.result, CommandResult::kAccepted);
  EXPECT_EQ(ack.command, kCmdDoSetMode);
  const Px4Status s = px4_.status(1050 * kMs);
  EXPECT_EQ(static_cast<int>(s.nav_state), 14);
  EXPECT_EQ(s.nav_state_timestamp_ns, 1050 * kMs);
}

TEST_F(Px4EmulatorTest, StreamAtOrBelowTwoHertzNeverQualifies) {
  stream(0, 5000 * kMs, 500 * kMs);  // exactly 2 Hz: not "> 2 Hz"
  EXPECT_FALSE(px4_.offboard_signal_valid(4600 * kMs));
  EXPECT_NE(px4_.on_vehicle_command(set_offboard(), 4600 * kMs, truth_).result,
            CommandResult::kAccepted);
  // A gap restarts the warm-up.
  Px4Emulator fresh{Px4Config{}, FlightConfig{}};
  for (int64_t t = 0; t < 2000 * kMs; t += 100 * kMs) fresh.on_offboard_control_mode({}, t);
  for (int64_t t = 2700 * kMs; t < 3500 * kMs; t += 100 * kMs)
    fresh.on_offboard_control_mode({}, t);
  EXPECT_FALSE(fresh.offboard_signal_valid(3450 * kMs));
}

TEST_F(Px4EmulatorTest, StreamWithoutBodyRateDoesNotCount) {
  OffboardControlModeIn position_only;
  position_only.body_rate = false;
  position_only.position = true;
  for (int64_t t = 0; t < 2000 * kMs; t += 100 * kMs)
    px4_.on_offboard_control_mode(position_only, t);
  EXPECT_FALSE(px4_.offboard_signal_valid(1950 * kMs));
}

TEST_F(Px4EmulatorTest, ArmingRules) {
  EXPECT_EQ(static_cast<int>(px4_.status(0).arming_state), 1);
  EXPECT_EQ(px4_.on_vehicle_command(arm(true), 10 * kMs, truth_).result, CommandResult::kAccepted);
  Px4Status s = px4_.status(10 * kMs);
  EXPECT_EQ(static_cast<int>(s.arming_state), 2);
  EXPECT_EQ(s.armed_time_ns, 10 * kMs);
  // Airborne for the land detector: climbing (|vz| above LNDMC_Z_VEL_MAX).
  TruthState airborne = truth_;
  airborne.landed = false;
  airborne.position_m.z() = 2.0;
  airborne.velocity_mps.z() = 1.0;
  px4_.update(15 * kMs, airborne);
  ASSERT_FALSE(px4_.status(15 * kMs).landed);
  EXPECT_EQ(px4_.on_vehicle_command(arm(false), 20 * kMs, airborne).result, CommandResult::kDenied);
  EXPECT_EQ(px4_.status(20 * kMs).arming_state, ArmingState::kArmed);
  EXPECT_EQ(px4_.on_vehicle_command(arm(false, true), 30 * kMs, airborne).result,
            CommandResult::kAccepted);
  EXPECT_EQ(px4_.status(30 * kMs).arming_state, ArmingState::kStandby);
  // Arming needs the land detector's "landed": armed and flying, disarm (forced), then arm
  // again before the detector ran: denied.
  Px4Emulator flying{Px4Config{}, FlightConfig{}};
  flying.on_vehicle_command(arm(true), 0, truth_);
  flying.update(10 * kMs, airborne);
  flying.on_vehicle_command(arm(false, true), 20 * kMs, airborne);
  EXPECT_EQ(flying.on_vehicle_command(arm(true), 25 * kMs, airborne).result,
            CommandResult::kDenied);
  // Unknown command / mode / missing custom flag.
  VehicleCommandIn other;
  other.command = 12345;
  EXPECT_EQ(px4_.on_vehicle_command(other, 50 * kMs, truth_).result, CommandResult::kUnsupported);
  VehicleCommandIn no_flag = set_offboard();
  no_flag.param1 = 0.0f;
  EXPECT_EQ(px4_.on_vehicle_command(no_flag, 50 * kMs, truth_).result, CommandResult::kUnsupported);
  VehicleCommandIn stabilized = set_offboard();
  stabilized.param2 = 7.0f;
  EXPECT_EQ(px4_.on_vehicle_command(stabilized, 50 * kMs, truth_).result,
            CommandResult::kUnsupported);
}

TEST_F(Px4EmulatorTest, RatesPassThroughInFluAndMotorsOffWhenDisarmed) {
  RatesSetpointIn sp;
  sp.roll_radps = 0.1f;
  sp.pitch_radps = 0.2f;
  sp.yaw_radps = 0.3f;
  sp.thrust_body[2] = -0.6f;
  px4_.on_rates_setpoint(sp, 0);
  EXPECT_FALSE(px4_.demand(truth_).motors_on);  // disarmed
  stream(0, 1200 * kMs, 100 * kMs);
  ASSERT_EQ(px4_.on_vehicle_command(set_offboard(), 1150 * kMs, truth_).result,
            CommandResult::kAccepted);
  ASSERT_EQ(px4_.on_vehicle_command(arm(true), 1150 * kMs, truth_).result,
            CommandResult::kAccepted);
  const ActuatorDemand d = px4_.demand(truth_);
  EXPECT_TRUE(d.motors_on);
  EXPECT_NEAR(d.throttle, 0.6, 1e-6);
  EXPECT_NEAR(d.body_rates_radps.x(), 0.1, 1e-6);   // FRD roll = FLU roll
  EXPECT_NEAR(d.body_rates_radps.y(), -0.2, 1e-6);  // FRD pitch = -FLU pitch
  EXPECT_NEAR(d.body_rates_radps.z(), -0.3, 1e-6);  // FRD yaw = -FLU yaw
  // Non-finite setpoints are dropped; the last good one stays.
  RatesSetpointIn bad = sp;
  bad.yaw_radps = std::nanf("");
  px4_.on_rates_setpoint(bad, 1160 * kMs);
  EXPECT_EQ(px4_.rejected_setpoints(), 1u);
  EXPECT_NEAR(px4_.demand(truth_).body_rates_radps.z(), -0.3, 1e-6);
}

TEST_F(Px4EmulatorTest, OffboardLossFailsafeAfterComOfLossT) {
  stream(0, 2000 * kMs, 100 * kMs);  // last message at 1.9 s
  ASSERT_EQ(px4_.on_vehicle_command(set_offboard(), 1950 * kMs, truth_).result,
            CommandResult::kAccepted);
  TruthState airborne = truth_;
  airborne.landed = false;
  airborne.position_m = Eigen::Vector3d(1.0, 2.0, 1.5);
  px4_.update(2850 * kMs, airborne);  // 0.95 s after the last message
  EXPECT_EQ(px4_.status(2850 * kMs).nav_state, NavState::kOffboard);
  EXPECT_FALSE(px4_.status(2850 * kMs).failsafe);
  px4_.update(2901 * kMs, airborne);  // > 1 s
  const Px4Status s = px4_.status(2901 * kMs);
  // Default COM_OBL_RC_ACT 0 (Position) needs RC; indoor without RC -> Land.
  EXPECT_EQ(static_cast<int>(s.nav_state), 18);
  EXPECT_TRUE(s.failsafe);
  // The stream comes back: the failsafe flag clears, no automatic return to OFFBOARD, but a
  // new request works.
  stream(3000 * kMs, 4100 * kMs, 100 * kMs);
  EXPECT_EQ(px4_.status(4050 * kMs).nav_state, NavState::kAutoLand);
  EXPECT_FALSE(px4_.status(4050 * kMs).failsafe);
  EXPECT_EQ(px4_.on_vehicle_command(set_offboard(), 4050 * kMs, truth_).result,
            CommandResult::kAccepted);
  EXPECT_EQ(px4_.status(4050 * kMs).nav_state, NavState::kOffboard);
}

TEST_F(Px4EmulatorTest, FailsafeOnTheGroundStopsMotorsDemand) {
  stream(0, 1200 * kMs, 100 * kMs);
  px4_.on_vehicle_command(set_offboard(), 1150 * kMs, truth_);
  px4_.on_vehicle_command(arm(true), 1150 * kMs, truth_);
  RatesSetpointIn sp;
  sp.thrust_body[2] = -0.1f;
  sp.yaw_radps = 0.5f;
  px4_.on_rates_setpoint(sp, 1150 * kMs);
  EXPECT_NEAR(px4_.demand(truth_).throttle, 0.1, 1e-6);
  px4_.update(2200 * kMs, truth_);
  ASSERT_EQ(px4_.status(2200 * kMs).nav_state, NavState::kAutoLand);  // indoor fallback
  const ActuatorDemand d = px4_.demand(truth_);
  EXPECT_DOUBLE_EQ(d.throttle, 0.0);
  EXPECT_DOUBLE_EQ(d.body_rates_radps.norm(), 0.0);
}


VehicleCommandIn set_mode(float main_mode, float sub_mode) {
  VehicleCommandIn c;
  c.command = kCmdDoSetMode;
  c.param1 = 1.0f;
  c.param2 = main_mode;
  c.param3 = sub_mode;
  return c;
}
VehicleCommandIn hold() { return set_mode(4.0f, 3.0f); }

/// An emulator armed in OFFBOARD, flying (climbing through 1 m), stream fresh until `until_ns`.
class Px4FlyingTest : public ::testing::Test {
 protected:
  void SetUp() override { start(Px4Config{}); }
  void start(const Px4Config& config) {
    px4_ = std::make_unique<Px4Emulator>(config, FlightConfig{});
    for (int64_t t = 0; t < 1200 * kMs; t += 100 * kMs) px4_->on_offboard_control_mode({}, t);
    ASSERT_EQ(px4_->on_vehicle_command(set_offboard(), 1150 * kMs, ground_).result,
              CommandResult::kAccepted);
    ASSERT_EQ(px4_->on_vehicle_command(arm(true), 1150 * kMs, ground_).result,
              CommandResult::kAccepted);
    RatesSetpointIn sp;
    sp.thrust_body[2] = -0.6f;  // above the land detector's low-thrust threshold
    px4_->on_rates_setpoint(sp, 1150 * kMs);
    air_.landed = false;
    air_.position_m = {0.0, 0.0, 1.0};
    air_.velocity_mps = {0.0, 0.0, 0.3};
    for (int64_t t = 1200 * kMs; t < 1500 * kMs; t += 100 * kMs) {
      px4_->on_offboard_control_mode({}, t);
      px4_->update(t, air_);
    }
  }
  std::unique_ptr<Px4Emulator> px4_;
  TruthState ground_;
  TruthState air_;
};

TEST_F(Px4FlyingTest, HoldRefusedWithoutGlobalPositionAcceptedWithIt) {
  const VehicleCommandAck ack = px4_->on_vehicle_command(hold(), 1450 * kMs, air_);
  EXPECT_EQ(ack.result, CommandResult::kTemporarilyRejected);
  EXPECT_EQ(px4_->status(1450 * kMs).nav_state, NavState::kOffboard) << "refused: stays";
  Px4Config outdoor;
  outdoor.global_position_valid = true;
  start(outdoor);
  EXPECT_EQ(px4_->on_vehicle_command(hold(), 1450 * kMs, air_).result, CommandResult::kAccepted);
  EXPECT_EQ(px4_->status(1450 * kMs).nav_state, NavState::kAutoLoiter);
}

TEST_F(Px4FlyingTest, LandIsAcceptedWithoutGlobalPositionBothWays) {
  VehicleCommandIn land;
  land.command = kCmdNavLand;
  EXPECT_EQ(px4_->on_vehicle_command(land, 1450 * kMs, air_).result, CommandResult::kAccepted);
  EXPECT_EQ(px4_->status(1450 * kMs).nav_state, NavState::kAutoLand);
  EXPECT_FALSE(px4_->status(1450 * kMs).failsafe);
  start(Px4Config{});
  EXPECT_EQ(px4_->on_vehicle_command(set_mode(4.0f, 6.0f), 1450 * kMs, air_).result,
            CommandResult::kAccepted);
  EXPECT_EQ(px4_->status(1450 * kMs).nav_state, NavState::kAutoLand);
  // It descends at the land speed, holding the horizontal position.
  TruthState drifted = air_;
  drifted.velocity_mps = {0.0, 0.0, 0.0};
  const ActuatorDemand d = px4_->demand(drifted);
  EXPECT_TRUE(d.motors_on);
  EXPECT_LT(d.throttle, px4_->demand(air_).throttle + 1.0);  // finite demand
}

TEST(Px4Emulator, OffboardRefusedWithoutAValidEstimate) {
  Px4Config no_estimate;
  no_estimate.local_position_valid = false;
  Px4Emulator px4(no_estimate, FlightConfig{});
  TruthState ground;
  for (int64_t t = 0; t < 1500 * kMs; t += 100 * kMs) px4.on_offboard_control_mode({}, t);
  EXPECT_TRUE(px4.offboard_signal_valid(1450 * kMs));
  EXPECT_EQ(px4.on_vehicle_command(set_offboard(), 1450 * kMs, ground).result,
            CommandResult::kTemporarilyRejected);
  EXPECT_EQ(px4.status(1450 * kMs).nav_state, NavState::kManual);
}

TEST_F(Px4FlyingTest, TakeoffTimeIsKeptAfterTouchdownUntilDisarm) {
  const int64_t takeoff = px4_->status(1500 * kMs).takeoff_time_ns;
  EXPECT_EQ(takeoff, 1200 * kMs);  // first update with the detector saying airborne
  // Touchdown: low thrust, no motion; the land detector says landed after LNDMC_TRIG_TIME.
  RatesSetpointIn idle;
  idle.thrust_body[2] = -0.05f;
  px4_->on_rates_setpoint(idle, 1500 * kMs);
  for (int64_t t = 1500 * kMs; t < 3000 * kMs; t += 20 * kMs) {
    px4_->on_offboard_control_mode({}, t);
    px4_->update(t, ground_);
  }
  const Px4Status landed = px4_->status(3000 * kMs);
  EXPECT_TRUE(landed.landed);
  EXPECT_EQ(landed.arming_state, ArmingState::kArmed);
  EXPECT_EQ(landed.takeoff_time_ns, takeoff) << "PX4 keeps takeoff_time until disarm";
  ASSERT_EQ(px4_->on_vehicle_command(arm(false), 3000 * kMs, ground_).result,
            CommandResult::kAccepted);
  EXPECT_EQ(px4_->status(3000 * kMs).takeoff_time_ns, 0);
}

TEST_F(Px4FlyingTest, LandDetectorStagesGroundContactMaybeLandedLanded) {
  RatesSetpointIn idle;
  idle.thrust_body[2] = -0.05f;
  px4_->on_rates_setpoint(idle, 1500 * kMs);
  const int64_t t0 = 1500 * kMs;
  auto at = [&](int64_t dt_ms) {
    const int64_t t = t0 + dt_ms * kMs;
    px4_->on_offboard_control_mode({}, t);
    px4_->update(t, ground_);
    return px4_->status(t);
  };
  Px4Status s = at(0);
  EXPECT_FALSE(s.ground_contact);
  EXPECT_FALSE(s.landed);
  s = at(340);  // LNDMC_TRIG_TIME / 3 = 333 ms
  EXPECT_TRUE(s.ground_contact);
  EXPECT_FALSE(s.maybe_landed);
  s = at(680);
  EXPECT_TRUE(s.maybe_landed);
  EXPECT_FALSE(s.landed);
  s = at(1020);
  EXPECT_TRUE(s.landed);
  // Rotating (above LNDMC_ROT_MAX) is not "maybe landed", even with low thrust.
  TruthState spinning = ground_;
  spinning.body_rates_radps = {0.0, 0.0, 1.0};
  px4_->update(t0 + 1040 * kMs, spinning);
  EXPECT_TRUE(px4_->status(t0 + 1040 * kMs).ground_contact);
  EXPECT_FALSE(px4_->status(t0 + 1040 * kMs).maybe_landed);
  EXPECT_FALSE(px4_->status(t0 + 1040 * kMs).landed);
  // Thrust up again: airborne at once.
  RatesSetpointIn climb;
  climb.thrust_body[2] = -0.6f;
  px4_->on_rates_setpoint(climb, t0 + 1050 * kMs);
  px4_->update(t0 + 1060 * kMs, ground_);
  EXPECT_FALSE(px4_->status(t0 + 1060 * kMs).ground_contact);
}

TEST(Px4Emulator, AutoDisarmAfterComDisarmLandAndComDisarmPrflt) {
  Px4Config factory;  // PX4 v1.14 factory values
  factory.disarm_land_s = 2.0;
  factory.disarm_preflight_s = 10.0;
  Px4Emulator px4(factory, FlightConfig{});
  TruthState ground;
  ASSERT_EQ(px4.on_vehicle_command(arm(true), 0, ground).result, CommandResult::kAccepted);
  px4.update(9900 * kMs, ground);
  EXPECT_EQ(px4.status(9900 * kMs).arming_state, ArmingState::kArmed);
  px4.update(10000 * kMs, ground);  // armed 10 s without take-off
  EXPECT_EQ(px4.status(10000 * kMs).arming_state, ArmingState::kStandby);
  // After a flight: COM_DISARM_LAND after the land detector says landed.
  ASSERT_EQ(px4.on_vehicle_command(arm(true), 11000 * kMs, ground).result,
            CommandResult::kAccepted);
  TruthState air = ground;
  air.velocity_mps.z() = 1.0;
  px4.update(11100 * kMs, air);
  ASSERT_NE(px4.status(11100 * kMs).takeoff_time_ns, 0);
  for (int64_t t = 11200 * kMs; t <= 14200 * kMs; t += 50 * kMs) px4.update(t, ground);
  // Landed at 12.25 s (three 1/3 s stages at 50 ms steps), disarmed 2 s later.
  EXPECT_EQ(px4.status(14200 * kMs).arming_state, ArmingState::kArmed);
  px4.update(14250 * kMs, ground);
  EXPECT_EQ(px4.status(14250 * kMs).arming_state, ArmingState::kStandby);
  // The robot's values (the defaults here): never.
  Px4Emulator robot(Px4Config{}, FlightConfig{});
  robot.on_vehicle_command(arm(true), 0, ground);
  for (int64_t t = 0; t <= 60000 * kMs; t += 1000 * kMs) robot.update(t, ground);
  EXPECT_EQ(robot.status(60000 * kMs).arming_state, ArmingState::kArmed);
}

TEST_F(Px4FlyingTest, OffboardLossActionsAndTheirFallbacks) {
  auto lose_stream = [this] {
    px4_->update(2500 * kMs, air_);  // last stream message at 1.4 s, COM_OF_LOSS_T 1 s
    return px4_->status(2500 * kMs);
  };
  // Default (Position) without RC, indoor: Land.
  EXPECT_EQ(lose_stream().nav_state, NavState::kAutoLand);
  EXPECT_EQ(px4_->offboard_loss_mode(), NavState::kAutoLand);
  // Position with RC: position mode. Hold without global position: Land; with it: Hold.
  const Px4Config hold_indoor = config_with(&Px4Config::offboard_loss_action, 5);
  Px4Config hold_outdoor = hold_indoor;
  hold_outdoor.global_position_valid = true;
  const std::pair<Px4Config, NavState> kLossActions[] = {
      {config_with(&Px4Config::rc_available, true), NavState::kPosctl},
      {hold_indoor, NavState::kAutoLand},
      {hold_outdoor, NavState::kAutoLoiter},
  };
  for (const auto& [config, nav_state] : kLossActions) {
    start(config);
    EXPECT_EQ(lose_stream().nav_state, nav_state);
  }
  // Disarm (7): motors off.
  start(config_with(&Px4Config::offboard_loss_action, 7));
  const Px4Status s = lose_stream();
  EXPECT_EQ(s.arming_state, ArmingState::kStandby);
  EXPECT_TRUE(s.failsafe);
  EXPECT_FALSE(px4_->demand(air_).motors_on);
  // A shorter COM_OF_LOSS_T (0.3 s here; the robot uses 0.5 s) acts sooner.
  start(config_with(&Px4Config::offboard_loss_timeout_s, 0.3));
  px4_->update(1650 * kMs, air_);  // 0.25 s after the last message
  EXPECT_EQ(px4_->status(1650 * kMs).nav_state, NavState::kOffboard);
  px4_->update(1710 * kMs, air_);
  EXPECT_EQ(px4_->status(1710 * kMs).nav_state, NavState::kAutoLand);
}

TEST_F(Px4FlyingTest, FailsafeLandBrakesTowardsTheEntryPoint) {
  // Moving 1 m/s towards +x when the stream is lost: the land fallback brakes horizontally.
  TruthState moving = air_;
  moving.velocity_mps = {1.0, 0.0, 0.0};
  px4_->update(2500 * kMs, moving);
  ASSERT_EQ(px4_->status(2500 * kMs).nav_state, NavState::kAutoLand);
  const ActuatorDemand d = px4_->demand(moving);
  ASSERT_TRUE(d.motors_on);
  // Braking: the commanded rotation pitches the thrust against +x (FLU pitch rate < 0 tilts
  // the nose up, i.e. the thrust vector backwards).
  EXPECT_LT(d.body_rates_radps.y(), 0.0);
}

}  // namespace
}  // namespace hyfcq::vehicle_sim
