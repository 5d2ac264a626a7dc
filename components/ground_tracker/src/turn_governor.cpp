#include "hyfcq/ground_tracker/turn_governor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/config_checks.hpp"

namespace hyfcq::ground_tracker {
namespace {

constexpr double kNsPerS = 1e9;
/// Longest interval a measurement or command step is integrated over [s] (a longer gap is
/// taken as this much; the lag model and filters must not jump after an outage).
constexpr double kMaxStepS = 0.1;
/// Shortest interval the reference yaw rate is differenced over [s] (single setpoint steps
/// are too short for a stable difference).
constexpr double kYawRateBaseS = 0.05;


/// 1 - exp(-dt / tau), 1 for tau = 0.
double blend(double dt_s, double tau_s) {
  return tau_s > 0.0 ? 1.0 - std::exp(-dt_s / tau_s) : 1.0;
}

}  // namespace

// ------------------------------------------------------------------ TurnCapabilityEstimator

std::string TurnCapabilityConfig::validate() const {
  if (!is_positive_finite(min_radps)) return "min_radps must be finite and > 0";
  if (!(std::isfinite(max_radps) && max_radps >= min_radps)) return "need min_radps <= max_radps";
  if (!(std::isfinite(prior_radps) && prior_radps >= min_radps && prior_radps <= max_radps)) {
    return "prior_radps must be in [min_radps, max_radps]";
  }
  if (!is_positive_finite(command_limit_radps)) return "command_limit_radps must be finite and > 0";
  if (!(std::isfinite(saturated_fraction) && saturated_fraction > 0.0 && saturated_fraction <= 1.0)) {
    return "saturated_fraction must be in (0, 1]";
  }
  if (!is_non_negative_finite(min_speed_mps)) return "min_speed_mps must be finite and >= 0";
  if (!is_non_negative_finite(command_time_constant_s)) return "command_time_constant_s must be finite and >= 0";
  if (!is_non_negative_finite(shortfall_radps)) return "shortfall_radps must be finite and >= 0";
  if (!(std::isfinite(shortfall_fraction) && shortfall_fraction >= 0.0 && shortfall_fraction < 1.0)) {
    return "shortfall_fraction must be in [0, 1)";
  }
  if (!is_non_negative_finite(saturation_window_s)) return "saturation_window_s must be finite and >= 0";
  if (!is_non_negative_finite(filter_time_constant_s)) return "filter_time_constant_s must be finite and >= 0";
  if (!is_non_negative_finite(measurement_time_constant_s)) {
    return "measurement_time_constant_s must be finite and >= 0";
  }
  return {};
}

TurnCapabilityEstimator::TurnCapabilityEstimator(const TurnCapabilityConfig& config)
    : config_(config) {
  require_valid(config_, "TurnCapabilityConfig");
  reset();
}

void TurnCapabilityEstimator::reset() {
  capability_radps_.fill(config_.prior_radps);
  command_radps_ = 0.0;
  model_radps_ = 0.0;
  measured_radps_ = 0.0;
  have_command_ = false;
  have_measurement_ = false;
  shortfall_s_ = 0.0;
}

void TurnCapabilityEstimator::record_command(int64_t now_ns, double yaw_rate_cmd_radps) {
  if (!std::isfinite(yaw_rate_cmd_radps)) yaw_rate_cmd_radps = 0.0;
  if (have_command_ && now_ns > last_command_ns_) {
    const double dt_s =
        std::min(static_cast<double>(now_ns - last_command_ns_) / kNsPerS, kMaxStepS);
    // The previous command was held over the interval.
    model_radps_ += blend(dt_s, config_.command_time_constant_s) * (command_radps_ - model_radps_);
  }
  if (!have_command_ || now_ns >= last_command_ns_) {
    last_command_ns_ = now_ns;
    command_radps_ = yaw_rate_cmd_radps;
    have_command_ = true;
  }
}

void TurnCapabilityEstimator::add_measurement(int64_t stamp_ns, double yaw_rate_radps,
                                              double forward_speed_mps) {
  if (!std::isfinite(yaw_rate_radps) || !std::isfinite(forward_speed_mps)) {
    ++refused_count_;
    return;
  }
  if (have_measurement_ && stamp_ns <= last_stamp_ns_) return;
  const double dt_s =
      have_measurement_ ? std::min(static_cast<double>(stamp_ns - last_stamp_ns_) / kNsPerS, kMaxStepS)
                        : 0.0;
  const bool first = !have_measurement_;
  have_measurement_ = true;
  last_stamp_ns_ = stamp_ns;
  measured_radps_ = first ? yaw_rate_radps
                          : measured_radps_ + blend(dt_s, config_.measurement_time_constant_s) *
                                                  (yaw_rate_radps - measured_radps_);
  if (std::abs(forward_speed_mps) < config_.min_speed_mps || !have_command_) {
    shortfall_s_ = 0.0;  // below: the no-pivot limit, not the tracks, bounds the turn
    return;
  }
  const double measured_abs = std::abs(measured_radps_);
  // Shown: the robot turned this fast in this direction.
  double& shown = capability_radps_[measured_radps_ >= 0.0 ? 0 : 1];
  if (measured_abs > shown) shown = std::min(measured_abs, config_.max_radps);

  const double model_abs = std::abs(model_radps_);
  const bool same_sign = model_radps_ * measured_radps_ > 0.0;
  const double shortfall_limit =
      std::max(config_.shortfall_radps, config_.shortfall_fraction * model_abs);
  const bool at_limit = model_abs >= config_.saturated_fraction * config_.command_limit_radps;
  if (at_limit && same_sign && model_abs - measured_abs > shortfall_limit) {
    shortfall_s_ += dt_s;
  } else {
    shortfall_s_ = 0.0;
  }
  if (shortfall_s_ < config_.saturation_window_s || !(dt_s > 0.0)) return;
  ++saturated_count_;
  double& cap = capability_radps_[model_radps_ >= 0.0 ? 0 : 1];
  cap += blend(dt_s, config_.filter_time_constant_s) * (measured_abs - cap);
  cap = std::clamp(cap, config_.min_radps, config_.max_radps);
}

double TurnCapabilityEstimator::capability_radps(double yaw_rate_sign) const {
  return capability_radps_[yaw_rate_sign >= 0.0 ? 0 : 1];
}

// ------------------------------------------------------------------ ReferenceRetimer

std::string RetimerConfig::validate() const {
  if (!(std::isfinite(turn_margin) && turn_margin > 0.0 && turn_margin <= 1.0)) {
    return "turn_margin must be in (0, 1]";
  }
  if (!(std::isfinite(speed_margin) && speed_margin > 0.0 && speed_margin <= 1.0)) {
    return "speed_margin must be in (0, 1]";
  }
  if (!(std::isfinite(max_rate) && max_rate >= 1.0)) return "max_rate must be finite and >= 1";
  if (!(std::isfinite(min_rate) && min_rate > 0.0 && min_rate <= 1.0)) {
    return "min_rate must be in (0, 1]";
  }
  if (!is_positive_finite(catch_up_time_s)) return "catch_up_time_s must be finite and > 0";
  if (!is_non_negative_finite(preview_s)) return "preview_s must be finite and >= 0";
  if (!is_positive_finite(history_s)) return "history_s must be finite and > 0";
  if (!is_positive_finite(max_gap_s)) return "max_gap_s must be finite and > 0";
  if (!is_non_negative_finite(jump_m)) return "jump_m must be finite and >= 0";
  if (!is_non_negative_finite(max_lag_s)) return "max_lag_s must be finite and >= 0";
  if (!is_non_negative_finite(snap_lag_s)) return "snap_lag_s must be finite and >= 0";
  if (!is_non_negative_finite(rest_speed_mps)) return "rest_speed_mps must be finite and >= 0";
  if (!is_non_negative_finite(follow_gain)) return "follow_gain must be finite and >= 0";
  if (!is_non_negative_finite(follow_lead_m)) return "follow_lead_m must be finite and >= 0";
  return {};
}

ReferenceRetimer::ReferenceRetimer(const RetimerConfig& config) : config_(config) {
  require_valid(config_, "RetimerConfig");
}

void ReferenceRetimer::reset() {
  history_.clear();
  tau_ns_ = 0.0;
  rate_ = 1.0;
  reference_yaw_rate_radps_ = 0.0;
  speed_limit_mps_ = std::numeric_limits<double>::infinity();
  have_now_ = false;
}

void ReferenceRetimer::add_setpoint(int64_t stamp_ns, const Setpoint& setpoint) {
  if (!setpoint.position_m.allFinite() || !setpoint.velocity_mps.allFinite() ||
      !std::isfinite(setpoint.yaw_rad)) {
    reset();
    return;
  }
  if (!history_.empty()) {
    const Stamped& last = history_.back();
    if (stamp_ns == last.stamp_ns) return;
    const double dt_s = static_cast<double>(stamp_ns - last.stamp_ns) / kNsPerS;
    const double step_m = (setpoint.position_m - last.setpoint.position_m).head<2>().norm();
    const double speed_mps = std::max(setpoint.velocity_mps.head<2>().norm(),
                                      last.setpoint.velocity_mps.head<2>().norm());
    const bool restart = dt_s < 0.0 || dt_s > config_.max_gap_s ||
                         step_m > speed_mps * dt_s + config_.jump_m;
    if (restart) {
      history_.clear();
    }
  }
  history_.push_back({stamp_ns, setpoint});
  if (history_.size() == 1) tau_ns_ = static_cast<double>(stamp_ns);
  // Forget what lies well behind τ and what is older than the history allows.
  const double keep_from_ns = std::min(tau_ns_ - 2.0 * kYawRateBaseS * kNsPerS,
                                       static_cast<double>(stamp_ns));
  while (history_.size() > 2 && static_cast<double>(history_[1].stamp_ns) < keep_from_ns) {
    history_.pop_front();
  }
  const double oldest_ns = static_cast<double>(stamp_ns) - config_.history_s * kNsPerS;
  while (history_.size() > 1 && static_cast<double>(history_.front().stamp_ns) < oldest_ns) {
    history_.pop_front();
  }
  tau_ns_ = std::max(tau_ns_, static_cast<double>(history_.front().stamp_ns));
}

void ReferenceRetimer::scan_ahead(double tau_ns, double left_capability_radps,
                                  double right_capability_radps) {
  // Signed yaw rate of the largest magnitude between τ and τ + preview, and the lowest
  // turn_margin ω_cap / κ there (differences over at least kYawRateBaseS, moving setpoints
  // only).
  const double end_ns = std::min(tau_ns + config_.preview_s * kNsPerS,
                                 static_cast<double>(history_.back().stamp_ns));
  // Start one difference base behind τ, so that a τ at the newest setpoint still sees the
  // reference's current yaw rate.
  const double start_ns = tau_ns - kYawRateBaseS * kNsPerS;
  size_t i = 0;
  while (i + 1 < history_.size() && static_cast<double>(history_[i + 1].stamp_ns) <= start_ns) ++i;
  double best = 0.0;
  double speed_limit = std::numeric_limits<double>::infinity();
  while (i + 1 < history_.size()) {
    size_t j = i + 1;
    while (j + 1 < history_.size() &&
           history_[j].stamp_ns - history_[i].stamp_ns < static_cast<int64_t>(kYawRateBaseS * kNsPerS)) {
      ++j;
    }
    const Stamped& a = history_[i];
    const Stamped& b = history_[j];
    const double dt_s = static_cast<double>(b.stamp_ns - a.stamp_ns) / kNsPerS;
    if (dt_s > 0.0 && a.setpoint.velocity_mps.head<2>().norm() > config_.rest_speed_mps &&
        b.setpoint.velocity_mps.head<2>().norm() > config_.rest_speed_mps) {
      const double turn_rad = angle_diff(b.setpoint.yaw_rad, a.setpoint.yaw_rad);
      const double rate = turn_rad / dt_s;
      if (std::abs(rate) > std::abs(best)) best = rate;
      const double step_m = (b.setpoint.position_m - a.setpoint.position_m).head<2>().norm();
      const double cap = turn_rad >= 0.0 ? left_capability_radps : right_capability_radps;
      if (std::abs(turn_rad) > 1e-9 && step_m > 0.0 && std::isfinite(cap)) {
        speed_limit = std::min(speed_limit, config_.turn_margin * cap * step_m / std::abs(turn_rad));
      }
    }
    if (static_cast<double>(a.stamp_ns) >= end_ns) break;
    i = j;
  }
  reference_yaw_rate_radps_ = best;
  speed_limit_mps_ = speed_limit;
}

double ReferenceRetimer::advance(int64_t now_ns, double left_capability_radps,
                                 double right_capability_radps, double max_speed_mps,
                                 const Eigen::Vector2d& robot_position_m,
                                 const Eigen::Vector2d& robot_velocity_mps) {
  const double dt_s =
      have_now_ && now_ns > last_now_ns_
          ? std::min(static_cast<double>(now_ns - last_now_ns_) / kNsPerS, kMaxStepS)
          : 0.0;
  have_now_ = true;
  last_now_ns_ = now_ns;
  rate_ = 1.0;
  reference_yaw_rate_radps_ = 0.0;
  speed_limit_mps_ = std::numeric_limits<double>::infinity();
  if (history_.empty()) return rate_;
  const double latest_ns = static_cast<double>(history_.back().stamp_ns);

  // Limits of ρ from the reference at τ.
  double limit = std::numeric_limits<double>::infinity();
  scan_ahead(tau_ns_, left_capability_radps, right_capability_radps);
  const double yaw_rate_abs = std::abs(reference_yaw_rate_radps_);
  if (yaw_rate_abs > 1e-6) {
    const double cap =
        reference_yaw_rate_radps_ >= 0.0 ? left_capability_radps : right_capability_radps;
    if (std::isfinite(cap) && cap > 0.0) limit = config_.turn_margin * cap / yaw_rate_abs;
  }
  const Setpoint at_tau = interpolate(tau_ns_);
  const double speed_mps = at_tau.velocity_mps.head<2>().norm();
  if (speed_mps > config_.rest_speed_mps && std::isfinite(max_speed_mps) && max_speed_mps > 0.0) {
    limit = std::min(limit, config_.speed_margin * max_speed_mps / speed_mps);
  }

  const double lag_s = (latest_ns - tau_ns_) / kNsPerS;
  if (limit >= 1.0 && lag_s <= config_.snap_lag_s) {
    tau_ns_ = latest_ns;  // not limited and (nearly) on time: the setpoint as it comes
    return rate_;
  }
  const double catch_up = std::min(1.0 + lag_s / config_.catch_up_time_s, config_.max_rate);
  rate_ = std::min(catch_up, limit);
  if (speed_mps > config_.rest_speed_mps) rate_ = std::max(rate_, config_.min_rate);
  if (config_.follow_gain > 0.0 && speed_mps > config_.rest_speed_mps &&
      robot_position_m.allFinite() && robot_velocity_mps.allFinite()) {
    const Eigen::Vector2d tangent = at_tau.velocity_mps.head<2>() / speed_mps;
    const double along_m = (robot_position_m - at_tau.position_m.head<2>()).dot(tangent);
    const double follow = (std::max(0.0, robot_velocity_mps.dot(tangent)) +
                           config_.follow_gain * (along_m + config_.follow_lead_m)) /
                          speed_mps;
    rate_ = std::min(rate_, std::max(0.0, follow));  // a robot that cannot follow is waited for
  }
  tau_ns_ = std::clamp(tau_ns_ + rate_ * dt_s * kNsPerS, latest_ns - config_.max_lag_s * kNsPerS,
                       latest_ns);
  if (!lagging()) rate_ = 1.0;
  return rate_;
}

bool ReferenceRetimer::lagging() const {
  return !history_.empty() && tau_ns_ < static_cast<double>(history_.back().stamp_ns);
}

Setpoint ReferenceRetimer::interpolate(double tau_ns) const {
  if (history_.empty()) return Setpoint{};
  if (tau_ns >= static_cast<double>(history_.back().stamp_ns)) return history_.back().setpoint;
  if (tau_ns <= static_cast<double>(history_.front().stamp_ns)) return history_.front().setpoint;
  // First sample after τ.
  const auto after = std::upper_bound(
      history_.begin(), history_.end(), tau_ns,
      [](double t, const Stamped& s) { return t < static_cast<double>(s.stamp_ns); });
  const Stamped& b = *after;
  const Stamped& a = *(after - 1);
  const double w = (tau_ns - static_cast<double>(a.stamp_ns)) /
                   static_cast<double>(b.stamp_ns - a.stamp_ns);
  Setpoint out;
  out.position_m = a.setpoint.position_m + w * (b.setpoint.position_m - a.setpoint.position_m);
  out.velocity_mps = a.setpoint.velocity_mps + w * (b.setpoint.velocity_mps - a.setpoint.velocity_mps);
  out.yaw_rad = wrap_angle(a.setpoint.yaw_rad + w * angle_diff(b.setpoint.yaw_rad, a.setpoint.yaw_rad));
  return out;
}

Setpoint ReferenceRetimer::setpoint() const {
  return lagging() ? interpolate(tau_ns_) : (history_.empty() ? Setpoint{} : history_.back().setpoint);
}

int64_t ReferenceRetimer::virtual_stamp_ns() const {
  if (history_.empty()) return 0;
  return lagging() ? static_cast<int64_t>(std::floor(tau_ns_)) : history_.back().stamp_ns;
}

double ReferenceRetimer::lag_s() const {
  return history_.empty() ? 0.0 : (static_cast<double>(history_.back().stamp_ns) - tau_ns_) / kNsPerS;
}

}  // namespace hyfcq::ground_tracker
