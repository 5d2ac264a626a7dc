#pragma once
/// @file Angle helpers shared by planning, control and simulation (no DDS).
#include <cmath>

namespace hyfcq {

constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to [-pi, pi) [rad].
inline double wrap_angle(double angle_rad) {
  if (!std::isfinite(angle_rad)) return angle_rad;
  double wrapped = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

/// Signed shortest difference a - b, wrapped to [-pi, pi) [rad].
inline double angle_diff(double a_rad, double b_rad) { return wrap_angle(a_rad - b_rad); }

}  // namespace hyfcq
