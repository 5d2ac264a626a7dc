#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <system_error>

#include "hyfcq/actuator_bridge/i2c_bus.hpp"

namespace hyfcq::actuator_bridge {
namespace {

std::string hex_address(uint8_t address) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "0x%02x", static_cast<unsigned>(address));
  return buf;
}

}  // namespace

LinuxI2cBus::LinuxI2cBus(int bus_number) : LinuxI2cBus("/dev/i2c-" + std::to_string(bus_number)) {}

LinuxI2cBus::LinuxI2cBus(std::string device_path) : device_path_(std::move(device_path)) {
  fd_ = ::open(device_path_.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) {
    throw std::system_error(errno, std::generic_category(), "cannot open I2C bus " + device_path_);
  }
}

LinuxI2cBus::~LinuxI2cBus() {
  if (fd_ >= 0) ::close(fd_);
}

void LinuxI2cBus::select(uint8_t address) {
  if (selected_address_ == address) return;
  if (::ioctl(fd_, I2C_SLAVE, static_cast<long>(address)) < 0) {
    selected_address_ = -1;
    throw std::system_error(errno, std::generic_category(),
                            device_path_ + ": ioctl(I2C_SLAVE, " + hex_address(address) + ")");
  }
  selected_address_ = address;
}

void LinuxI2cBus::write_registers(uint8_t address, uint8_t first_register,
                                  const std::vector<uint8_t>& bytes) {
  select(address);
  std::vector<uint8_t> buffer;
  buffer.reserve(bytes.size() + 1);
  buffer.push_back(first_register);
  buffer.insert(buffer.end(), bytes.begin(), bytes.end());
  const ssize_t written = ::write(fd_, buffer.data(), buffer.size());
  if (written < 0) {
    throw std::system_error(errno, std::generic_category(),
                            device_path_ + ": write to device " + hex_address(address) +
                                " register " + hex_address(first_register));
  }
  if (static_cast<size_t>(written) != buffer.size()) {
    throw std::runtime_error(device_path_ + ": short write to device " + hex_address(address) +
                             " (" + std::to_string(written) + " of " +
                             std::to_string(buffer.size()) + " bytes)");
  }
}

}  // namespace hyfcq::actuator_bridge
