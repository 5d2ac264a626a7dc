#include "hyfcq/aerial_tracker/latency_compensation.hpp"

#include <algorithm>
#include <cmath>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/units.hpp"

namespace hyfcq::aerial_tracker {

namespace {


/// q ⊗ exp(½ ω dt) for a body rate ω.
Eigen::Quaterniond rotate_body(const Eigen::Quaterniond& q, const Eigen::Vector3d& rates_radps,
                               double dt_s) {
  const Eigen::Vector3d phi = rates_radps * dt_s;
  const double angle = phi.norm();
  if (angle < 1e-12) return q;
  return (q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle))).normalized();
}

}  // namespace

void StatePredictor::record_command(int64_t stamp_ns, const Eigen::Vector3d& body_rates_radps,
                                    double collective_acc_mps2) {
  if (!body_rates_radps.allFinite() || !std::isfinite(collective_acc_mps2)) return;
  if (!history_.empty() && stamp_ns < history_.back().stamp_ns) return;
  history_.push_back({stamp_ns, body_rates_radps, collective_acc_mps2});
  const int64_t keep_ns = static_cast<int64_t>(config_.history_s * kNsPerS);
  while (history_.size() > 1 && history_.front().stamp_ns < stamp_ns - keep_ns) {
    history_.pop_front();
  }
}

void StatePredictor::step(State& s, const Eigen::Vector3d& rates_radps, double collective_acc_mps2,
                          bool thrust_known, double dt_s) const {
  if (dt_s <= 0.0) return;
  // Midpoint attitude for the thrust direction over the step.
  const Eigen::Quaterniond q_mid = rotate_body(s.orientation, rates_radps, 0.5 * dt_s);
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  if (thrust_known) {
    a = q_mid * Eigen::Vector3d::UnitZ() * collective_acc_mps2 -
        config_.gravity_mps2 * Eigen::Vector3d::UnitZ();
  }
  s.position_m += s.velocity_mps * dt_s + 0.5 * a * dt_s * dt_s;
  s.velocity_mps += a * dt_s;
  s.orientation = rotate_body(s.orientation, rates_radps, dt_s);
}

State StatePredictor::predict(const State& measured, const Eigen::Vector3d& measured_rate_radps,
                              int64_t stamp_ns, int64_t now_ns) const {
  State s = measured;
  if (now_ns <= stamp_ns) return s;
  const int64_t horizon_ns =
      std::min<int64_t>(now_ns - stamp_ns, static_cast<int64_t>(config_.max_horizon_s * kNsPerS));
  const int64_t end_ns = stamp_ns + horizon_ns;
  int64_t t = stamp_ns;
  // The command in effect at the stamp: the last one recorded at or before it.
  auto it = std::upper_bound(history_.begin(), history_.end(), stamp_ns,
                             [](int64_t v, const Record& r) { return v < r.stamp_ns; });
  Eigen::Vector3d rates = measured_rate_radps.allFinite() ? measured_rate_radps
                                                          : Eigen::Vector3d::Zero();
  double c = 0.0;
  bool thrust_known = false;
  if (it != history_.begin()) {
    const Record& r = *std::prev(it);
    rates = r.rates_radps;
    c = r.collective_acc_mps2;
    thrust_known = true;
  }
  for (; it != history_.end() && it->stamp_ns < end_ns; ++it) {
    step(s, rates, c, thrust_known, static_cast<double>(it->stamp_ns - t) / kNsPerS);
    t = it->stamp_ns;
    rates = it->rates_radps;
    c = it->collective_acc_mps2;
    thrust_known = true;
  }
  step(s, rates, c, thrust_known, static_cast<double>(end_ns - t) / kNsPerS);
  return s;
}

Setpoint extrapolate_setpoint(const Setpoint& sp, int64_t stamp_ns, int64_t now_ns, double max_s) {
  Setpoint out = sp;
  const double dt = std::clamp(static_cast<double>(now_ns - stamp_ns) / kNsPerS, 0.0, max_s);
  if (dt <= 0.0) return out;
  out.position_m = sp.position_m + sp.velocity_mps * dt + 0.5 * sp.acceleration_mps2 * dt * dt +
                   sp.jerk_mps3 * dt * dt * dt / 6.0;
  out.velocity_mps = sp.velocity_mps + sp.acceleration_mps2 * dt + 0.5 * sp.jerk_mps3 * dt * dt;
  out.acceleration_mps2 = sp.acceleration_mps2 + sp.jerk_mps3 * dt;
  out.yaw_rad = wrap_angle(sp.yaw_rad + sp.yaw_rate_radps * dt);
  return out;
}

}  // namespace hyfcq::aerial_tracker
