#pragma once
/// @file PCA9685 16-channel PWM driver (NXP datasheet register map) and the DS3230 servo
/// angle <-> pulse-width mapping.
#include <cstdint>
#include <functional>

#include "hyfcq/actuator_bridge/i2c_bus.hpp"

namespace hyfcq::actuator_bridge {

/// PCA9685 registers and MODE bits.
namespace pca9685 {
constexpr uint8_t kDefaultAddress = 0x40;
constexpr uint8_t kRegMode1 = 0x00;
constexpr uint8_t kRegMode2 = 0x01;
constexpr uint8_t kRegLed0OnL = 0x06;  ///< LEDn_ON_L = 0x06 + 4 n
constexpr uint8_t kRegPrescale = 0xFE;
constexpr uint8_t kMode1Restart = 0x80;
constexpr uint8_t kMode1AutoIncrement = 0x20;
constexpr uint8_t kMode1Sleep = 0x10;
constexpr uint8_t kMode2OutDrv = 0x04;  ///< totem-pole outputs
constexpr uint8_t kLedFullBit = 0x10;   ///< bit 4 of LEDn_ON_H / LEDn_OFF_H
constexpr int kChannelCount = 16;
constexpr int kCounterSteps = 4096;
constexpr uint8_t kPrescaleMin = 3;
constexpr uint8_t kPrescaleMax = 255;
}  // namespace pca9685

/// Driver configuration.
struct Pca9685Config {
  uint8_t address{pca9685::kDefaultAddress};
  double oscillator_hz{25e6};  ///< internal oscillator
  double pwm_hz{50.0};         ///< servo frame rate
  bool totem_pole{true};       ///< MODE2.OUTDRV (servo signal lines)
};

/// Prescale for a PWM frequency: round(osc / (4096 f)) - 1, clamped to [3, 255].
/// 25 MHz and 50 Hz give 121.
uint8_t pca9685_prescale(double oscillator_hz, double pwm_hz);

/// PCA9685 driver over an I2cBus (not owned; must outlive the driver).
class Pca9685 {
 public:
  /// Sleep hook used between wake and restart (datasheet: >= 500 us); tests pass a no-op.
  using SleepFn = std::function<void(int64_t duration_us)>;

  explicit Pca9685(I2cBus& bus, Pca9685Config config = {}, SleepFn sleep_us = {});

  /// Configures the chip: MODE1 = SLEEP, PRESCALE, [MODE2 = OUTDRV], MODE1 = AI (wake),
  /// wait 500 us, MODE1 = RESTART | AI.
  /// @throws whatever the bus throws (the error names the device).
  void initialize();
  /// Puts the oscillator to sleep (outputs off).
  void sleep();

  /// Sets a channel's pulse width [us] (ON at count 0, OFF at round(pulse / tick)).
  /// @throws std::out_of_range for a bad channel; pulse clamped to [0, period).
  void set_pulse_us(int channel, double pulse_us);
  /// Turns a channel fully off (no pulses: the servo goes limp).
  void set_off(int channel);

  /// Counter value for a pulse width: round(pulse_us / (period_us / 4096)), clamped to 4095.
  uint16_t pulse_counts(double pulse_us) const;
  double period_us() const { return 1e6 / config_.pwm_hz; }
  uint8_t prescale() const { return prescale_; }
  const Pca9685Config& config() const { return config_; }

 private:
  void write(uint8_t reg, std::vector<uint8_t> bytes);
  void write_channel(int channel, uint16_t on, uint16_t off);

  I2cBus& bus_;
  Pca9685Config config_;
  SleepFn sleep_us_;
  uint8_t prescale_{0};
};

/// Servo angle <-> pulse-width mapping (linear). Defaults: DS3230 270-degree servo,
/// 500-2500 us over 0-270 deg.
struct ServoCalibration {
  double min_pulse_us{500.0};
  double max_pulse_us{2500.0};
  double min_angle_rad{0.0};
  double max_angle_rad{4.71238898038469};  ///< 270 deg

  /// Pulse width [us] for an angle [rad] (clamped to the calibrated range).
  double angle_to_pulse_us(double angle_rad) const;
  /// Angle [rad] for a pulse width [us] (clamped to the calibrated range).
  double pulse_us_to_angle(double pulse_us) const;
};

}  // namespace hyfcq::actuator_bridge
