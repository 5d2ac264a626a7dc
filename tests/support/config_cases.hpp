#pragma once
/// @file Test helper: configurations that differ from the default in one setting, and the check
/// that a component refuses each of a list of invalid ones.
#include <gtest/gtest.h>

#include <cstddef>
#include <initializer_list>
#include <stdexcept>

namespace hyfcq::testing {

/// A default `Config` with the one setting `field` changed to `value` (one invalid case).
template <typename Config, typename Field, typename Value>
Config config_with(Field Config::*field, const Value& value) {
  Config config{};
  config.*field = value;
  return config;
}

/// Expects that constructing a `Checked` from each of `invalid_configs` throws
/// std::invalid_argument; a failure names the case by its position in the list.
template <typename Checked, typename Config>
void expect_each_rejected(std::initializer_list<Config> invalid_configs) {
  std::size_t case_index = 0;
  for (const Config& config : invalid_configs) {
    EXPECT_THROW(Checked{config}, std::invalid_argument) << "invalid config #" << case_index;
    ++case_index;
  }
}

}  // namespace hyfcq::testing
