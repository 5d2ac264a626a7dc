#pragma once
/// @file Minimal I2C bus interface (register writes), its Linux i2c-dev implementation and a
/// recording fake for tests.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace hyfcq::actuator_bridge {

/// An I2C bus on which register bytes can be written.
class I2cBus {
 public:
  virtual ~I2cBus() = default;
  /// Writes `bytes` starting at register `first_register` of the 7-bit device `address` in one
  /// transaction (the device auto-increments the register).
  /// @throws std::system_error (or std::runtime_error) naming the device on failure.
  virtual void write_registers(uint8_t address, uint8_t first_register,
                               const std::vector<uint8_t>& bytes) = 0;
};

/// Linux i2c-dev bus (/dev/i2c-N). Non-copyable; closes the device on destruction.
class LinuxI2cBus final : public I2cBus {
 public:
  /// Opens /dev/i2c-`bus_number`.
  /// @throws std::system_error naming the device if it cannot be opened.
  explicit LinuxI2cBus(int bus_number);
  /// Opens the given device path (e.g. "/dev/i2c-1").
  explicit LinuxI2cBus(std::string device_path);
  ~LinuxI2cBus() override;
  LinuxI2cBus(const LinuxI2cBus&) = delete;
  LinuxI2cBus& operator=(const LinuxI2cBus&) = delete;

  void write_registers(uint8_t address, uint8_t first_register,
                       const std::vector<uint8_t>& bytes) override;

  const std::string& device_path() const { return device_path_; }

 private:
  void select(uint8_t address);

  std::string device_path_;
  int fd_{-1};
  int selected_address_{-1};
};

/// One recorded register write.
struct I2cWrite {
  uint8_t address{0};
  uint8_t first_register{0};
  std::vector<uint8_t> bytes;
  bool operator==(const I2cWrite& other) const {
    return address == other.address && first_register == other.first_register &&
           bytes == other.bytes;
  }
};

/// Fake bus recording every write, for tests and simulation.
class FakeI2cBus final : public I2cBus {
 public:
  void write_registers(uint8_t address, uint8_t first_register,
                       const std::vector<uint8_t>& bytes) override {
    if (fail_next_) {
      fail_next_ = false;
      throw std::runtime_error("fake i2c: injected write failure");
    }
    writes_.push_back(I2cWrite{address, first_register, bytes});
  }
  const std::vector<I2cWrite>& writes() const { return writes_; }
  void clear() { writes_.clear(); }
  /// Makes the next write throw.
  void fail_next_write() { fail_next_ = true; }

 private:
  std::vector<I2cWrite> writes_;
  bool fail_next_{false};
};

}  // namespace hyfcq::actuator_bridge
