#pragma once
/// @file Parameter declarations that recur across components (components only: the pure
/// libraries know no runtime::Parameters).
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "hyfcq/runtime/clock.hpp"
#include "hyfcq/runtime/params.hpp"

namespace hyfcq {

/// The start failure for parameters that are in range but do not fit together or are
/// malformed: "component '<owner>': <what> (<source>)".
inline runtime::ParameterError parameter_error(const runtime::Parameters& p,
                                               const std::string& what) {
  return runtime::ParameterError("component '" + p.owner() + "': " + what + " (" + p.source() +
                                 ")");
}

/// Declares a duration parameter in seconds (unit "s") and returns it in nanoseconds.
inline int64_t declare_duration_ns(runtime::Parameters& p, const std::string& name,
                                   double default_s, runtime::Range range,
                                   const std::string& description) {
  return runtime::seconds_to_ns(p.declare_double(name, default_s, range, "s", description));
}

/// Declares a 3-vector parameter [x, y, z]; any other length fails start naming the key.
inline Eigen::Vector3d declare_vector3(runtime::Parameters& p, const std::string& name,
                                       const Eigen::Vector3d& default_value, runtime::Range range,
                                       const std::string& unit, const std::string& description) {
  const std::vector<double> v = p.declare_doubles(
      name, {default_value.x(), default_value.y(), default_value.z()}, range, unit, description);
  if (v.size() != 3) {
    throw parameter_error(p, "parameter '" + name + "' must have 3 elements [x, y, z], got " +
                                 std::to_string(v.size()));
  }
  return {v[0], v[1], v[2]};
}

}  // namespace hyfcq
