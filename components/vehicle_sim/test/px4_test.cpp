#include <gtest/gtest.h>

#include <cmath>

#include "hyfcq/sim/px4_emulator.hpp"

namespace hyfcq::sim {
namespace {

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
  TruthState airborne = truth_;
  airborne.landed = false;
  airborne.position_m.z() = 2.0;
  EXPECT_EQ(px4_.on_vehicle_command(arm(false), 20 * kMs, airborne).result, CommandResult::kDenied);
  EXPECT_EQ(px4_.status(20 * kMs).arming_state, ArmingState::kArmed);
  EXPECT_EQ(px4_.on_vehicle_command(arm(false, true), 30 * kMs, airborne).result,
            CommandResult::kAccepted);
  EXPECT_EQ(px4_.status(30 * kMs).arming_state, ArmingState::kStandby);
  EXPECT_EQ(px4_.on_vehicle_command(arm(true), 40 * kMs, airborne).result, CommandResult::kDenied);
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
  EXPECT_EQ(static_cast<int>(s.nav_state), 4);
  EXPECT_TRUE(s.failsafe);
  // The stream comes back: no automatic return to OFFBOARD, but a new request works.
  stream(3000 * kMs, 4100 * kMs, 100 * kMs);
  EXPECT_EQ(px4_.status(4050 * kMs).nav_state, NavState::kAutoLoiter);
  EXPECT_EQ(px4_.on_vehicle_command(set_offboard(), 4050 * kMs, truth_).result,
            CommandResult::kAccepted);
  EXPECT_FALSE(px4_.status(4050 * kMs).failsafe);
}

TEST_F(Px4EmulatorTest, HoldOnTheGroundStopsMotorsDemand) {
  stream(0, 1200 * kMs, 100 * kMs);
  px4_.on_vehicle_command(set_offboard(), 1150 * kMs, truth_);
  px4_.on_vehicle_command(arm(true), 1150 * kMs, truth_);
  RatesSetpointIn sp;
  sp.thrust_body[2] = -0.1f;
  sp.yaw_radps = 0.5f;
  px4_.on_rates_setpoint(sp, 1150 * kMs);
  EXPECT_NEAR(px4_.demand(truth_).throttle, 0.1, 1e-6);
  px4_.update(2200 * kMs, truth_);
  ASSERT_EQ(px4_.status(2200 * kMs).nav_state, NavState::kAutoLoiter);
  const ActuatorDemand d = px4_.demand(truth_);
  EXPECT_DOUBLE_EQ(d.throttle, 0.0);
  EXPECT_DOUBLE_EQ(d.body_rates_radps.norm(), 0.0);
}

}  // namespace
}  // namespace hyfcq::sim
