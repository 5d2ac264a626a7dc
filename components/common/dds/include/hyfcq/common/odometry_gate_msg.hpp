#pragma once
/// @file Glue between hyfcq_msgs::msg::Odometry and the pure OdometryGate (components only).
#include <cstdint>
#include <string>
#include <vector>

#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/common/odometry_gate.hpp"
#include "hyfcq/runtime/params.hpp"
#include "hyfcq_msgs/state.h"

namespace hyfcq {

/// The gate's view of an Odometry message.
inline OdometrySample to_sample(const hyfcq_msgs::msg::Odometry& m) {
  OdometrySample s;
  s.stamp_ns = m.header().stamp_ns();
  s.position_m = to_eigen(m.position_m());
  s.orientation_wxyz = {m.orientation().w(), m.orientation().x(), m.orientation().y(),
                        m.orientation().z()};
  s.velocity_mps = to_eigen(m.velocity_mps());
  s.angular_velocity_radps = to_eigen(m.angular_velocity_radps());
  s.reset_counter = m.reset_counter();
  return s;
}

/// Appends one ComponentStatus counter per rejection reason of the plausibility checks
/// (odometry_rejected_from_the_future, _duplicate, _out_of_order, _too_fast, _jump) and
/// odometry_reanchored. Non-finite and non-unit-quaternion rejections are the component's own
/// rejected_non_finite counter.
inline void append_gate_counters(const OdometryGate& gate, std::vector<std::string>& names,
                                 std::vector<uint64_t>& values) {
  for (OdometryVerdict v : {OdometryVerdict::kFromTheFuture, OdometryVerdict::kDuplicate,
                            OdometryVerdict::kOutOfOrder, OdometryVerdict::kTooFast,
                            OdometryVerdict::kJump}) {
    names.push_back(std::string("odometry_rejected_") + to_string(v));
    values.push_back(gate.count(v));
  }
  names.emplace_back("odometry_reanchored");
  values.push_back(gate.count(OdometryVerdict::kAcceptedReanchored));
}

/// Declares the gate's parameters (odometry_gate_*) on a component; `max_future_s` is the
/// component's own limit for stamps ahead of now.
inline OdometryGateConfig declare_odometry_gate(runtime::Parameters& p, double max_future_s) {
  OdometryGateConfig c;
  c.max_future_s = max_future_s;
  p.bind("odometry_gate_max_speed_mps", c.max_speed_mps, {0.1, 100.0}, "m/s",
         "odometry speed bound; also bounds position steps");
  p.bind("odometry_gate_jump_margin_m", c.jump_margin_m, {0.0, 100.0}, "m",
         "position step allowed beyond max speed x dt");
  p.bind("odometry_gate_quaternion_tolerance", c.quaternion_norm_tolerance, {1e-6, 0.5}, "-",
         "allowed | |q| - 1 | of the odometry orientation");
  p.bind("odometry_gate_reanchor_after", c.reanchor_after, {1, 1000}, "-",
         "consecutive mutually consistent jumps that re-anchor the gate (a relocated estimate)");
  return c;
}

}  // namespace hyfcq
