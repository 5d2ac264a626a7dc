#include "hyfcq/common/msg_conversions.hpp"

#include <cmath>
#include <stdexcept>

namespace hyfcq {

namespace {
namespace im = hyfcq_msgs::msg;
constexpr bool same(MissionState s, uint8_t code) { return static_cast<uint8_t>(s) == code; }
// MissionState and the IDL's MISSION_STATE_* constants are one list.
static_assert(same(MissionState::kIdle, im::MISSION_STATE_IDLE));
static_assert(same(MissionState::kPlanning, im::MISSION_STATE_PLANNING));
static_assert(same(MissionState::kCrawlTracking, im::MISSION_STATE_CRAWL_TRACKING));
static_assert(same(MissionState::kFlyTracking, im::MISSION_STATE_FLY_TRACKING));
static_assert(same(MissionState::kStopForTakeoff, im::MISSION_STATE_STOP_FOR_TAKEOFF));
static_assert(same(MissionState::kCrawlToFly, im::MISSION_STATE_CRAWL_TO_FLY));
static_assert(same(MissionState::kTakeoff, im::MISSION_STATE_TAKEOFF));
static_assert(same(MissionState::kHover, im::MISSION_STATE_HOVER));
static_assert(same(MissionState::kLand, im::MISSION_STATE_LAND));
static_assert(same(MissionState::kFlyToCrawl, im::MISSION_STATE_FLY_TO_CRAWL));
static_assert(same(MissionState::kReplan, im::MISSION_STATE_REPLAN));
static_assert(same(MissionState::kGoalReached, im::MISSION_STATE_GOAL_REACHED));
static_assert(same(MissionState::kHold, im::MISSION_STATE_HOLD));
static_assert(same(MissionState::kStopForLanding, im::MISSION_STATE_STOP_FOR_LANDING));
static_assert(same(MissionState::kTurnAround, im::MISSION_STATE_TURN_AROUND));
static_assert(same(MissionState::kFlyToLandingSpot, im::MISSION_STATE_FLY_TO_LANDING_SPOT));
static_assert(same(MissionState::kGoalFailed, im::MISSION_STATE_GOAL_FAILED));
static_assert(kMissionStateCount == im::MISSION_STATE_GOAL_FAILED + 1);
}  // namespace

std::optional<MissionState> mission_state_of(const hyfcq_msgs::msg::MissionStatus& msg) {
  return mission_state_from_code(msg.state());
}

void set_mission_state(hyfcq_msgs::msg::MissionStatus& msg, MissionState state) {
  msg.state(static_cast<uint8_t>(state));
  msg.state_name(to_string(state));
}

HybridTrajectory trajectory_from_msg(const hyfcq_msgs::msg::Trajectory& msg) {
  if (msg.degree() != UniformBspline::kDegree) {
    throw std::invalid_argument("trajectory degree " + std::to_string(msg.degree()) + " is not 3");
  }
  if (msg.control_points_m().size() < 4) {
    throw std::invalid_argument("trajectory has " + std::to_string(msg.control_points_m().size()) +
                                " control points (needs >= 4)");
  }
  if (!(msg.knot_span_s() > 0.0) || !std::isfinite(msg.knot_span_s())) {
    throw std::invalid_argument("trajectory knot span must be finite and > 0");
  }
  if (!std::isfinite(msg.z_threshold_m())) throw std::invalid_argument("z_threshold is not finite");
  std::vector<Eigen::Vector3d> points;
  points.reserve(msg.control_points_m().size());
  for (const auto& p : msg.control_points_m()) {
    if (!is_finite(p)) throw std::invalid_argument("trajectory has a non-finite control point");
    points.push_back(to_eigen(p));
  }
  HybridTrajectory t;
  t.start_time_ns = msg.start_time_ns();
  t.spline = UniformBspline(std::move(points), msg.knot_span_s());
  t.z_threshold_m = msg.z_threshold_m();
  const size_t segments = static_cast<size_t>(t.spline.segment_count());
  if (msg.segment_modes().empty()) {
    t.classify_segments();
  } else if (msg.segment_modes().size() != segments) {
    throw std::invalid_argument("trajectory has " + std::to_string(msg.segment_modes().size()) +
                                " segment modes for " + std::to_string(segments) + " segments");
  } else {
    for (uint8_t m : msg.segment_modes()) {
      if (m != hyfcq_msgs::msg::SEGMENT_MODE_GROUND && m != hyfcq_msgs::msg::SEGMENT_MODE_AIR) {
        throw std::invalid_argument("trajectory segment mode " + std::to_string(m) + " is not 0/1");
      }
      t.segment_modes.push_back(m == hyfcq_msgs::msg::SEGMENT_MODE_AIR ? SegmentMode::kAir
                                                                       : SegmentMode::kGround);
    }
  }
  return t;
}

hyfcq_msgs::msg::Trajectory trajectory_to_msg(const HybridTrajectory& t) {
  hyfcq_msgs::msg::Trajectory msg;
  msg.start_time_ns(t.start_time_ns);
  msg.knot_span_s(t.spline.knot_span_s());
  msg.degree(UniformBspline::kDegree);
  for (const auto& p : t.spline.control_points()) msg.control_points_m().push_back(to_msg(p));
  for (SegmentMode m : t.segment_modes) {
    msg.segment_modes().push_back(m == SegmentMode::kAir ? hyfcq_msgs::msg::SEGMENT_MODE_AIR
                                                         : hyfcq_msgs::msg::SEGMENT_MODE_GROUND);
  }
  msg.z_threshold_m(t.z_threshold_m);
  return msg;
}

}  // namespace hyfcq
