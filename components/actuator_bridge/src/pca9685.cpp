#include "hyfcq/actuator_bridge/pca9685.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

namespace hyfcq::actuator_bridge {
namespace {

constexpr int64_t kRestartDelayUs = 500;

/// x clamped to the range between x0 and x1 (either order), mapped linearly so x0 -> y0, x1 -> y1.
double map_clamped(double x, double x0, double x1, double y0, double y1) {
  const double c = std::clamp(x, std::min(x0, x1), std::max(x0, x1));
  const double s = (c - x0) / (x1 - x0);
  return y0 + s * (y1 - y0);
}

}  // namespace

uint8_t pca9685_prescale(double oscillator_hz, double pwm_hz) {
  if (!(oscillator_hz > 0.0) || !(pwm_hz > 0.0)) {
    throw std::invalid_argument("pca9685_prescale: frequencies must be positive");
  }
  const double raw = std::round(oscillator_hz / (pca9685::kCounterSteps * pwm_hz)) - 1.0;
  const double clamped = std::clamp(raw, static_cast<double>(pca9685::kPrescaleMin),
                                    static_cast<double>(pca9685::kPrescaleMax));
  return static_cast<uint8_t>(clamped);
}

Pca9685::Pca9685(I2cBus& bus, Pca9685Config config, SleepFn sleep_us)
    : bus_(bus), config_(config), sleep_us_(std::move(sleep_us)) {
  prescale_ = pca9685_prescale(config_.oscillator_hz, config_.pwm_hz);
  if (!sleep_us_) {
    sleep_us_ = [](int64_t us) { std::this_thread::sleep_for(std::chrono::microseconds(us)); };
  }
}

void Pca9685::write(uint8_t reg, std::vector<uint8_t> bytes) {
  bus_.write_registers(config_.address, reg, bytes);
}

void Pca9685::initialize() {
  write(pca9685::kRegMode1, {pca9685::kMode1Sleep});
  write(pca9685::kRegPrescale, {prescale_});
  if (config_.totem_pole) write(pca9685::kRegMode2, {pca9685::kMode2OutDrv});
  write(pca9685::kRegMode1, {pca9685::kMode1AutoIncrement});
  sleep_us_(kRestartDelayUs);
  write(pca9685::kRegMode1,
        {static_cast<uint8_t>(pca9685::kMode1Restart | pca9685::kMode1AutoIncrement)});
}

void Pca9685::sleep() {
  write(pca9685::kRegMode1,
        {static_cast<uint8_t>(pca9685::kMode1Sleep | pca9685::kMode1AutoIncrement)});
}

uint16_t Pca9685::pulse_counts(double pulse_us) const {
  if (!std::isfinite(pulse_us) || pulse_us <= 0.0) return 0;
  const double tick_us = period_us() / pca9685::kCounterSteps;
  const double counts = std::round(pulse_us / tick_us);
  return static_cast<uint16_t>(std::min(counts, static_cast<double>(pca9685::kCounterSteps - 1)));
}

void Pca9685::write_channel(int channel, uint16_t on, uint16_t off) {
  if (channel < 0 || channel >= pca9685::kChannelCount) {
    throw std::out_of_range("PCA9685: channel " + std::to_string(channel) + " not in [0, 15]");
  }
  const auto reg = static_cast<uint8_t>(pca9685::kRegLed0OnL + 4 * channel);
  write(reg, {static_cast<uint8_t>(on & 0xFF), static_cast<uint8_t>(on >> 8),
              static_cast<uint8_t>(off & 0xFF), static_cast<uint8_t>(off >> 8)});
}

void Pca9685::set_pulse_us(int channel, double pulse_us) {
  write_channel(channel, 0, pulse_counts(pulse_us));
}

void Pca9685::set_off(int channel) {
  write_channel(channel, 0, static_cast<uint16_t>(pca9685::kLedFullBit << 8));
}

double ServoCalibration::angle_to_pulse_us(double angle_rad) const {
  return map_clamped(angle_rad, min_angle_rad, max_angle_rad, min_pulse_us, max_pulse_us);
}

double ServoCalibration::pulse_us_to_angle(double pulse_us) const {
  return map_clamped(pulse_us, min_pulse_us, max_pulse_us, min_angle_rad, max_angle_rad);
}

}  // namespace hyfcq::actuator_bridge
