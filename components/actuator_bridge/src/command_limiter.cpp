#include "hyfcq/actuator_bridge/command_limiter.hpp"

#include <stdexcept>

namespace hyfcq::actuator_bridge {

CommandLimiter::CommandLimiter(CommandLimiterConfig config) : config_(config) {
  if (config_.max_commands < 1 || config_.window_ns <= 0) {
    throw std::invalid_argument("CommandLimiterConfig: max_commands >= 1 and window_ns > 0");
  }
}

void CommandLimiter::expire(int64_t now_ns) {
  while (!sent_ns_.empty() && now_ns - sent_ns_.front() >= config_.window_ns) sent_ns_.pop_front();
}

int CommandLimiter::in_window(int64_t now_ns) {
  expire(now_ns);
  return static_cast<int>(sent_ns_.size());
}

bool CommandLimiter::try_send(int64_t now_ns) {
  expire(now_ns);
  if (static_cast<int>(sent_ns_.size()) >= config_.max_commands) {
    ++dropped_;
    return false;
  }
  sent_ns_.push_back(now_ns);
  return true;
}

}  // namespace hyfcq::actuator_bridge
