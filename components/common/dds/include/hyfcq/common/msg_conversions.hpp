#pragma once
/// @file Conversions between IDL messages and the pure libraries' Eigen types. This is the
/// only shared place where DDS message types meet algorithm types; pure libraries never
/// include it.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>

#include "hyfcq/common/bspline.hpp"
#include "hyfcq/common/mission_state.hpp"
#include "hyfcq_msgs/common.h"
#include "hyfcq_msgs/mission.h"
#include "hyfcq_msgs/planning.h"

namespace hyfcq {

inline Eigen::Vector3d to_eigen(const hyfcq_msgs::msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Quaterniond to_eigen(const hyfcq_msgs::msg::Quaternion& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}
inline hyfcq_msgs::msg::Vector3 to_msg(const Eigen::Vector3d& v) {
  hyfcq_msgs::msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
inline hyfcq_msgs::msg::Quaternion to_msg(const Eigen::Quaterniond& q) {
  hyfcq_msgs::msg::Quaternion m;
  m.w(q.w());
  m.x(q.x());
  m.y(q.y());
  m.z(q.z());
  return m;
}
/// A message header: the time the data refers to [ns], the publisher's sequence number and
/// the frame ("world", "body"; empty where the message has none).
inline hyfcq_msgs::msg::Header make_header(int64_t stamp_ns, uint32_t seq,
                                           const std::string& frame_id = {}) {
  hyfcq_msgs::msg::Header h;
  h.stamp_ns(stamp_ns);
  h.seq(seq);
  h.frame_id(frame_id);
  return h;
}
inline bool is_finite(const hyfcq_msgs::msg::Vector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}
inline bool is_finite(const hyfcq_msgs::msg::Quaternion& q) {
  return std::isfinite(q.w()) && std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z());
}

/// Message -> trajectory. @throws std::invalid_argument with the reason (fewer than 4
/// control points, non-finite values, bad knot span, degree != 3, mode count mismatch).
HybridTrajectory trajectory_from_msg(const hyfcq_msgs::msg::Trajectory& msg);

/// Trajectory -> message (ids, goal and timings are the caller's).
hyfcq_msgs::msg::Trajectory trajectory_to_msg(const HybridTrajectory& trajectory);

/// The mission state of a MissionStatus (its code), or nullopt if the code is no state.
std::optional<MissionState> mission_state_of(const hyfcq_msgs::msg::MissionStatus& msg);

/// Writes a state into a MissionStatus: the code and its name.
void set_mission_state(hyfcq_msgs::msg::MissionStatus& msg, MissionState state);

}  // namespace hyfcq
