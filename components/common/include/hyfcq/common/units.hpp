#pragma once
/// @file Unit conversions shared by the components: SI units, time stamps in int64 nanoseconds.
/// (The runtime keeps its clock's own constants in hyfcq/runtime/clock.hpp: it may not depend on
/// components.)
#include <cmath>
#include <cstdint>

namespace hyfcq {

/// Nanoseconds per second. An integer that converts exactly to double (1e9), so `t_s * kNsPerS`
/// and `static_cast<double>(t_ns) / kNsPerS` are plain double arithmetic; note that an integer
/// divided by it is an integer division.
inline constexpr int64_t kNsPerS = 1'000'000'000;
/// Nanoseconds per millisecond.
inline constexpr int64_t kNsPerMs = 1'000'000;

/// Seconds -> nanoseconds, rounded to the nearest.
inline int64_t seconds_to_ns(double t_s) { return static_cast<int64_t>(std::llround(t_s * kNsPerS)); }
/// Nanoseconds -> seconds.
inline double ns_to_seconds(int64_t t_ns) { return static_cast<double>(t_ns) / kNsPerS; }

}  // namespace hyfcq
