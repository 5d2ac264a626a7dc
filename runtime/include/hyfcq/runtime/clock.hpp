#pragma once
/// @file Clocks: wall time on the robot, simulated time in lockstep composed runs.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>

namespace hyfcq::runtime {

/// Source of "now" for a component. Stamps are int64 nanoseconds.
class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time [ns]: Unix epoch for wall time, 0-based for simulated time.
  virtual int64_t now_ns() const = 0;
  virtual bool is_simulated() const = 0;
};

/// Wall time (system_clock, ns since the Unix epoch).
class WallClock final : public Clock {
 public:
  int64_t now_ns() const override {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
  }
  bool is_simulated() const override { return false; }
};

/// Simulated time, advanced only by the lockstep executor.
class SimClock final : public Clock {
 public:
  int64_t now_ns() const override { return now_ns_.load(std::memory_order_acquire); }
  bool is_simulated() const override { return true; }
  /// Sets the time; must not go backwards.
  void set_ns(int64_t t_ns) { now_ns_.store(t_ns, std::memory_order_release); }

 private:
  std::atomic<int64_t> now_ns_{0};
};

/// Monotonic wall time [ns] for measuring durations (not for stamps).
inline int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

constexpr int64_t kNsPerMs = 1'000'000;
constexpr int64_t kNsPerS = 1'000'000'000;

/// Seconds -> nanoseconds, rounded.
inline int64_t seconds_to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

/// Period [ns] of a rate [Hz].
inline int64_t rate_to_period_ns(double rate_hz) { return seconds_to_ns(1.0 / rate_hz); }

/// True if a stamp is at most `max_age_ns` old (and not more than that in the future).
inline bool is_fresh(int64_t stamp_ns, int64_t now_ns, int64_t max_age_ns) {
  const int64_t age_ns = now_ns - stamp_ns;
  return age_ns <= max_age_ns && age_ns >= -max_age_ns;
}

}  // namespace hyfcq::runtime
