#pragma once
/// @file Checks for configuration values, shared by the libraries' `Config::validate()`:
/// every predicate is false for NaN and +-inf.
#include <cmath>
#include <stdexcept>
#include <string>

namespace hyfcq {

/// x is finite and > 0.
inline bool is_positive_finite(double x) { return std::isfinite(x) && x > 0.0; }
/// x is finite and >= 0.
inline bool is_non_negative_finite(double x) { return std::isfinite(x) && x >= 0.0; }
/// x is in [0, 1].
inline bool in_unit_interval(double x) { return std::isfinite(x) && x >= 0.0 && x <= 1.0; }

/// Throws std::invalid_argument("<what>: <problem>") when `config.validate()` names a problem
/// (an empty string means valid); a library constructor's first step.
template <class Config>
void require_valid(const Config& config, const std::string& what) {
  const std::string problem = config.validate();
  if (!problem.empty()) throw std::invalid_argument(what + ": " + problem);
}

}  // namespace hyfcq
