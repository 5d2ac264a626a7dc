#include <gtest/gtest.h>

#include <cmath>

#include "hyfcq/actuator_bridge/i2c_bus.hpp"
#include "hyfcq/actuator_bridge/morph_servo.hpp"
#include "hyfcq/actuator_bridge/pca9685.hpp"

namespace hyfcq::actuator_bridge {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int64_t kMs = 1'000'000;

Pca9685::SleepFn no_sleep(std::vector<int64_t>* log = nullptr) {
  return [log](int64_t us) {
    if (log) log->push_back(us);
  };
}

TEST(Pca9685, PrescaleFor50HzIs121) {
  EXPECT_EQ(pca9685_prescale(25e6, 50.0), 121);
  EXPECT_EQ(pca9685_prescale(25e6, 1526.0), 3);   // datasheet max rate
  EXPECT_EQ(pca9685_prescale(25e6, 24.0), 253);   // datasheet min rate (~24 Hz)
  EXPECT_EQ(pca9685_prescale(25e6, 1.0), 255);    // clamped
  EXPECT_THROW(pca9685_prescale(25e6, 0.0), std::invalid_argument);
}

TEST(Pca9685, InitializeWritesExactSequence) {
  FakeI2cBus bus;
  std::vector<int64_t> sleeps;
  Pca9685 pwm(bus, Pca9685Config{}, no_sleep(&sleeps));
  pwm.initialize();
  const std::vector<I2cWrite> expected{
      {0x40, 0x00, {0x10}},  // MODE1 = SLEEP
      {0x40, 0xFE, {121}},   // PRESCALE
      {0x40, 0x01, {0x04}},  // MODE2 = OUTDRV
      {0x40, 0x00, {0x20}},  // MODE1 = AI (wake)
      {0x40, 0x00, {0xA0}},  // MODE1 = RESTART | AI
  };
  EXPECT_EQ(bus.writes(), expected);
  ASSERT_EQ(sleeps.size(), 1u);
  EXPECT_GE(sleeps[0], 500);
}

TEST(Pca9685, InitializeWithoutTotemPoleAndOtherAddress) {
  FakeI2cBus bus;
  Pca9685Config config;
  config.address = 0x41;
  config.totem_pole = false;
  Pca9685 pwm(bus, config, no_sleep());
  pwm.initialize();
  ASSERT_EQ(bus.writes().size(), 4u);
  for (const auto& w : bus.writes()) EXPECT_EQ(w.address, 0x41);
  EXPECT_EQ(bus.writes()[1].first_register, 0xFE);
  EXPECT_EQ(bus.writes()[2], (I2cWrite{0x41, 0x00, {0x20}}));
}

TEST(Pca9685, ChannelPulseRegistersAndCounts) {
  FakeI2cBus bus;
  Pca9685 pwm(bus, Pca9685Config{}, no_sleep());
  // 1500 us / (20000 / 4096) us = 307.2 -> 307 = 0x133.
  pwm.set_pulse_us(0, 1500.0);
  EXPECT_EQ(bus.writes().back(), (I2cWrite{0x40, 0x06, {0x00, 0x00, 0x33, 0x01}}));
  // Channel 5 -> LED5_ON_L = 0x06 + 4 * 5 = 0x1A; 500 us -> 102.4 -> 102.
  pwm.set_pulse_us(5, 500.0);
  EXPECT_EQ(bus.writes().back(), (I2cWrite{0x40, 0x1A, {0x00, 0x00, 102, 0x00}}));
  // Channel 15 -> 0x42; 2500 us -> 512 = 0x200.
  pwm.set_pulse_us(15, 2500.0);
  EXPECT_EQ(bus.writes().back(), (I2cWrite{0x40, 0x42, {0x00, 0x00, 0x00, 0x02}}));
  EXPECT_EQ(pwm.pulse_counts(1000.0), 205);    // 204.8
  EXPECT_EQ(pwm.pulse_counts(1e9), 4095);      // clamped
  EXPECT_EQ(pwm.pulse_counts(-5.0), 0);
  EXPECT_EQ(pwm.pulse_counts(std::nan("")), 0);
  pwm.set_off(3);
  EXPECT_EQ(bus.writes().back(), (I2cWrite{0x40, 0x12, {0x00, 0x00, 0x00, 0x10}}));
  EXPECT_THROW(pwm.set_pulse_us(16, 1500.0), std::out_of_range);
  EXPECT_THROW(pwm.set_pulse_us(-1, 1500.0), std::out_of_range);
}

TEST(Pca9685, SleepSetsSleepBit) {
  FakeI2cBus bus;
  Pca9685 pwm(bus, Pca9685Config{}, no_sleep());
  pwm.sleep();
  ASSERT_EQ(bus.writes().size(), 1u);
  EXPECT_EQ(bus.writes()[0].first_register, 0x00);
  EXPECT_TRUE(bus.writes()[0].bytes[0] & 0x10);
}

TEST(ServoCalibration, Ds3230AngleToPulse) {
  const ServoCalibration cal;  // 500-2500 us over 0-270 deg
  EXPECT_DOUBLE_EQ(cal.angle_to_pulse_us(0.0), 500.0);
  EXPECT_DOUBLE_EQ(cal.angle_to_pulse_us(270.0 * kPi / 180.0), 2500.0);
  EXPECT_NEAR(cal.angle_to_pulse_us(135.0 * kPi / 180.0), 1500.0, 1e-9);
  EXPECT_NEAR(cal.angle_to_pulse_us(90.0 * kPi / 180.0), 500.0 + 2000.0 / 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(cal.angle_to_pulse_us(-1.0), 500.0);   // clamped
  EXPECT_DOUBLE_EQ(cal.angle_to_pulse_us(10.0), 2500.0);  // clamped
  for (double a = 0.0; a < 4.7; a += 0.1) {
    EXPECT_NEAR(cal.pulse_us_to_angle(cal.angle_to_pulse_us(a)), a, 1e-12);
  }
}

class MorphServoTest : public ::testing::Test {
 protected:
  FakeI2cBus bus_;
  Pca9685 pwm_{bus_, Pca9685Config{}, no_sleep()};
};

TEST_F(MorphServoTest, UnknownUntilCommanded) {
  MorphServo servo(pwm_);
  EXPECT_EQ(servo.estimate(0).state, MorphState::kUnknown);
  EXPECT_TRUE(bus_.writes().empty());
}

TEST_F(MorphServoTest, FirstCommandAssumesFullTravel) {
  MorphServoConfig config;
  config.channel = 2;
  MorphServo servo(pwm_, config);
  const int64_t t0 = 1000 * kMs;
  servo.command(MorphTarget::kCrawl, t0);
  // Crawl at 0 rad -> 500 us -> 102 counts, channel 2 -> 0x0E.
  EXPECT_EQ(bus_.writes().back(), (I2cWrite{0x40, 0x0E, {0x00, 0x00, 102, 0x00}}));
  EXPECT_EQ(servo.estimate(t0).state, MorphState::kMorphing);
  EXPECT_EQ(servo.estimate(t0 + 1499 * kMs).state, MorphState::kMorphing);
  const MorphEstimate done = servo.estimate(t0 + 1500 * kMs);
  EXPECT_EQ(done.state, MorphState::kCrawl);
  EXPECT_DOUBLE_EQ(done.progress, 1.0);
}

TEST_F(MorphServoTest, ProgressAndReversal) {
  MorphServo servo(pwm_);  // fly at 90 deg, 1.5 s travel
  servo.command(MorphTarget::kCrawl, 0);
  ASSERT_EQ(servo.estimate(2000 * kMs).state, MorphState::kCrawl);

  servo.command(MorphTarget::kFly, 2000 * kMs);
  // Fly pulse: 90 deg -> 1166.7 us -> 238.9 -> 239 counts.
  EXPECT_EQ(bus_.writes().back().bytes[2], 239);
  const MorphEstimate mid = servo.estimate(2750 * kMs);
  EXPECT_EQ(mid.state, MorphState::kMorphing);
  EXPECT_EQ(mid.target, MorphTarget::kFly);
  EXPECT_NEAR(mid.progress, 0.5, 1e-6);
  EXPECT_NEAR(mid.position, 0.5, 1e-6);

  // Re-sending the same target does not restart the clock.
  servo.command(MorphTarget::kFly, 3050 * kMs);
  EXPECT_NEAR(servo.estimate(3050 * kMs).progress, 0.7, 1e-6);
  EXPECT_EQ(servo.estimate(3500 * kMs).state, MorphState::kFly);

  // Reversal mid-travel starts from the estimate.
  servo.command(MorphTarget::kCrawl, 3500 * kMs);
  servo.command(MorphTarget::kFly, 3800 * kMs);  // back after 0.3 s: position 0.8
  const MorphEstimate rev = servo.estimate(3800 * kMs);
  EXPECT_NEAR(rev.position, 0.8, 1e-6);
  EXPECT_NEAR(rev.progress, 0.8, 1e-6);
  EXPECT_EQ(servo.estimate(3800 * kMs + 300 * kMs).state, MorphState::kFly);
}

TEST_F(MorphServoTest, BusFailureLeavesEstimateUnchanged) {
  MorphServo servo(pwm_);
  servo.command(MorphTarget::kCrawl, 0);
  bus_.fail_next_write();
  EXPECT_THROW(servo.command(MorphTarget::kFly, 2000 * kMs), std::runtime_error);
  EXPECT_EQ(servo.estimate(5000 * kMs).state, MorphState::kCrawl);
}

TEST_F(MorphServoTest, RejectsBadConfig) {
  MorphServoConfig config;
  config.travel_time_s = 0.0;
  EXPECT_THROW(MorphServo(pwm_, config), std::invalid_argument);
  config = MorphServoConfig{};
  config.channel = 16;
  EXPECT_THROW(MorphServo(pwm_, config), std::invalid_argument);
}

TEST(LinuxI2cBus, MissingDeviceErrorNamesIt) {
  try {
    LinuxI2cBus bus("/dev/i2c-does-not-exist-77");
    FAIL() << "expected an exception";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/i2c-does-not-exist-77"), std::string::npos)
        << e.what();
  }
}

TEST(SimServoRepeat, RepeatsOnlyWhileOnTheGroundTheArmsAreNotFollowing) {
  constexpr int64_t kPeriod = kSimServoRepeatPeriodNs;
  // Arms still in FLY after a CRAWL command, on the ground: repeat once the period has passed.
  EXPECT_TRUE(should_repeat_sim_servo_command(MorphTarget::kCrawl, MorphState::kFly, false, kPeriod));
  EXPECT_FALSE(should_repeat_sim_servo_command(MorphTarget::kCrawl, MorphState::kFly, false,
                                               kPeriod - 1));
  EXPECT_TRUE(should_repeat_sim_servo_command(MorphTarget::kFly, MorphState::kCrawl, false, 10 * kPeriod));
  EXPECT_TRUE(should_repeat_sim_servo_command(MorphTarget::kFly, MorphState::kUnknown, false, kPeriod));
  // Followed (at the target or moving), in the air, or no simulated state yet: never.
  EXPECT_FALSE(should_repeat_sim_servo_command(MorphTarget::kCrawl, MorphState::kCrawl, false, 10 * kPeriod));
  EXPECT_FALSE(should_repeat_sim_servo_command(MorphTarget::kFly, MorphState::kMorphing, false, 10 * kPeriod));
  EXPECT_FALSE(should_repeat_sim_servo_command(MorphTarget::kCrawl, MorphState::kFly, true, 10 * kPeriod));
  EXPECT_FALSE(should_repeat_sim_servo_command(MorphTarget::kCrawl, std::nullopt, false, 10 * kPeriod));
  // A custom period.
  EXPECT_TRUE(should_repeat_sim_servo_command(MorphTarget::kCrawl, MorphState::kFly, false, 2 * kMs, 2 * kMs));
}

}  // namespace
}  // namespace hyfcq::actuator_bridge
