#include "hyfcq/actuator_bridge/offboard_sequencer.hpp"

#include <stdexcept>

#include "hyfcq/common/enum_names.hpp"

namespace hyfcq::actuator_bridge {

const char* to_string(OffboardState state) {
  static constexpr std::array kNames{"no_status",     "warmup",    "requesting", "active",
                                     "waiting_pilot", "preempted", "failed",     "suspended"};
  return enum_name<OffboardState::kSuspended>(state, kNames, "unknown");
}

OffboardSequencer::OffboardSequencer(OffboardSequencerConfig config) : config_(config) {
  if (config_.stream_period_ns <= 0 || config_.stream_period_ns > 500'000'000) {
    throw std::invalid_argument("OffboardSequencerConfig: stream_period_ns must be in (0, 0.5 s]");
  }
  if (config_.setpoints_before_request < 1 || config_.retry_interval_ns <= 0 ||
      config_.max_attempts < 0 || config_.status_timeout_ns <= 0) {
    throw std::invalid_argument("OffboardSequencerConfig: invalid value");
  }
}

void OffboardSequencer::on_status(const px4::VehicleStatus& status, int64_t now_ns) {
  last_status_ = status;
  last_status_ns_ = now_ns;
}

bool OffboardSequencer::status_fresh(int64_t now_ns) const {
  return last_status_ns_ && now_ns - *last_status_ns_ <= config_.status_timeout_ns;
}

px4::VehicleCommand OffboardSequencer::make_command(uint32_t command, float param1, float param2,
                                                    int64_t now_ns) const {
  px4::VehicleCommand cmd;
  cmd.timestamp_us = now_ns > 0 ? static_cast<uint64_t>(now_ns / 1000) : 0;
  cmd.command = command;
  cmd.param1 = param1;
  cmd.param2 = param2;
  cmd.target_system = config_.target_system;
  cmd.target_component = config_.target_component;
  cmd.source_system = config_.source_system;
  cmd.source_component = config_.source_component;
  cmd.from_external = true;
  return cmd;
}

void OffboardSequencer::restart() {
  state_ = OffboardState::kNoStatus;  // the next step() with fresh status starts a handshake
  keep_stream_count_ = true;
}

void OffboardSequencer::send_requests(int64_t now_ns, OffboardStep* out) {
  if (!px4_offboard()) {
    out->commands.push_back(make_command(px4::kCmdDoSetMode, px4::kModeFlagCustomModeEnabled,
                                         px4::kCustomMainModeOffboard, now_ns));
    ++stats_.mode_requests;
  }
  if (!px4_armed()) {
    out->commands.push_back(make_command(px4::kCmdComponentArmDisarm, 1.0f, 0.0f, now_ns));
    ++stats_.arm_requests;
  }
  ++attempts_;
  last_request_ns_ = now_ns;
}

OffboardStep OffboardSequencer::step(int64_t now_ns, bool offboard_wanted, bool stream_wanted) {
  OffboardStep out;
  const bool fresh = status_fresh(now_ns);

  // 1. PX4 status presence.
  if (!fresh) {
    if (state_ != OffboardState::kNoStatus) {
      if (last_status_ns_) ++stats_.status_losses;
      state_ = OffboardState::kNoStatus;
    }
  } else if (state_ == OffboardState::kNoStatus ||
             (state_ == OffboardState::kSuspended && offboard_wanted)) {
    state_ = config_.auto_arm ? OffboardState::kWarmup : OffboardState::kWaitingPilot;
    // After a status loss the warm-up starts over; after restart() it counts the stream that
    // already ran without a gap (PX4's warm-up is about the stream, not the handshake).
    if (!keep_stream_count_) streamed_since_start_ = 0;
    keep_stream_count_ = false;
    attempts_ = 0;
    ++stats_.handshakes_started;
  }

  // 2. The stream goes on whatever the state, unless the caller stops it.
  if (!stream_wanted) {
    if (streaming_) ++stats_.stream_pauses;
    streaming_ = false;
    streamed_since_start_ = 0;  // PX4 needs the full warm-up after a gap
  } else if (!streaming_ || !last_stream_ns_ ||
             now_ns - *last_stream_ns_ >= config_.stream_period_ns) {
    streaming_ = true;
    px4::OffboardControlMode mode;
    mode.timestamp_us = now_ns > 0 ? static_cast<uint64_t>(now_ns / 1000) : 0;
    mode.body_rate = true;
    out.control_mode = mode;
    last_stream_ns_ = now_ns;
    ++streamed_since_start_;
    ++stats_.control_modes_sent;
  }

  // 3. The caller does not want offboard (e.g. hold latched): no commands.
  if (fresh && !offboard_wanted &&
      (state_ == OffboardState::kWarmup || state_ == OffboardState::kRequesting ||
       state_ == OffboardState::kActive || state_ == OffboardState::kWaitingPilot)) {
    state_ = OffboardState::kSuspended;
  }

  // 4. Handshake.
  const bool confirmed = px4_offboard() && px4_armed();
  switch (state_) {
    case OffboardState::kWarmup:
      if (confirmed) {
        state_ = OffboardState::kActive;
      } else if (streamed_since_start_ >= config_.setpoints_before_request) {
        send_requests(now_ns, &out);
        state_ = OffboardState::kRequesting;
      }
      break;
    case OffboardState::kRequesting:
      if (confirmed) {
        state_ = OffboardState::kActive;
      } else if (now_ns - last_request_ns_ >= config_.retry_interval_ns) {
        if (config_.max_attempts > 0 && attempts_ >= config_.max_attempts) {
          state_ = OffboardState::kFailed;
        } else {
          send_requests(now_ns, &out);
        }
      }
      break;
    case OffboardState::kWaitingPilot:
      if (confirmed) state_ = OffboardState::kActive;
      break;
    case OffboardState::kActive:
      if (!confirmed) state_ = OffboardState::kPreempted;
      break;
    case OffboardState::kNoStatus:
    case OffboardState::kPreempted:
    case OffboardState::kFailed:
    case OffboardState::kSuspended:
      break;
  }
  out.state = state_;
  return out;
}

}  // namespace hyfcq::actuator_bridge
