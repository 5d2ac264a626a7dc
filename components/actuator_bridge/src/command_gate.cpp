#include "hyfcq/actuator_bridge/command_gate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hyfcq/common/enum_names.hpp"
#include "hyfcq/px4/frames.hpp"

namespace hyfcq::actuator_bridge {
namespace {

uint64_t to_us(int64_t t_ns) { return t_ns > 0 ? static_cast<uint64_t>(t_ns / 1000) : 0; }

}  // namespace

const char* to_string(RejectReason reason) {
  static constexpr std::array kNames{"non_finite", "throttle_out_of_range", "rate_out_of_range",
                                     "stamp_in_future", "stamp_out_of_order"};
  return enum_name<RejectReason::kStampOutOfOrder>(reason, kNames, "unknown");
}

const char* to_string(GateStatus status) {
  static constexpr std::array kNames{"ok", "clamped", "no_command", "stale_on_ground",
                                     "stale_in_air"};
  return enum_name<GateStatus::kStaleInAir>(status, kNames, "unknown");
}

uint64_t CommandGateStats::rejected_total() const {
  uint64_t total = 0;
  for (uint64_t n : rejected) total += n;
  return total;
}

px4::VehicleCommand make_hold_command(uint64_t timestamp_us) {
  px4::VehicleCommand cmd;
  cmd.timestamp_us = timestamp_us;
  cmd.command = px4::kCmdDoSetMode;
  cmd.param1 = px4::kModeFlagCustomModeEnabled;
  cmd.param2 = px4::kCustomMainModeAuto;
  cmd.param3 = px4::kCustomSubModeAutoLoiter;
  return cmd;  // target/source 1/1, from_external = true by default
}

px4::VehicleCommand make_land_command(uint64_t timestamp_us) {
  px4::VehicleCommand cmd;
  cmd.timestamp_us = timestamp_us;
  cmd.command = px4::kCmdNavLand;
  cmd.param5 = std::numeric_limits<float>::quiet_NaN();  // NaN lat/lon/alt: land here
  cmd.param6 = std::numeric_limits<float>::quiet_NaN();
  cmd.param7 = std::numeric_limits<float>::quiet_NaN();
  return cmd;
}

CommandGate::CommandGate(CommandGateConfig config) : config_(config) {
  if (!(config_.stale_timeout_ns > 0) || !(config_.crawl_throttle_max >= 0.0) ||
      !(config_.flight_throttle_max <= 1.0) ||
      !(config_.crawl_throttle_max <= config_.flight_throttle_max) ||
      !(config_.max_body_rate_radps > 0.0) || config_.max_future_ns < 0 ||
      !(config_.hold_retry_interval_ns > 0) || config_.hold_fallback_timeout_ns < 0 ||
      !(config_.land_retry_interval_ns > 0) || config_.reengage_settle_ns < 0 ||
      config_.reengage_min_interval_ns < 0) {
    throw std::invalid_argument("CommandGateConfig: invalid limits");
  }
}

std::optional<RejectReason> CommandGate::submit(const TrackerCommand& command, int64_t now_ns) {
  std::optional<RejectReason> reason;
  if (!std::isfinite(command.throttle) || !command.body_rates_flu_radps.allFinite() ||
      command.stamp_ns <= 0) {
    reason = RejectReason::kNonFinite;
  } else if (command.throttle < 0.0 || command.throttle > 1.0) {
    reason = RejectReason::kThrottleOutOfRange;
  } else if (command.body_rates_flu_radps.cwiseAbs().maxCoeff() > config_.max_body_rate_radps) {
    reason = RejectReason::kRateOutOfRange;
  } else if (command.stamp_ns > now_ns + config_.max_future_ns) {
    reason = RejectReason::kStampInFuture;
  } else if (last_ && command.stamp_ns < last_->stamp_ns) {
    reason = RejectReason::kStampOutOfOrder;
  }
  if (reason) {
    ++stats_.rejected[static_cast<int>(*reason)];
    return reason;
  }
  last_ = command;
  ++stats_.accepted;
  return std::nullopt;
}

void CommandGate::clear_hold() { hold_latched_ = false; }

void CommandGate::latch_hold(int64_t now_ns) {
  if (hold_latched_) return;
  hold_latched_ = true;
  hold_since_ns_ = now_ns;
  land_requested_ = false;
}

GateOutput CommandGate::hold_output(const VehicleCondition& vehicle, int64_t now_ns,
                                    bool fresh) {
  GateOutput out;
  out.status = GateStatus::kStaleInAir;
  out.fault = true;
  // Heartbeat off while the commands are stale; back on once they are fresh, so PX4's ~1 s
  // OFFBOARD warm-up overlaps the re-engage settle time.
  out.stop_offboard_stream = !fresh;
  out.action = GateAction::kNone;
  const bool first = !hold_latched_;
  if (first) {
    hold_latched_ = true;
    hold_since_ns_ = now_ns;
    land_requested_ = false;
  }
  if (!vehicle.px4_offboard) return out;  // PX4 holds / lands / a pilot flies: do not fight
  if (now_ns - hold_since_ns_ < config_.hold_fallback_timeout_ns) {
    if (first || now_ns - last_hold_request_ns_ >= config_.hold_retry_interval_ns) {
      last_hold_request_ns_ = now_ns;
      out.action = GateAction::kRequestHold;
      out.hold_command = make_hold_command(to_us(now_ns));
      ++stats_.hold_requests;
    }
  } else if (!land_requested_ || now_ns - last_land_request_ns_ >= config_.land_retry_interval_ns) {
    land_requested_ = true;
    last_land_request_ns_ = now_ns;
    out.action = GateAction::kRequestLand;
    out.hold_command = make_land_command(to_us(now_ns));
    ++stats_.land_requests;
  }
  return out;
}

GateOutput CommandGate::step(const VehicleCondition& vehicle, int64_t now_ns) {
  const bool fresh = last_ && now_ns - last_->stamp_ns <= config_.stale_timeout_ns;
  if (!fresh) ++stats_.stale_steps;
  if (!fresh) {
    fresh_since_ns_ = -1;
  } else if (fresh_since_ns_ < 0) {
    fresh_since_ns_ = now_ns;
  }

  // In the air the latch is released only with hysteresis (see the file comment).
  bool released = false;
  if (hold_latched_ && vehicle.in_air && fresh && vehicle.px4_armed &&
      now_ns - fresh_since_ns_ >= config_.reengage_settle_ns &&
      (last_release_ns_ < 0 || now_ns - last_release_ns_ >= config_.reengage_min_interval_ns)) {
    hold_latched_ = false;
    released = true;
  }
  if (vehicle.in_air && (!fresh || hold_latched_)) return hold_output(vehicle, now_ns, fresh);
  if (!vehicle.in_air && hold_latched_ && fresh) {
    hold_latched_ = false;
    released = true;
  }
  if (released) {
    last_release_ns_ = now_ns;
    ++stats_.releases;
  }

  GateOutput out;
  out.action = GateAction::kSendRates;
  out.released = released;
  out.rates.timestamp_us = to_us(now_ns);
  out.fault = hold_latched_;
  if (!fresh) {
    // On the ground: zero throttle, zero rates (the default setpoint).
    out.status = last_ ? GateStatus::kStaleOnGround : GateStatus::kNoCommand;
    return out;
  }

  const double limit = vehicle.mode == LocomotionMode::kCrawl ? config_.crawl_throttle_max
                                                               : config_.flight_throttle_max;
  double throttle = last_->throttle;
  out.status = GateStatus::kOk;
  if (throttle > limit) {
    throttle = limit;
    out.status = GateStatus::kClamped;
    ++stats_.clamped;
  }
  const Eigen::Vector3d rates_frd = px4::flu_to_frd(last_->body_rates_flu_radps);
  out.rates.roll = static_cast<float>(rates_frd.x());
  out.rates.pitch = static_cast<float>(rates_frd.y());
  out.rates.yaw = static_cast<float>(rates_frd.z());
  out.rates.thrust_body = {0.0f, 0.0f, static_cast<float>(-throttle)};
  return out;
}

}  // namespace hyfcq::actuator_bridge
