// mode_manager: DDS glue around hyfcq::mode_manager::MissionFsm (paper Alg. 2, Sect. V-C).
//
// Inputs:  goal (Goal), trajectory (Trajectory), planner_status (PlannerStatus, liveliness),
//          odometry (Odometry), morph_state (MorphState), map (OccupancyMap)
// Outputs: ground_setpoint / aerial_setpoint (per active tracker), active_tracker, morph_command,
//          plan_request, mission_status
//
// A fixed-rate timer (rate_hz) passes everything that arrived since the previous tick to
// MissionFsm::update() exactly once (latest sample of each kind) and publishes:
//  - the setpoint of the active tracker every tick (`hold` set in the holding states PLANNING,
//    REPLAN, STOP_FOR_TAKEOFF, HOVER, GOAL_REACHED, HOLD); nothing while no tracker is active;
//  - active_tracker on change and at active_tracker_rate_hz;
//  - morph_command when the FSM starts asking for a (new) configuration;
//  - plan_request on the tick the FSM issues one;
//  - mission_status at status_rate_hz, on every transition and on every refusal.
//
// Validation at the boundary (refused inputs are counted in MissionStatus.rejected_inputs and
// their reason is shown on MissionStatus.reason until the FSM's own reason changes: the reason
// always describes the latest event):
//  - odometry that fails hyfcq::OdometryGate: a non-finite field, a non-unit quaternion, a stamp
//    from the future (beyond odom_timeout_s), a speed above odometry_gate_max_speed_mps, or a
//    position jump (corrupted but finite samples). Out-of-order and duplicate stamps (a delayed,
//    reordered stream) are dropped without being counted as refused inputs (they are late, not
//    bad; the log says how many);
//  - goals outside the received map's bounds, passed to the FSM as a refused goal command (the
//    FSM itself refuses non-finite goals, goals outside bounds_min_m/bounds_max_m and goals with
//    an occupied map voxel within goal_clearance_m). The same clearance check of the map serves
//    the FSM for the turn-around loop and for the column below the vehicle before a safe
//    landing (MissionFsm's OccupancyCheck);
//  - trajectories that do not convert (fewer than 4 control points, non-finite values, bad
//    degree/knot span/modes) or whose start time is more than trajectory_start_tolerance_s away
//    from now. A refused trajectory for the pending request is reported to the FSM as a failed
//    planner answer, so the FSM retries and finally holds.
//  - a planner whose planner_status liveliness is lost (another process died): the FSM is told
//    (Inputs::planner_alive) and HOLDs while tracking or planning (hold_on_planner_lost), then
//    re-plans when the planner is alive again (liveliness regained or a planner_status sample).
//    Without hold_on_planner_lost: a plan request still unanswered
//    planner_lost_grace_s after it was sent is reported to the FSM as failed with "planner lost"
//    (→ retries → HOLD, non-recoverable until a new goal). Any planner_status sample marks the
//    planner alive again. The grace exists because Fast DDS reports a writer in the *same*
//    participant (composed system) as not alive 0.5 s after its last DDS write, although the
//    in-process planner is fine; across processes liveliness is asserted automatically.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/fmt/fmt.h>

#include "hyfcq/common/component_params.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/common/odometry_gate_msg.hpp"
#include "hyfcq/common/units.hpp"
#include "hyfcq/map/occupancy_map.hpp"
#include "hyfcq/mode_manager/mission_fsm.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::mode_manager {

namespace rt = hyfcq::runtime;
namespace msg = hyfcq_msgs::msg;
namespace ms = hyfcq::mode_manager;

namespace {

/// ActiveTracker.tracker / MissionStatus.active_tracker code of the FSM's tracker.
uint8_t tracker_code(ms::ActiveTracker tracker) {
  switch (tracker) {
    case ms::ActiveTracker::kGround: return msg::TRACKER_GROUND;
    case ms::ActiveTracker::kAerial: return msg::TRACKER_AERIAL;
    case ms::ActiveTracker::kNone: break;
  }
  return msg::TRACKER_NONE;
}

/// Minimum time between two warnings about the same kind of refused input [s].
constexpr double kRefusalLogPeriodS = 1.0;


/// Reads the FSM's Config from the parameters (same names as the Config fields).
ms::Config declare_config(rt::Parameters& p) {
  ms::Config c;
  const rt::Range positive{1e-6, 1e6};
  const rt::Range non_negative{0.0, 1e6};
  // Trajectory sampling.
  p.bind("lookahead_step_s", c.lookahead_step_s, positive, "s",
         "time from setpoint i to i+1 for the junction test");
  p.bind("min_speed_for_yaw_mps", c.min_speed_for_yaw_mps, non_negative, "m/s",
         "below this setpoint speed the yaw is held");
  p.bind("max_yaw_rate_radps", c.max_yaw_rate_radps, positive, "rad/s",
         "clamp on the setpoint yaw rate");
  // Goal.
  const rt::Range coordinate{-1e4, 1e4};
  c.bounds_min_m = declare_vector3(p, "bounds_min_m", c.bounds_min_m, coordinate, "m",
                                   "accepted goal box, min corner");
  c.bounds_max_m = declare_vector3(p, "bounds_max_m", c.bounds_max_m, coordinate, "m",
                                   "accepted goal box, max corner");
  p.bind("goal_tolerance_m", c.goal_tolerance_m, positive, "m", "x-y distance for GOAL_REACHED");
  p.bind("goal_height_tolerance_m", c.goal_height_tolerance_m, positive, "m",
         "|dz| for GOAL_REACHED");
  // Safety.
  p.bind("odom_timeout_s", c.odom_timeout_s, positive, "s", "odometry older than this -> HOLD");
  p.bind("plan_timeout_s", c.plan_timeout_s, positive, "s", "planner answer deadline per request");
  p.bind("max_plan_retries", c.max_plan_retries, {0, 100}, "",
         "extra plan requests after the first before HOLD");
  p.bind("plan_retry_delay_s", c.plan_retry_delay_s, {0.0, 10.0}, "s",
         "wait after a planner failure before the retry");
  p.bind("max_tracking_error_ground_m", c.max_tracking_error_ground_m, positive, "m",
         "x-y tracking error limit on the ground -> HOLD");
  p.bind("max_tracking_error_air_m", c.max_tracking_error_air_m, positive, "m",
         "3-D tracking error limit in the air -> HOLD");
  p.bind("trajectory_end_grace_s", c.trajectory_end_grace_s, non_negative, "s",
         "after the trajectory end without the goal -> replan");
  p.bind("hold_recover_delay_s", c.hold_recover_delay_s, non_negative, "s",
         "time in a recoverable HOLD before REPLAN");
  p.bind("max_hold_recoveries", c.max_hold_recoveries, {0, 100}, "",
         "automatic HOLD recoveries per goal");
  p.bind(
      "hold_on_planner_lost", c.hold_on_planner_lost,
      "HOLD while planner_status liveliness is lost (tracking/planning), REPLAN when it is back");
  p.bind("planner_probe_period_s", c.planner_probe_period_s, positive, "s",
         "while held for a lost planner, a probe plan request this often (its answer = alive)");
  p.bind("airborne_z_m", c.airborne_z_m, positive, "m",
         "in IDLE (after a restart): morph FLY and z above this = in the air");
  // Transitions.
  p.bind("stop_speed_mps", c.stop_speed_mps, positive, "m/s", "'stopped' for STOP_FOR_TAKEOFF");
  p.bind("stop_timeout_s", c.stop_timeout_s, positive, "s", "STOP_FOR_TAKEOFF deadline");
  p.bind("morph_timeout_s", c.morph_timeout_s, positive, "s", "servo fold/unfold deadline");
  p.bind("morph_command_repeat_s", c.morph_command_repeat_s, {0.05, 10.0}, "s",
         "morph command repeated this often while the mechanism has not started (refused, lost)");
  p.bind("takeoff_height_m", c.takeoff_height_m, positive, "m", "climb above the morph point");
  p.bind("takeoff_speed_mps", c.takeoff_speed_mps, positive, "m/s", "take-off climb rate");
  p.bind("takeoff_tolerance_m", c.takeoff_tolerance_m, positive, "m",
         "take-off reached when z >= target - this");
  p.bind("takeoff_timeout_s", c.takeoff_timeout_s, positive, "s", "TAKEOFF deadline");
  p.bind("takeoff_liftoff_height_m", c.takeoff_liftoff_height_m, positive, "m",
         "until z rose this far the aerial tracker spools up and the climb waits");
  p.bind("takeoff_ref_lead_m", c.takeoff_ref_lead_m, positive, "m",
         "the climb reference leads z by at most this");
  p.bind("hover_duration_s", c.hover_duration_s, non_negative, "s", "HOVER before REPLAN");
  p.bind("land_speed_mps", c.land_speed_mps, positive, "m/s", "descent rate");
  p.bind("land_ref_undershoot_m", c.land_ref_undershoot_m, positive, "m",
         "the descent reference stops this far below z");
  p.bind("touchdown_ref_gap_m", c.touchdown_ref_gap_m, positive, "m",
         "touchdown needs z - z_ref >= this");
  p.bind("touchdown_speed_mps", c.touchdown_speed_mps, positive, "m/s",
         "touchdown needs |v_z| < this");
  p.bind("touchdown_hold_s", c.touchdown_hold_s, non_negative, "s",
         "touchdown conditions held this long");
  p.bind("land_timeout_s", c.land_timeout_s, positive, "s", "LAND deadline");
  // Braking before the descent (issue 13).
  p.bind("land_brake_speed_mps", c.land_brake_speed_mps, {0.01, 5.0}, "m/s",
         "STOP_FOR_LANDING: braked below this horizontal speed");
  p.bind("land_brake_tolerance_m", c.land_brake_tolerance_m, {0.01, 5.0}, "m",
         "STOP_FOR_LANDING: ... within this x-y distance of the junction point");
  p.bind("land_brake_timeout_s", c.land_brake_timeout_s, {0.1, 60.0}, "s",
         "STOP_FOR_LANDING: descend anyway after this");
  p.bind("land_facing_ground_route_m", c.land_facing_ground_route_m, {0.0, 10.0}, "m",
         "STOP_FOR_LANDING also turns to the heading of the trajectory's first ground point this "
         "far away, so the camera sees the route after the touchdown (0 = off: yaw held)");
  p.bind("land_yaw_tolerance_rad", c.land_yaw_tolerance_rad, {0.01, 3.2}, "rad",
         "STOP_FOR_LANDING with land_facing_ground_route_m: descend once facing within this");
  // Turn-around (issue 13).
  p.bind("turn_around_enabled", c.turn_around_enabled,
         "crawl a forward loop when a ground goal is behind the robot within its turning radius");
  p.bind("turn_around_radius_m", c.turn_around_radius_m, {0.05, 5.0}, "m",
         "loop radius (= hybrid_planner min_turning_radius_m)");
  p.bind("turn_around_goal_distance_m", c.turn_around_goal_distance_m, {0.1, 10.0}, "m",
         "after the loop the goal is straight ahead at least this far");
  p.bind("turn_around_trigger_m", c.turn_around_trigger_m, {0.1, 20.0}, "m",
         "a ground goal behind the robot within this is approached with a turn-around first");
  p.bind("turn_around_speed_mps", c.turn_around_speed_mps, {0.01, 2.0}, "m/s", "loop speed");
  p.bind("turn_around_acceleration_mps2", c.turn_around_acceleration_mps2, {0.01, 5.0}, "m/s^2",
         "loop speed ramp");
  p.bind("turn_around_check_spacing_m", c.turn_around_check_spacing_m, {0.01, 1.0}, "m",
         "map checks along the loop this often");
  p.bind("max_turn_arounds", c.max_turn_arounds, {0, 10}, "",
         "turn-arounds per goal before GOAL_FAILED");
  p.bind("touchdown_needs_autopilot_landed", c.touchdown_needs_autopilot_landed,
         "LAND: touchdown also needs autopilot_state.landed while it is fresh");
  p.bind("autopilot_state_timeout_s", c.autopilot_state_timeout_s, {0.1, 60.0}, "s",
         "autopilot_state older than this counts as unknown (does not block the touchdown)");
  p.bind("final_approach_max_m", c.final_approach_max_m, {0.0, 5.0}, "m",
         "planner failed for a ground goal ahead within this: crawl the final arc to it (0 = off)");
  p.bind("max_takeoff_recoveries", c.max_takeoff_recoveries, {0, 10}, "",
         "ground planning failed after its retries: take off in place (column above free) and "
         "plan from the air, at most this often per goal (0 = off)");
  // Air HOLD timeout and safe landing (issue 20).
  p.bind("air_hold_timeout_s", c.air_hold_timeout_s, {1.0, 600.0}, "s",
         "every HOLD in the air ends in a safe landing (in place or back along the flown path)");
  p.bind("landing_column_step_m", c.landing_column_step_m, {0.02, 1.0}, "m",
         "map checks below the vehicle this often");
  p.bind("breadcrumb_spacing_m", c.breadcrumb_spacing_m, {0.05, 5.0}, "m",
         "the flown path is recorded every this");
  p.bind("max_breadcrumbs", c.max_breadcrumbs, {1, 10000}, "",
         "recorded points of the flown path (oldest dropped)");
  p.bind("return_speed_mps", c.return_speed_mps, {0.05, 2.0}, "m/s",
         "flight back to the landing spot");
  p.bind("return_acceleration_mps2", c.return_acceleration_mps2, {0.05, 5.0}, "m/s^2",
         "flight back speed ramp");
  p.bind("return_tolerance_m", c.return_tolerance_m, {0.02, 2.0}, "m",
         "arrived at the landing spot");
  p.bind("return_timeout_margin_s", c.return_timeout_margin_s, {0.0, 600.0}, "s",
         "flight back deadline = its profile duration + this");
  p.bind("max_transition_log", c.max_transition_log, {1, 1e6}, "", "transitions kept in memory");
  const std::string problem = c.validate();
  if (!problem.empty()) {
    throw parameter_error(p, "inconsistent mission parameters: " + problem);
  }
  return c;
}

bool is_hold_state(ms::MissionState s) {
  switch (s) {
    case ms::MissionState::kPlanning:
    case ms::MissionState::kReplan:
    case ms::MissionState::kStopForTakeoff:
    case ms::MissionState::kHover:
    case ms::MissionState::kGoalReached:
    case ms::MissionState::kHold:
    case ms::MissionState::kStopForLanding:
    case ms::MissionState::kGoalFailed:
      return true;
    default:
      return false;
  }
}

bool same_transition(const ms::Transition& a, const ms::Transition& b) {
  return a.stamp_ns == b.stamp_ns && a.from == b.from && a.to == b.to && a.reason == b.reason;
}

std::string format_vector(const Eigen::Vector3d& v) {
  // Compact beyond ordinary magnitudes: 1e308 must not print as a 309-digit number.
  auto num = [](double x) {
    return std::isfinite(x) && std::abs(x) < 1e5 ? fmt::format("{:.2f}", x) : fmt::format("{:.3g}", x);
  };
  return "(" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + ")";
}

}  // namespace

/// The mode manager component (see the file comment).
class ModeManager final : public rt::Component {
 public:
  explicit ModeManager(rt::Node& node)
      : node_(node),
        fsm_(declare_config(node.params())),
        odometry_gate_(declare_odometry_gate(node.params(), fsm_.config().odom_timeout_s)),
        rate_hz_(node.params().declare_double("rate_hz", 50.0, {1.0, 1000.0}, "Hz",
                                              "state machine update rate")),
        status_rate_hz_(node.params().declare_double("status_rate_hz", 5.0, {0.1, 100.0}, "Hz",
                                                     "mission_status publish rate")),
        active_tracker_rate_hz_(node.params().declare_double(
            "active_tracker_rate_hz", 2.0, {0.1, 100.0}, "Hz",
            "active_tracker republish rate (also published on change)")),
        trajectory_start_tolerance_ns_(declare_duration_ns(
            node.params(), "trajectory_start_tolerance_s", 5.0, {0.01, 3600.0},
            "trajectories starting further than this in the past/future are refused")),
        plan_start_delay_ns_(declare_duration_ns(
            node.params(), "plan_start_delay_s", 0.0, {0.0, 10.0},
            "PlanRequest.start_time_ns = request time + this")),
        planner_lost_grace_ns_(declare_duration_ns(
            node.params(), "planner_lost_grace_s", 1.0, {0.0, 60.0},
            "a request unanswered this long while planner_status liveliness is lost fails with "
            "'planner lost'")),
        goal_clearance_m_(node.params().declare_double(
            "goal_clearance_m", 0.25, {0.0, 5.0}, "m",
            "goals with an occupied voxel within this distance (box) are refused; also the "
            "clearance of the turn-around loop and of the column below a safe landing")),
        exit_on_goal_reached_(node.params().declare_bool(
            "exit_on_goal_reached", false,
            "request process shutdown (exit code 0) when the last goal is reached")),
        mission_timeout_ns_(declare_duration_ns(
            node.params(), "mission_timeout_s", 0.0, {0.0, 1e6},
            "request shutdown (exit code 3) this long after start; 0 = never")),
        ground_pub_(node.create_publisher(rt::topics::kGroundSetpoint)),
        aerial_pub_(node.create_publisher(rt::topics::kAerialSetpoint)),
        active_pub_(node.create_publisher(rt::topics::kActiveTracker)),
        morph_pub_(node.create_publisher(rt::topics::kMorphCommand)),
        plan_pub_(node.create_publisher(rt::topics::kPlanRequest)),
        status_pub_(node.create_publisher(rt::topics::kMissionStatus)) {
    fsm_.set_occupancy_check([this](const Eigen::Vector3d& p) { return occupied_near(p); });
    start_ns_ = node.now_ns();
    // Request ids (uint32 on the wire) above any of a previous instance's, so a latched old
    // trajectory never answers a new request: 1000 per second of start time (wraps every
    // 2^20 s = 12 days; 1 on lockstep time).
    fsm_.set_first_request_id(static_cast<uint64_t>(start_ns_ / 1'000'000'000 % (1 << 20)) * 1000 + 1);

    goal_sub_ = node.create_subscription(rt::topics::kGoal,
                                         [this](const msg::Goal& m) { pending_goal_ = m; });
    trajectory_sub_ = node.create_subscription(
        rt::topics::kTrajectory, [this](const msg::Trajectory& m) { on_trajectory(m); });
    rt::SubscriptionOptions planner_options;
    planner_options.on_liveliness_changed = [this](bool alive) { on_planner_liveliness(alive); };
    planner_sub_ = node.create_subscription(
        rt::topics::kPlannerStatus, [this](const msg::PlannerStatus& m) { on_planner_status(m); },
        std::move(planner_options));
    rt::SubscriptionOptions odometry_options;
    odometry_options.on_deadline_missed = [this](uint64_t) { on_odometry_deadline_missed(); };
    odometry_sub_ = node.create_subscription(
        rt::topics::kOdometry, [this](const msg::Odometry& m) { on_odometry(m); },
        std::move(odometry_options));
    morph_sub_ = node.create_subscription(
        rt::topics::kMorphState, [this](const msg::MorphState& m) { on_morph_state(m); });
    // The bridge's "landed" (its airborne detector): LAND's touchdown also needs it.
    autopilot_sub_ = node.create_subscription(
        rt::topics::kAutopilotState,
        [this](const msg::AutopilotState& m) { pending_autopilot_landed_ = m.landed(); });
    map_sub_ = node.create_subscription(rt::topics::kMap, [this](const msg::OccupancyMap& m) {
      pending_map_ = std::make_shared<const msg::OccupancyMap>(m);
    });

    update_timer_ = node.create_timer(rt::seconds_to_ns(1.0 / rate_hz_), [this] { tick(); });
    status_timer_ =
        node.create_timer(rt::seconds_to_ns(1.0 / status_rate_hz_), [this] { publish_status(); });
    active_timer_ = node.create_timer(rt::seconds_to_ns(1.0 / active_tracker_rate_hz_),
                                      [this] { publish_active_tracker(); });
    node.logger().info(
        "mode manager at {} Hz: goal tolerance {} m, odometry timeout {} s, plan timeout {} s x {} "
        "retries, exit_on_goal_reached {}, mission timeout {} s",
        rate_hz_, fsm_.config().goal_tolerance_m, fsm_.config().odom_timeout_s,
        fsm_.config().plan_timeout_s, fsm_.config().max_plan_retries, exit_on_goal_reached_,
        static_cast<double>(mission_timeout_ns_) / kNsPerS);
  }

 private:
  /// Kinds of refused inputs (for rate-limited warnings).
  enum RefusalKind { kRefusedOdometry = 0, kRefusedGoal, kRefusedTrajectory, kRefusedMorph, kKinds };

  // ---- input callbacks (store; the timer passes them to the FSM) ----------------------------

  void on_odometry(const msg::Odometry& m) {
    odometry_deadline_warned_ = false;
    const OdometryVerdict verdict = odometry_gate_.check(to_sample(m), node_.now_ns());
    if (verdict == OdometryVerdict::kOutOfOrder || verdict == OdometryVerdict::kDuplicate) {
      const uint64_t late = odometry_gate_.count(OdometryVerdict::kOutOfOrder) +
                            odometry_gate_.count(OdometryVerdict::kDuplicate);
      if (late == 1 || late % 500 == 0) {
        node_.logger().info("odometry dropped: {} ({} late or duplicate samples so far)",
                            odometry_gate_.last_reason(), late);
      }
      return;
    }
    if (!is_accepted(verdict)) {
      refuse(kRefusedOdometry, "odometry refused: " + odometry_gate_.last_reason());
      return;
    }
    if (verdict == OdometryVerdict::kAcceptedReanchored) {
      node_.logger().warn("odometry gate re-anchored on a relocated estimate");
    }
    const Eigen::Quaterniond q = to_eigen(m.orientation());
    odometry_received_ = true;
    ms::Odometry o;
    o.stamp_ns = m.header().stamp_ns();
    o.position_m = to_eigen(m.position_m());
    o.velocity_mps = to_eigen(m.velocity_mps());
    o.orientation = q.normalized();
    pending_odometry_ = o;
  }

  void on_odometry_deadline_missed() {
    if (odometry_deadline_warned_) return;
    odometry_deadline_warned_ = true;
    node_.logger().warn("odometry deadline missed (no sample for {} ms)",
                        rt::topics::kOdometry.info->qos.deadline_ns / 1'000'000);
  }

  void on_morph_state(const msg::MorphState& m) {
    ms::MorphState s;
    switch (m.state()) {
      case msg::MORPH_STATE_CRAWL:
        s.configuration = ms::MorphConfiguration::kCrawl;
        break;
      case msg::MORPH_STATE_MORPHING:
        s.configuration = ms::MorphConfiguration::kMorphing;
        break;
      case msg::MORPH_STATE_FLY:
        s.configuration = ms::MorphConfiguration::kFly;
        break;
      default:
        refuse(kRefusedMorph, fmt::format("morph state refused: unknown state {}", m.state()));
        return;
    }
    if (!std::isfinite(m.progress())) {
      refuse(kRefusedMorph, "morph state refused: non-finite progress");
      return;
    }
    s.progress = m.progress();
    pending_morph_ = s;
    morph_received_ = true;
  }

  void on_planner_status(const msg::PlannerStatus& m) {
    if (!planner_alive_) {
      planner_alive_ = true;  // a sample proves it (see planner_lost_grace_s)
      node_.logger().info("planner alive (planner_status received)");
    }
    if (m.request_id() == 0) return;  // heartbeat / not an answer
    ms::PlannerReply r;
    r.request_id = m.request_id();
    r.success = m.status() == msg::PLANNER_STATUS_SOLVED;
    r.no_way = m.status() == msg::PLANNER_STATUS_NO_PATH;
    r.reason = m.reason().empty() && !r.success ? fmt::format("status {}", m.status()) : m.reason();
    // A refusal of this request's trajectory (injected below) takes precedence.
    if (!pending_reply_ || pending_reply_->success) pending_reply_ = r;
  }

  void on_planner_liveliness(bool alive) {
    if (alive == planner_alive_) return;
    planner_alive_ = alive;
    if (alive) {
      node_.logger().info("planner alive (planner_status liveliness regained)");
    } else {
      node_.logger().warn(
          "planner_status liveliness lost: plan requests unanswered for {:.2f} s now fail with "
          "'planner lost'",
          static_cast<double>(planner_lost_grace_ns_) / kNsPerS);
    }
  }

  void on_trajectory(const msg::Trajectory& m) {
    const int64_t now = node_.now_ns();
    std::string problem;
    std::optional<HybridTrajectory> trajectory;
    try {
      trajectory = trajectory_from_msg(m);
    } catch (const std::exception& e) {
      problem = e.what();
    }
    if (problem.empty()) {
      const int64_t offset_ns = m.start_time_ns() - now;
      if (std::llabs(offset_ns) > trajectory_start_tolerance_ns_) {
        problem = fmt::format("start time {:.2f} s in the {} (limit {:.2f} s)",
                              std::abs(static_cast<double>(offset_ns)) / kNsPerS,
                              offset_ns < 0 ? "past" : "future",
                              static_cast<double>(trajectory_start_tolerance_ns_) / kNsPerS);
      }
    }
    if (!problem.empty()) {
      const std::string reason =
          fmt::format("trajectory {} for request {} refused: {}", m.trajectory_id(),
                      m.request_id(), problem);
      refuse(kRefusedTrajectory, reason);
      // Tell the FSM that this request failed, so it retries (and finally holds).
      if (m.request_id() != 0 && m.request_id() == last_status_.pending_request_id) {
        pending_reply_ = ms::PlannerReply{m.request_id(), false, reason};
      }
      return;
    }
    pending_trajectory_ = ms::TrajectoryUpdate{m.request_id(), std::move(*trajectory)};
  }

  /// Counts a refused input; its reason shows on MissionStatus until the FSM's reason changes.
  void refuse(RefusalKind kind, const std::string& reason) {
    ++boundary_rejected_;
    refusal_reason_ = reason;
    refusal_fsm_reason_seq_ = last_status_.reason_seq;
    refusal_pending_publish_ = true;
    const int64_t now = node_.now_ns();
    if (last_refusal_log_ns_[kind] < 0 ||
        now - last_refusal_log_ns_[kind] >= rt::seconds_to_ns(kRefusalLogPeriodS)) {
      node_.logger().warn("{} (inputs refused at the boundary so far: {})", reason,
                          boundary_rejected_);
      last_refusal_log_ns_[kind] = now;
    }
  }

  // ---- map -----------------------------------------------------------------------------------

  /// Deserializes the latest map message if a newer one arrived. False if no usable map.
  bool ensure_map() {
    if (pending_map_) {
      std::shared_ptr<const msg::OccupancyMap> m = std::move(pending_map_);
      pending_map_.reset();
      try {
        auto fresh = std::make_unique<map::OccupancyMap>();
        fresh->deserialize(
            std::vector<uint8_t>(m->octomap_binary().begin(), m->octomap_binary().end()),
            fmt::format("map message version {}", m->version()));
        map_ = std::move(fresh);
        map_bounds_.min_m = to_eigen(m->bounds_min_m());
        map_bounds_.max_m = to_eigen(m->bounds_max_m());
        map_version_ = m->version();
        node_.logger().debug("map version {} ({} occupied leaves)", map_version_,
                             map_->occupied_leaf_count());
      } catch (const std::exception& e) {
        node_.logger().error("map version {} unusable, keeping the previous one: {}",
                             m->version(), e.what());
      }
    }
    return map_ != nullptr;
  }

  /// OccupancyCheck of the FSM: true if p (or a voxel within goal_clearance_m) is occupied.
  bool occupied_near(const Eigen::Vector3d& p) {
    if (!ensure_map()) return false;
    if (goal_clearance_m_ <= 0.0) return map_->is_occupied(p);
    const double step = map_->resolution_m();
    const int n = static_cast<int>(std::ceil(goal_clearance_m_ / step));
    auto offset = [&](int i) { return std::clamp(i * step, -goal_clearance_m_, goal_clearance_m_); };
    for (int i = -n; i <= n; ++i) {
      for (int j = -n; j <= n; ++j) {
        for (int k = -n; k <= n; ++k) {
          if (map_->is_occupied(p + Eigen::Vector3d(offset(i), offset(j), offset(k)))) return true;
        }
      }
    }
    return false;
  }

  /// Boundary check of a goal against the map's planning region; empty if fine.
  std::string goal_outside_map(const Eigen::Vector3d& goal) {
    if (!goal.allFinite() || !ensure_map() || map_bounds_.empty()) return {};
    if (map_bounds_.contains(goal)) return {};
    return fmt::format("{} is outside the map bounds {} .. {}", format_vector(goal),
                       format_vector(map_bounds_.min_m), format_vector(map_bounds_.max_m));
  }

  // ---- the update tick -----------------------------------------------------------------------

  void tick() {
    const int64_t now = node_.now_ns();
    ms::Inputs in;
    std::optional<uint32_t> goal_id;
    // After a (re)start the latched goal can arrive before odometry and the morph state: keep
    // the goal until both are in (at most 2 s), so the mission is rebuilt (on the ground or in
    // the air, see MissionFsm::Config::airborne_z_m), not refused or planned from the ground.
    const bool inputs_ready = odometry_received_ && morph_received_;
    if (pending_goal_ && (inputs_ready || now - start_ns_ >= startup_wait_ns_)) {
      const Eigen::Vector3d goal = to_eigen(pending_goal_->position_m());
      const std::string outside = goal_outside_map(goal);
      if (!outside.empty()) {
        // A command all the same: the FSM shows it as the latest event and drops the old goal.
        in.refused_goal = fmt::format("{} (goal id {})", outside, pending_goal_->goal_id());
      } else {
        in.goal_m = goal;
        goal_id = pending_goal_->goal_id();
      }
      pending_goal_.reset();
    }
    in.odometry = std::exchange(pending_odometry_, std::nullopt);
    in.morph = std::exchange(pending_morph_, std::nullopt);
    in.autopilot_landed = std::exchange(pending_autopilot_landed_, std::nullopt);
    in.trajectory = std::exchange(pending_trajectory_, std::nullopt);
    in.planner_reply = std::exchange(pending_reply_, std::nullopt);
    if (planner_alive_ != planner_alive_reported_) {
      in.planner_alive = planner_alive_;  // HOLD while lost (hold_on_planner_lost), then REPLAN
      planner_alive_reported_ = planner_alive_;
    }
    const bool planning = last_status_.state == ms::MissionState::kPlanning ||
                          last_status_.state == ms::MissionState::kReplan;
    const uint64_t pending = last_status_.pending_request_id;
    if (!planner_alive_ && planning && pending != 0 && pending == last_request_id_ &&
        pending != planner_lost_reported_id_ && !in.trajectory && !in.planner_reply &&
        now - last_request_ns_ >= planner_lost_grace_ns_) {
      in.planner_reply = ms::PlannerReply{pending, false,
                                          "planner lost (planner_status liveliness expired)"};
      planner_lost_reported_id_ = pending;
    }

    const ms::Outputs out = fsm_.update(in, now);
    last_status_ = out.status;

    if (in.refused_goal) {
      ++goals_refused_;
      node_.logger().warn("goal refused: {}", *in.refused_goal);
      refusal_pending_publish_ = true;
    }
    if (in.goal_m) {
      if (out.status.last_goal_result == ms::GoalResult::kAccepted) {
        goal_id_ = *goal_id;
        node_.logger().info("goal {} accepted: {}", goal_id_, format_vector(*in.goal_m));
      } else {
        ++goals_refused_;
        node_.logger().warn("goal {}: {}", *goal_id, out.status.reason);
        refusal_pending_publish_ = true;
      }
    }

    const bool transitioned = log_new_transitions();
    publish_setpoints(out, now);
    if (out.active_tracker != active_tracker_) {
      active_tracker_ = out.active_tracker;
      publish_active_tracker();
    }
    publish_morph_command(out.morph_command, out.morph_command_issue, now);
    if (out.plan_request) {
      last_request_id_ = out.plan_request->request_id;
      last_request_ns_ = now;
      publish_plan_request(*out.plan_request);
    }
    if (transitioned || refusal_pending_publish_) publish_status();
    refusal_pending_publish_ = false;

    check_exit(now);
  }

  /// Logs the FSM transitions since the previous tick; true if there was at least one.
  bool log_new_transitions() {
    const std::vector<ms::Transition>& log = fsm_.transitions();
    size_t first_new = 0;
    if (has_seen_transition_) {
      first_new = log.size();
      for (size_t i = log.size(); i-- > 0;) {
        if (same_transition(log[i], last_seen_transition_)) {
          first_new = i + 1;
          break;
        }
        if (log[i].stamp_ns < last_seen_transition_.stamp_ns) {
          first_new = i + 1;  // the seen entry fell out of the bounded log
          break;
        }
      }
    }
    for (size_t i = first_new; i < log.size(); ++i) {
      const ms::Transition& t = log[i];
      ++transitions_;
      node_.logger().info("{} -> {}: {}", ms::to_string(t.from), ms::to_string(t.to), t.reason);
      if (t.to == ms::MissionState::kGoalReached) reached_goal_in_this_tick_ = true;
    }
    if (first_new < log.size()) {
      last_seen_transition_ = log.back();
      has_seen_transition_ = true;
      return true;
    }
    return false;
  }

  void check_exit(int64_t now) {
    if (shutdown_requested_) return;
    if (exit_on_goal_reached_ && reached_goal_in_this_tick_ &&
        fsm_.state() == ms::MissionState::kGoalReached) {
      shutdown_requested_ = true;
      node_.request_shutdown(fmt::format("goal reached (goal {}, {} transitions)", goal_id_,
                                         transitions_),
                             0);
    } else if (mission_timeout_ns_ > 0 && now - start_ns_ > mission_timeout_ns_) {
      shutdown_requested_ = true;
      const std::string why = fmt::format(
          "mission timeout: {:.1f} s exceeded in state {} (distance to go {:.2f} m)",
          static_cast<double>(mission_timeout_ns_) / kNsPerS, ms::to_string(last_status_.state),
          last_status_.distance_to_go_m);
      node_.logger().error("{}", why);
      node_.request_shutdown(why, 3);
    }
    reached_goal_in_this_tick_ = false;
  }

  // ---- outputs -------------------------------------------------------------------------------

  void publish_setpoints(const ms::Outputs& out, int64_t now) {
    const bool hold = is_hold_state(out.status.state);
    if (out.active_tracker == ms::ActiveTracker::kGround) {
      msg::GroundSetpoint sp;
      sp.header(make_header(now, ground_seq_++, "world"));
      sp.position_m(to_msg(out.ground.position_m));
      sp.velocity_mps(to_msg(out.ground.velocity_mps));
      sp.yaw_rad(out.ground.yaw_rad);
      sp.hold(hold);
      ground_pub_.publish(std::move(sp));
    } else if (out.active_tracker == ms::ActiveTracker::kAerial) {
      msg::AerialSetpoint sp;
      sp.header(make_header(now, aerial_seq_++, "world"));
      sp.position_m(to_msg(out.aerial.position_m));
      sp.velocity_mps(to_msg(out.aerial.velocity_mps));
      sp.acceleration_mps2(to_msg(out.aerial.acceleration_mps2));
      sp.jerk_mps3(to_msg(out.aerial.jerk_mps3));
      sp.yaw_rad(out.aerial.yaw_rad);
      sp.yaw_rate_radps(out.aerial.yaw_rate_radps);
      sp.hold(hold);
      sp.liftoff_spool(out.aerial.liftoff_spool);
      aerial_pub_.publish(std::move(sp));
    }
  }

  void publish_active_tracker() {
    msg::ActiveTracker m;
    m.header(make_header(node_.now_ns(), active_seq_++));
    m.tracker(tracker_code(active_tracker_));
    active_pub_.publish(std::move(m));
  }

  /// Publishes the FSM's morph command when it or its issue number changes (the FSM issues it
  /// again when the mechanism did not follow, e.g. the bridge refused it as airborne).
  void publish_morph_command(ms::MorphCommand command, uint32_t issue, int64_t now) {
    if (command == ms::MorphCommand::kNone) {
      last_morph_command_ = command;  // the next request is a new morph
      return;
    }
    if (command == last_morph_command_ && issue == last_morph_issue_) return;
    const bool repeated = command == last_morph_command_;
    last_morph_command_ = command;
    last_morph_issue_ = issue;
    msg::MorphCommand m;
    m.header(make_header(now, morph_seq_++));
    m.target(command == ms::MorphCommand::kFly ? msg::MORPH_TARGET_FLY : msg::MORPH_TARGET_CRAWL);
    morph_pub_.publish(std::move(m));
    node_.logger().info("morph command: {}{}", ms::to_string(command),
                        repeated ? " (repeated: not followed yet)" : "");
  }

  void publish_plan_request(const ms::PlanRequest& r) {
    msg::PlanRequest m;
    m.header(make_header(r.stamp_ns, plan_seq_++, "world"));
    m.request_id(static_cast<uint32_t>(r.request_id));
    m.start_position_m(to_msg(r.start_position_m));
    m.start_velocity_mps(to_msg(r.start_velocity_mps));
    m.start_acceleration_mps2(to_msg(r.start_acceleration_mps2));
    m.start_yaw_rad(r.start_yaw_rad);
    m.goal_position_m(to_msg(r.goal_m));
    m.start_time_ns(r.stamp_ns + plan_start_delay_ns_);
    plan_pub_.publish(std::move(m));
    node_.logger().info("plan request {}: {} -> {}{}", r.request_id,
                        format_vector(r.start_position_m), format_vector(r.goal_m),
                        planner_alive_ ? "" : " (planner lost)");
  }

  void publish_status() {
    const ms::Status& s = last_status_;
    msg::MissionStatus m;
    m.header(make_header(node_.now_ns(), status_seq_++, "world"));
    set_mission_state(m, s.state);
    m.goal_id(goal_id_);
    m.goal_m(to_msg(s.goal_m));
    m.has_goal(s.has_goal);
    m.distance_to_goal_m(s.distance_to_go_m);
    m.tracking_error_m(s.tracking_error_m);
    if (has_seen_transition_) {
      m.last_transition(std::string(ms::to_string(s.last_transition.from)) + " -> " +
                        ms::to_string(s.last_transition.to));
    }
    // The latest event first: a boundary refusal (odometry, trajectory, morph state) is shown
    // until the FSM's reason changes (a transition, refusal or retry; also to the same text),
    // followed by the FSM's reason, which names the latest goal (goal refusals of the boundary
    // go through the FSM, so an older goal's refusal is never shown).
    const bool show_refusal =
        !refusal_reason_.empty() && s.reason_seq == refusal_fsm_reason_seq_;
    if (!show_refusal) {
      m.reason(s.reason);
    } else if (s.reason.empty()) {
      m.reason(refusal_reason_);
    } else {
      m.reason(refusal_reason_ + "; " + s.reason);
    }
    m.active_tracker(tracker_code(active_tracker_));
    m.transitions(transitions_);
    m.rejected_inputs(s.rejected_inputs + boundary_rejected_ + goals_refused_);
    status_pub_.publish(std::move(m));
  }

  rt::Node& node_;
  ms::MissionFsm fsm_;
  OdometryGate odometry_gate_;  ///< plausibility of odometry at the boundary
  double rate_hz_;
  double status_rate_hz_;
  double active_tracker_rate_hz_;
  int64_t trajectory_start_tolerance_ns_;
  int64_t plan_start_delay_ns_;
  int64_t planner_lost_grace_ns_;
  double goal_clearance_m_;
  bool exit_on_goal_reached_;
  int64_t mission_timeout_ns_;
  int64_t start_ns_{0};
  int64_t startup_wait_ns_{rt::seconds_to_ns(2.0)};  ///< longest a goal waits for odometry+morph
  bool odometry_received_{false};
  bool morph_received_{false};

  // Inputs since the last tick.
  std::optional<msg::Goal> pending_goal_;
  std::optional<ms::Odometry> pending_odometry_;
  std::optional<ms::MorphState> pending_morph_;
  std::optional<bool> pending_autopilot_landed_;
  std::optional<ms::TrajectoryUpdate> pending_trajectory_;
  std::optional<ms::PlannerReply> pending_reply_;
  std::shared_ptr<const msg::OccupancyMap> pending_map_;
  bool planner_alive_{true};  ///< until a liveliness loss is reported
  bool planner_alive_reported_{true};  ///< what the FSM was last told
  uint64_t last_request_id_{0};           ///< last PlanRequest published
  int64_t last_request_ns_{0};
  uint64_t planner_lost_reported_id_{0};  ///< request already failed as "planner lost"
  bool odometry_deadline_warned_{false};

  // Map for goal checks.
  std::unique_ptr<map::OccupancyMap> map_;
  map::Aabb map_bounds_;
  uint64_t map_version_{0};

  // State of the outputs.
  ms::Status last_status_;
  ms::ActiveTracker active_tracker_{ms::ActiveTracker::kNone};
  ms::MorphCommand last_morph_command_{ms::MorphCommand::kNone};
  uint32_t last_morph_issue_{0};
  uint32_t goal_id_{0};
  ms::Transition last_seen_transition_;
  bool has_seen_transition_{false};
  bool reached_goal_in_this_tick_{false};
  bool shutdown_requested_{false};
  uint32_t transitions_{0};
  uint64_t goals_refused_{0};
  uint64_t boundary_rejected_{0};
  std::string refusal_reason_;
  uint64_t refusal_fsm_reason_seq_{0};
  bool refusal_pending_publish_{false};
  int64_t last_refusal_log_ns_[kKinds]{-1, -1, -1, -1};
  uint32_t ground_seq_{0}, aerial_seq_{0}, active_seq_{0}, morph_seq_{0}, plan_seq_{0},
      status_seq_{0};

  rt::Publisher<msg::GroundSetpoint> ground_pub_;
  rt::Publisher<msg::AerialSetpoint> aerial_pub_;
  rt::Publisher<msg::ActiveTracker> active_pub_;
  rt::Publisher<msg::MorphCommand> morph_pub_;
  rt::Publisher<msg::PlanRequest> plan_pub_;
  rt::Publisher<msg::MissionStatus> status_pub_;
  rt::SubscriptionPtr<msg::Goal> goal_sub_;
  rt::SubscriptionPtr<msg::Trajectory> trajectory_sub_;
  rt::SubscriptionPtr<msg::PlannerStatus> planner_sub_;
  rt::SubscriptionPtr<msg::Odometry> odometry_sub_;
  rt::SubscriptionPtr<msg::MorphState> morph_sub_;
  rt::SubscriptionPtr<msg::AutopilotState> autopilot_sub_;
  rt::SubscriptionPtr<msg::OccupancyMap> map_sub_;
  rt::TimerHandle update_timer_;
  rt::TimerHandle status_timer_;
  rt::TimerHandle active_timer_;
};

}  // namespace hyfcq::mode_manager

HYFCQ_REGISTER_COMPONENT(hyfcq::mode_manager::ModeManager, "mode_manager")
