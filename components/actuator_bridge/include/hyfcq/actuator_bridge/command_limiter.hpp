#pragma once
/// @file Rate limit for vehicle_commands to PX4 (pure, time driven).
///
/// A sliding window: a command may go out only if fewer than `max_commands` went out in the
/// last `window_ns`. Unlike a token bucket (which allows a full bucket plus its refill, i.e. up
/// to twice the rate, inside one window), this guarantees "never more than max_commands in any
/// window", which is the property the fault campaign judges.
#include <cstdint>
#include <deque>

namespace hyfcq::actuator_bridge {

/// Limiter configuration.
struct CommandLimiterConfig {
  int max_commands{4};              ///< per window (campaign limit 5/s; one spare)
  int64_t window_ns{1'000'000'000};  ///< 1 s
};

/// Sliding-window rate limiter. Not thread-safe.
class CommandLimiter {
 public:
  explicit CommandLimiter(CommandLimiterConfig config = {});

  /// True (and the send is recorded) if a command may go out at `now_ns`; false = drop it.
  bool try_send(int64_t now_ns);
  /// Commands refused so far.
  uint64_t dropped() const { return dropped_; }
  /// Commands sent inside the window ending at `now_ns`.
  int in_window(int64_t now_ns);

 private:
  void expire(int64_t now_ns);

  CommandLimiterConfig config_;
  std::deque<int64_t> sent_ns_;
  uint64_t dropped_{0};
};

}  // namespace hyfcq::actuator_bridge
