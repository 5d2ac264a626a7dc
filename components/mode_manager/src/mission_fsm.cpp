#include "hyfcq/mode_manager/mission_fsm.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/attitude.hpp"
#include "hyfcq/common/config_checks.hpp"
#include "hyfcq/common/enum_names.hpp"
#include "hyfcq/common/units.hpp"

namespace hyfcq::mode_manager {
namespace {

constexpr double kMinQuaternionNorm = 0.5;


std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), format, a, b, c);
  return buf;
}


/// A number for a reason string: fixed 2 decimals for ordinary magnitudes, %.3g beyond (a goal
/// at 1e308 must not print as a 309-digit number).
std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), std::isfinite(x) && std::abs(x) < 1e5 ? "%.2f" : "%.3g", x);
  return buf;
}

std::string point(const Eigen::Vector3d& p) {
  return "(" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + ")";
}

/// Transitions that run to their end before a new goal (or a refusal) takes effect.
bool finishes_first(MissionState s) {
  switch (s) {
    case MissionState::kCrawlToFly:
    case MissionState::kTakeoff:
    case MissionState::kHover:
    case MissionState::kStopForLanding:
    case MissionState::kLand:
    case MissionState::kFlyToCrawl:
      return true;
    default:
      return false;
  }
}

Eigen::Vector2d rotate_to_body(const Eigen::Vector2d& v, double yaw_rad) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()};
}

/// Whether the setpoint of `traj` at `now_ns` is airborne (at or above its z threshold).
bool setpoint_in_air(const HybridTrajectory& traj, int64_t now_ns) {
  return traj.spline.position(ns_to_seconds(now_ns - traj.start_time_ns)).z() >= traj.z_threshold_m;
}

}  // namespace

// ---- Names -----------------------------------------------------------------------------------

const char* to_string(ActiveTracker t) {
  static constexpr std::array kNames{"NONE", "GROUND", "AERIAL"};
  return enum_name<ActiveTracker::kAerial>(t, kNames, "UNKNOWN");
}

const char* to_string(MorphCommand c) {
  static constexpr std::array kNames{"NONE", "CRAWL", "FLY"};
  return enum_name<MorphCommand::kFly>(c, kNames, "UNKNOWN");
}

const char* to_string(MorphConfiguration c) {
  static constexpr std::array kNames{"UNKNOWN", "CRAWL", "MORPHING", "FLY"};
  return enum_name<MorphConfiguration::kFly>(c, kNames, "UNKNOWN");
}

const char* to_string(GoalResult r) {
  static constexpr std::array kNames{"none",
                                     "accepted",
                                     "refused: non-finite",
                                     "refused: out of bounds",
                                     "refused: inside an obstacle",
                                     "refused: no fresh odometry",
                                     "refused before the mode manager"};
  return enum_name<GoalResult::kRefusedByCaller>(r, kNames, "unknown");
}

const char* to_string(HoldCause c) {
  static constexpr std::array kNames{"none",
                                     "odometry stale",
                                     "planner timeout",
                                     "planner failure",
                                     "invalid trajectory",
                                     "tracking error",
                                     "stop timeout",
                                     "morph timeout",
                                     "takeoff timeout",
                                     "land timeout",
                                     "planner lost",
                                     "goal refused",
                                     "no landing spot",
                                     "return timeout",
                                     "re-plan failed"};
  return enum_name<HoldCause::kReplanFailed>(c, kNames, "unknown");
}

// ---- Config ----------------------------------------------------------------------------------

std::string Config::validate() const {
  if (!is_positive_finite(lookahead_step_s)) return "lookahead_step_s must be > 0";
  if (!(std::isfinite(min_speed_for_yaw_mps) && min_speed_for_yaw_mps >= 0.0)) {
    return "min_speed_for_yaw_mps must be >= 0";
  }
  if (!is_positive_finite(max_yaw_rate_radps)) return "max_yaw_rate_radps must be > 0";
  if (!(bounds_min_m.allFinite() && bounds_max_m.allFinite() &&
        (bounds_min_m.array() < bounds_max_m.array()).all())) {
    return "bounds_min_m must be finite and below bounds_max_m on every axis";
  }
  for (double v : {goal_tolerance_m,
                   goal_height_tolerance_m,
                   odom_timeout_s,
                   plan_timeout_s,
                   max_tracking_error_ground_m,
                   max_tracking_error_air_m,
                   stop_speed_mps,
                   stop_timeout_s,
                   morph_timeout_s,
                   morph_command_repeat_s,
                   takeoff_height_m,
                   takeoff_speed_mps,
                   takeoff_tolerance_m,
                   takeoff_timeout_s,
                   takeoff_liftoff_height_m,
                   takeoff_ref_lead_m,
                   land_speed_mps,
                   land_ref_undershoot_m,
                   touchdown_ref_gap_m,
                   touchdown_speed_mps,
                   land_timeout_s,
                   land_brake_speed_mps,
                   land_brake_tolerance_m,
                   land_brake_timeout_s,
                   turn_around_radius_m,
                   turn_around_goal_distance_m,
                   turn_around_trigger_m,
                   turn_around_speed_mps,
                   turn_around_acceleration_mps2,
                   turn_around_check_spacing_m,
                   air_hold_timeout_s,
                   landing_column_step_m,
                   breadcrumb_spacing_m,
                   return_speed_mps,
                   return_acceleration_mps2,
                   return_tolerance_m,
                   autopilot_state_timeout_s,
                   land_yaw_tolerance_rad}) {
    if (!is_positive_finite(v)) return "all tolerances, timeouts, speeds and heights must be > 0";
  }
  for (double v : {trajectory_end_grace_s, hold_recover_delay_s, hover_duration_s, touchdown_hold_s,
                   return_timeout_margin_s, final_approach_max_m, land_facing_ground_route_m}) {
    if (!(std::isfinite(v) && v >= 0.0)) return "durations must be finite and >= 0";
  }
  if (touchdown_ref_gap_m > land_ref_undershoot_m) {
    return "touchdown_ref_gap_m must not exceed land_ref_undershoot_m";
  }
  if (!(plan_retry_delay_s >= 0.0) || !std::isfinite(plan_retry_delay_s)) {
    return "plan_retry_delay_s must be finite and >= 0";
  }
  if (max_plan_retries < 0 || max_hold_recoveries < 0 || max_turn_arounds < 0 ||
      max_takeoff_recoveries < 0) {
    return "retry counts must be >= 0";
  }
  if (max_breadcrumbs == 0) return "max_breadcrumbs must be > 0";
  if (max_transition_log == 0) return "max_transition_log must be > 0";
  return {};
}

// ---- Trajectory sampling ---------------------------------------------------------------------

TrajectorySample sample(const HybridTrajectory& trajectory, double t_s) {
  const UniformBspline& s = trajectory.spline;
  return {s.position(t_s), s.velocity(t_s), s.acceleration(t_s), s.jerk(t_s)};
}

// ---- MissionFsm ------------------------------------------------------------------------------

MissionFsm::MissionFsm(const Config& config, OccupancyCheck occupied)
    : config_(config), occupied_(std::move(occupied)) {
  require_valid(config_, "mode_manager::Config");
  log_.reserve(std::min<size_t>(config_.max_transition_log, 64));
}

Outputs MissionFsm::update(const Inputs& inputs, int64_t now_ns) {
  request_to_emit_.reset();
  ingest(inputs, now_ns);
  if (inputs.refused_goal) refuse_goal(GoalResult::kRefusedByCaller, *inputs.refused_goal, now_ns);
  if (inputs.goal_m) handle_goal(*inputs.goal_m, now_ns);
  handle_planner(inputs, now_ns);

  const bool active = state_ != MissionState::kIdle && state_ != MissionState::kGoalReached &&
                      state_ != MissionState::kHold && state_ != MissionState::kGoalFailed;
  // A take-off still on the ground needs the planner too: right after the hover it asks for
  // a plan, so without a planner it stays on the ground (seed 7 r037 of issue 14).
  const bool needs_planner =
      state_ == MissionState::kCrawlTracking || state_ == MissionState::kFlyTracking ||
      state_ == MissionState::kPlanning || state_ == MissionState::kReplan ||
      (state_ == MissionState::kTakeoff && !takeoff_lifted_);
  if (active && !odometry_fresh(now_ns)) {
    hold(HoldCause::kOdometryStale, now_ns,
         odom_ ? fmt("odometry stale: %.2f s old (limit %.2f s)", ns_to_seconds(now_ns - odom_->stamp_ns),
                     config_.odom_timeout_s)
               : std::string("no odometry"));
  } else if (needs_planner && !planner_alive_ && config_.hold_on_planner_lost) {
    hold(HoldCause::kPlannerLost, now_ns, "planner lost (planner_status liveliness expired)");
  } else {
    step(now_ns);
  }
  record_breadcrumb();
  return make_outputs(now_ns);
}

void MissionFsm::ingest(const Inputs& in, int64_t now_ns) {
  if (in.odometry) {
    const Odometry& o = *in.odometry;
    const bool finite = o.position_m.allFinite() && o.velocity_mps.allFinite() &&
                        o.orientation.coeffs().allFinite() &&
                        o.orientation.norm() > kMinQuaternionNorm;
    if (!finite || (odom_ && o.stamp_ns < odom_->stamp_ns)) {
      ++rejected_inputs_;  // garbage or out of order: keep the previous sample
    } else {
      odom_ = o;
      odom_->orientation.normalize();
    }
  }
  if (in.autopilot_landed) {
    autopilot_landed_ = *in.autopilot_landed;
    autopilot_landed_ns_ = now_ns;
  }
  if (in.planner_alive) {
    if (*in.planner_alive && !planner_alive_) planner_alive_since_ns_ = now_ns;
    planner_alive_ = *in.planner_alive;
  }
  if (in.morph) {
    if (std::isfinite(in.morph->progress)) {
      morph_ = *in.morph;
    } else {
      ++rejected_inputs_;
    }
  }
  if (state_ == MissionState::kIdle && odom_) {
    // Rebuild "in the air" from the morph state and the height (a restarted mode manager).
    in_air_ = morph_.configuration == MorphConfiguration::kFly &&
              odom_->position_m.z() >= config_.airborne_z_m;
  }
}

void MissionFsm::handle_goal(const Eigen::Vector3d& goal, int64_t now_ns) {
  auto refuse = [&](GoalResult result, const std::string& why) {
    refuse_goal(result, why, now_ns);
  };
  if (!goal.allFinite()) {
    return refuse(GoalResult::kRefusedNonFinite, point(goal) + " has non-finite coordinates");
  }
  if ((goal.array() < config_.bounds_min_m.array()).any() ||
      (goal.array() > config_.bounds_max_m.array()).any()) {
    return refuse(GoalResult::kRefusedOutOfBounds, point(goal) + " is outside the mission bounds");
  }
  if (occupied_ && occupied_(goal)) {
    return refuse(GoalResult::kRefusedOccupied,
                  point(goal) + " is inside an obstacle or closer to one than the clearance");
  }
  if (!odometry_fresh(now_ns)) {
    return refuse(GoalResult::kRefusedNoOdometry, point(goal) + ": no fresh odometry");
  }

  goal_ = goal;
  last_goal_result_ = GoalResult::kAccepted;
  hold_recoveries_ = 0;
  turn_arounds_ = 0;
  takeoff_recoveries_ = 0;
  goal_refused_pending_ = false;
  aborting_ = false;
  if (state_ == MissionState::kStopForTakeoff || finishes_first(state_)) {
    // Finish the transition first; its REPLAN uses the new goal.
    set_reason("new goal " + point(goal) + " accepted; used after the current transition");
  } else {
    request_plan(MissionState::kPlanning, now_ns, "new goal " + point(goal));
  }
}

void MissionFsm::refuse_goal(GoalResult result, const std::string& why, int64_t now_ns) {
  last_goal_result_ = result;
  const std::string refusal = "goal refused: " + why;
  // The latest goal command wins: a refused goal ends the mission to the previous one (the
  // operator no longer wants it). Stop (ground) or hover (air, then air_hold_timeout_s → land).
  const std::string dropped =
      goal_ ? refusal + "; stopped the mission to " + point(*goal_) : refusal;
  if (finishes_first(state_)) {
    goal_refused_pending_ = true;
    set_reason(dropped + " after the current transition");
    return;
  }
  switch (state_) {
    case MissionState::kIdle:
    case MissionState::kGoalReached:
    case MissionState::kGoalFailed:
      set_reason(refusal);
      return;
    case MissionState::kFlyToLandingSpot:
      set_reason(refusal + "; still returning to land: " + abort_reason_);
      return;
    case MissionState::kHold:
      if (goal_) hold_cause_ = HoldCause::kGoalRefused;  // no recovery to the dropped goal
      hold_reason_ = dropped;
      set_reason(dropped);
      return;
    default:
      hold(HoldCause::kGoalRefused, now_ns, dropped);
      return;
  }
}

void MissionFsm::handle_planner(const Inputs& in, int64_t now_ns) {
  const bool planning = state_ == MissionState::kPlanning || state_ == MissionState::kReplan;
  auto in_cycle = [&](uint64_t id) {
    return planning && pending_request_id_ != 0 && id >= first_request_id_of_cycle_ &&
           id <= pending_request_id_;
  };
  auto is_probe = [&](uint64_t id) {
    return last_probe_id_ != 0 && id >= first_probe_id_ && id <= last_probe_id_;
  };
  const bool tracking =
      state_ == MissionState::kCrawlTracking || state_ == MissionState::kFlyTracking;
  if (in.trajectory && is_probe(in.trajectory->request_id)) {
    // The answer to a liveness probe: proof of life (the caller reports it), not a plan.
  } else if (in.trajectory && tracking && in.trajectory->request_id == tracked_request_id_) {
    // The planner owns the re-plan when a new map makes the current trajectory collide: it
    // answers the tracked request again, from a point on the current trajectory.
    follow_replan(in.trajectory->trajectory, now_ns);
    return;
  } else if (in.trajectory) {
    if (!in_cycle(in.trajectory->request_id)) {
      ++rejected_inputs_;
    } else {
      const std::string problem = trajectory_problem(in.trajectory->trajectory, now_ns);
      if (problem.empty()) {
        tracked_request_id_ = in.trajectory->request_id;
        accept_trajectory(in.trajectory->trajectory, now_ns);
        return;  // a reply in the same batch is superseded
      }
      ++rejected_inputs_;
      retry_or_hold(HoldCause::kInvalidTrajectory, now_ns, "invalid trajectory: " + problem);
    }
  }
  const bool still_planning = state_ == MissionState::kPlanning || state_ == MissionState::kReplan;
  if (in.planner_reply && still_planning) {
    const PlannerReply& r = *in.planner_reply;
    if (is_probe(r.request_id)) {
      // ignored (see above)
    } else if (!in_cycle(r.request_id)) {
      ++rejected_inputs_;
    } else if (!r.success) {
      last_failure_no_way_ = r.no_way;
      const std::string what =
          "planner failed: " + (r.reason.empty() ? std::string("no reason") : r.reason);
      // A ground goal a short way ahead: crawl the final arc; behind a robot that cannot
      // pivot: turn around instead of retrying.
      if (!maybe_final_approach(now_ns, what) &&
          !maybe_turn_around(now_ns, std::numeric_limits<double>::infinity(), what)) {
        retry_or_hold(HoldCause::kPlannerFailure, now_ns, what);
      }
    }
    // Success without a trajectory yet: keep waiting (still bounded by plan_timeout_s).
  }
  if (in.planner_reply && tracking && in.planner_reply->request_id == tracked_request_id_ &&
      !in.planner_reply->success) {
    // The planner's re-plan found no way past what the new map shows: stop (or hover) here.
    const std::string& why = in.planner_reply->reason;
    hold(HoldCause::kReplanFailed, now_ns,
         "re-plan failed: " + (why.empty() ? std::string("no reason") : why));
  }
}

void MissionFsm::step(int64_t now_ns) {
  const double in_state_s = seconds_in_state(now_ns);
  switch (state_) {
    case MissionState::kIdle:
    case MissionState::kGoalReached:
    case MissionState::kGoalFailed:
      break;
    case MissionState::kPlanning:
    case MissionState::kReplan:
      if (retry_due_ns_) {
        if (now_ns >= *retry_due_ns_) {
          retry_due_ns_.reset();
          send_request(now_ns);
        }
      } else if (ns_to_seconds(now_ns - request_sent_ns_) > config_.plan_timeout_s) {
        retry_or_hold(HoldCause::kPlannerTimeout, now_ns,
                      fmt("planner did not answer within %.2f s", config_.plan_timeout_s));
      }
      break;
    case MissionState::kCrawlTracking:
    case MissionState::kFlyTracking:
      step_tracking(now_ns);
      break;
    case MissionState::kStopForTakeoff:
      if (odom_->velocity_mps.head<2>().norm() < config_.stop_speed_mps) {
        enter(MissionState::kCrawlToFly, now_ns, "stopped at the ground-air junction");
      } else if (in_state_s > config_.stop_timeout_s) {
        hold(HoldCause::kStopTimeout, now_ns,
             fmt("did not stop within %.2f s (speed %.2f m/s)", config_.stop_timeout_s,
                 odom_->velocity_mps.head<2>().norm()));
      }
      break;
    case MissionState::kCrawlToFly:
      // At rest on the ground: the mean height is the take-off's reference for "lifted".
      ground_z_sum_m_ += odom_->position_m.z();
      ++ground_z_samples_;
      if (morph_reached(MorphConfiguration::kFly, in_state_s, now_ns)) {
        enter(MissionState::kTakeoff, now_ns, "morphed to FLY");
      }
      break;
    case MissionState::kTakeoff:
      step_takeoff_ramp(now_ns);
      if (odom_->position_m.z() >= takeoff_target_z_m_ - config_.takeoff_tolerance_m) {
        enter(MissionState::kHover, now_ns,
              fmt("reached take-off height %.2f m", takeoff_target_z_m_));
      } else if (in_state_s > config_.takeoff_timeout_s) {
        hold(HoldCause::kTakeoffTimeout, now_ns,
             fmt("take-off did not reach %.2f m within %.2f s (z %.2f m)", takeoff_target_z_m_,
                 config_.takeoff_timeout_s, odom_->position_m.z()));
      }
      break;
    case MissionState::kHover:
      if (in_state_s >= config_.hover_duration_s) {
        request_plan(MissionState::kReplan, now_ns, "hovering after take-off");
      }
      break;
    case MissionState::kLand: {
      const double z_ref = std::max(hold_position_m_.z() - config_.land_speed_mps * in_state_s,
                                    odom_->position_m.z() - config_.land_ref_undershoot_m);
      const bool resting = odom_->position_m.z() - z_ref >= config_.touchdown_ref_gap_m &&
                           std::abs(odom_->velocity_mps.z()) < config_.touchdown_speed_mps;
      if (!resting) {
        touchdown_since_ns_ = -1;
      } else if (touchdown_since_ns_ < 0) {
        touchdown_since_ns_ = now_ns;
      }
      const bool autopilot_fresh =
          autopilot_landed_ && ns_to_seconds(now_ns - autopilot_landed_ns_) <= config_.autopilot_state_timeout_s;
      const bool autopilot_airborne = config_.touchdown_needs_autopilot_landed && autopilot_fresh &&
                                      !*autopilot_landed_;
      static const std::string kWaitingForAutopilot =
          "at rest, but the autopilot side still counts the vehicle airborne: waiting";
      if (resting && autopilot_airborne && reason_ != kWaitingForAutopilot) {
        set_reason(kWaitingForAutopilot);
      }
      if (resting && !autopilot_airborne &&
          ns_to_seconds(now_ns - touchdown_since_ns_) >= config_.touchdown_hold_s) {
        in_air_ = false;
        enter(MissionState::kFlyToCrawl, now_ns,
              fmt("touchdown at z %.2f m", odom_->position_m.z()));
      } else if (in_state_s > config_.land_timeout_s) {
        hold(HoldCause::kLandTimeout, now_ns,
             fmt("no touchdown within %.2f s (z %.2f m)", config_.land_timeout_s,
                 odom_->position_m.z()));
      }
      break;
    }
    case MissionState::kFlyToCrawl:
      if (!morph_reached(MorphConfiguration::kCrawl, in_state_s, now_ns)) break;
      if (aborting_) {
        enter(MissionState::kGoalFailed, now_ns,
              "landed safely at " + point(odom_->position_m) + " and morphed to CRAWL; " +
                  abort_reason_);
      } else {
        request_plan(MissionState::kReplan, now_ns, "morphed to CRAWL after landing");
      }
      break;
    case MissionState::kHold:
      step_hold(now_ns);
      break;
    case MissionState::kStopForLanding: {
      const double speed = odom_->velocity_mps.head<2>().norm();
      const double offset = (odom_->position_m - hold_position_m_).head<2>().norm();
      const bool facing = std::abs(wrap_angle(yaw_of(odom_->orientation) - hold_yaw_rad_)) <=
                          config_.land_yaw_tolerance_rad;
      if (speed < config_.land_brake_speed_mps && offset < config_.land_brake_tolerance_m &&
          (facing || !(config_.land_facing_ground_route_m > 0.0))) {
        enter(MissionState::kLand, now_ns,
              "braked at the air-ground junction (speed " + num(speed) + " m/s, " + num(offset) +
                  " m from it)");
      } else if (in_state_s > config_.land_brake_timeout_s) {
        enter(MissionState::kLand, now_ns,
              "not braked within " + num(config_.land_brake_timeout_s) + " s (speed " + num(speed) +
                  " m/s, " + num(offset) + " m from the junction" +
                  (facing ? "" : ", not yet facing the ground route") + "): descending anyway");
      }
      break;
    }
    case MissionState::kTurnAround:
      step_turn_around(now_ns);
      break;
    case MissionState::kFlyToLandingSpot:
      step_return(now_ns);
      break;
  }
}

void MissionFsm::step_turn_around(int64_t now_ns) {
  const double t = seconds_in_state(now_ns);
  const Pose2d pose = turn_around_->pose_at(manoeuvre_profile_.distance_at(t));
  const double speed = manoeuvre_profile_.speed_at(t);
  const Eigen::Vector2d heading(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad));
  ground_sp_.position_m = {pose.position_m.x(), pose.position_m.y(), hold_position_m_.z()};
  ground_sp_.velocity_mps = {speed * heading.x(), speed * heading.y(), 0.0};
  ground_sp_.yaw_rad = pose.yaw_rad;
  tracking_error_m_ = (ground_sp_.position_m - odom_->position_m).head<2>().norm();
  if (tracking_error_m_ > config_.max_tracking_error_ground_m) {
    hold(HoldCause::kTrackingError, now_ns,
         "tracking error " + num(tracking_error_m_) + " m exceeds " +
             num(config_.max_tracking_error_ground_m) + " m during the turn-around");
  } else if (t >= manoeuvre_profile_.duration_s()) {
    request_plan(MissionState::kReplan, now_ns,
                 "turn-around done: goal " + num((*goal_ - odom_->position_m).head<2>().norm()) +
                     " m away");
  }
}

void MissionFsm::step_return(int64_t now_ns) {
  const double t = seconds_in_state(now_ns);
  const double s = manoeuvre_profile_.distance_at(t);
  aerial_sp_ = AerialSetpoint{};
  aerial_sp_.position_m = return_path_->point_at(s);
  aerial_sp_.velocity_mps = manoeuvre_profile_.speed_at(t) * return_path_->direction_at(s);
  aerial_sp_.yaw_rad = hold_yaw_rad_;
  const Eigen::Vector3d spot = return_path_->points().back();
  const double dist = (odom_->position_m - spot).norm();
  if (t >= manoeuvre_profile_.duration_s() && dist < config_.return_tolerance_m) {
    enter(MissionState::kLand, now_ns, "over the landing spot " + point(spot) + ": landing");
  } else if (t > manoeuvre_profile_.duration_s() + config_.return_timeout_margin_s) {
    hold(HoldCause::kReturnTimeout, now_ns,
         "did not reach the landing spot " + point(spot) + " (" + num(dist) + " m away)");
  }
}

void MissionFsm::step_takeoff_ramp(int64_t now_ns) {
  const double z = odom_->position_m.z();
  const double dt_s = ns_to_seconds(std::max<int64_t>(now_ns - takeoff_ramp_ns_, 0));
  takeoff_ramp_ns_ = now_ns;
  if (!takeoff_lifted_) {
    // On the ground: the tracker spools up; the reference waits just above the start. Lifted
    // once the vehicle climbs (the aerial tracker's climb detector, on each new odometry
    // sample) or the low-passed height is takeoff_liftoff_height_m above the mean ground
    // height. Waiting for the height alone can take seconds: a vehicle that lifts off in
    // ground effect hovers a few cm up (wall seed 12 on `nominal`).
    takeoff_z_filtered_m_ += (1.0 - std::exp(-dt_s / kLiftoffHeightFilterS)) *
                             (z - takeoff_z_filtered_m_);
    if (odom_->stamp_ns != takeoff_climb_stamp_ns_) {
      takeoff_climb_.update(odom_->velocity_mps.z(),
                            ns_to_seconds(odom_->stamp_ns - takeoff_climb_stamp_ns_));
      takeoff_climb_stamp_ns_ = odom_->stamp_ns;
    }
    if (!takeoff_climb_.climbing() &&
        takeoff_z_filtered_m_ < takeoff_start_z_m_ + config_.takeoff_liftoff_height_m) {
      return;
    }
    takeoff_lifted_ = true;
    in_air_ = true;
    return;  // the ramp starts at the next step
  }
  takeoff_ref_z_m_ = std::min({takeoff_ref_z_m_ + config_.takeoff_speed_mps * dt_s,
                               z + config_.takeoff_ref_lead_m, takeoff_target_z_m_});
}

void MissionFsm::repeat_morph_command_if_not_followed(MorphConfiguration target, int64_t now_ns) {
  if (morph_.configuration == target || morph_.configuration == MorphConfiguration::kMorphing) {
    return;
  }
  if (ns_to_seconds(now_ns - morph_issued_ns_) < config_.morph_command_repeat_s) return;
  ++morph_issue_;
  morph_issued_ns_ = now_ns;
  set_reason(std::string("morph to ") + to_string(target) + " not started: command repeated");
}

bool MissionFsm::morph_reached(MorphConfiguration target, double in_state_s, int64_t now_ns) {
  if (morph_.configuration == target) return true;
  repeat_morph_command_if_not_followed(target, now_ns);
  if (in_state_s > config_.morph_timeout_s) {
    hold(HoldCause::kMorphTimeout, now_ns, morph_timeout_reason(to_string(target)));
  }
  return false;
}

std::string MissionFsm::morph_timeout_reason(const char* target) const {
  return std::string("morph to ") + target +
         fmt(" did not finish within %.2f s (progress %.0f %%, state ", config_.morph_timeout_s,
             100.0 * morph_.progress) +
         to_string(morph_.configuration) + ")";
}

void MissionFsm::step_tracking(int64_t now_ns) {
  const HybridTrajectory& traj = *trajectory_;
  const double t = trajectory_time_s(now_ns);
  const TrajectorySample s = sample(traj, t);
  const double z_next = traj.spline.position(t + config_.lookahead_step_s).z();
  const double z_thr = traj.z_threshold_m;

  // Setpoint yaw from the direction of travel (held when nearly stopped).
  const Eigen::Vector2d v_xy = s.velocity_mps.head<2>();
  double yaw_rate = 0.0;
  if (v_xy.norm() > config_.min_speed_for_yaw_mps) {
    yaw_hold_rad_ = std::atan2(v_xy.y(), v_xy.x());
    const Eigen::Vector2d a_xy = s.acceleration_mps2.head<2>();
    yaw_rate = std::clamp((v_xy.x() * a_xy.y() - v_xy.y() * a_xy.x()) / v_xy.squaredNorm(),
                          -config_.max_yaw_rate_radps, config_.max_yaw_rate_radps);
  }
  ground_sp_ = {s.position_m, s.velocity_mps, yaw_hold_rad_};
  aerial_sp_ = {s.position_m, s.velocity_mps, s.acceleration_mps2,
                s.jerk_mps3,  yaw_hold_rad_,  yaw_rate};

  const bool ground = state_ == MissionState::kCrawlTracking;
  const Eigen::Vector3d err = s.position_m - odom_->position_m;
  tracking_error_m_ = ground ? err.head<2>().norm() : err.norm();

  // A goal on the ground (below the threshold) is reached on the ground: in flight, even within
  // goal_height_tolerance_m of it, land and morph first (FLY_TO_CRAWL's REPLAN then finds it).
  if (goal_reached() && (ground || goal_->z() >= z_thr)) {
    enter(MissionState::kGoalReached, now_ns, "goal within tolerance");
    return;
  }
  if (ground && z_next >= z_thr) {
    enter(MissionState::kStopForTakeoff, now_ns,
          fmt("ground-air junction: z_i %.2f m, z_i+1 %.2f m, threshold %.2f m", s.position_m.z(),
              z_next, z_thr));
    return;
  }
  if (!ground && z_next < z_thr) {
    hold_position_m_ = s.position_m;  // brake to a hover at the junction point, then descend
    hold_yaw_rad_ = ground_route_heading(traj, t).value_or(yaw_hold_rad_);
    enter(MissionState::kStopForLanding, now_ns,
          fmt("air-ground junction: z_i %.2f m, z_i+1 %.2f m, threshold %.2f m", s.position_m.z(),
              z_next, z_thr));
    return;
  }
  const double limit =
      ground ? config_.max_tracking_error_ground_m : config_.max_tracking_error_air_m;
  if (tracking_error_m_ > limit) {
    hold(HoldCause::kTrackingError, now_ns,
         fmt("tracking error %.2f m exceeds %.2f m", tracking_error_m_, limit));
    return;
  }
  if (t > traj.spline.duration_s() + config_.trajectory_end_grace_s) {
    const double dist = (*goal_ - odom_->position_m).norm();
    if (hold_recoveries_ < config_.max_hold_recoveries) {
      ++hold_recoveries_;
      request_plan(MissionState::kReplan, now_ns,
                   "trajectory ended " + num(dist) + " m from the goal");
    } else {
      hold(HoldCause::kTrackingError, now_ns,
           "trajectory ended " + num(dist) + " m from the goal; no retries left");
    }
  }
}

void MissionFsm::step_hold(int64_t now_ns) {
  if (in_air_ && odometry_fresh(now_ns) &&
      seconds_in_state(now_ns) >= config_.air_hold_timeout_s) {
    land_safely(now_ns, "HOLD in the air for " + num(config_.air_hold_timeout_s) + " s (" +
                            hold_reason_ + ")");
    return;
  }
  if (hold_cause_ == HoldCause::kPlannerLost) {
    if (planner_alive_) {
      if (goal_ && odometry_fresh(now_ns) &&
          seconds_in_state(now_ns) >= config_.hold_recover_delay_s &&
          ns_to_seconds(now_ns - planner_alive_since_ns_) >= config_.hold_recover_delay_s) {
        request_plan(MissionState::kReplan, now_ns, "recovering from HOLD (planner alive again)");
      }
    } else if (goal_ && odom_ && (last_probe_ns_ < 0 || ns_to_seconds(now_ns - last_probe_ns_) >=
                                                            config_.planner_probe_period_s)) {
      // Probe: a plan request whose answer only proves the planner is alive.
      const PlanRequest req = make_request(now_ns);
      last_probe_id_ = req.request_id;
      last_probe_ns_ = now_ns;
      request_to_emit_ = req;
    }
    return;
  }
  // Recoverable: a cause that may be gone (odometry back, the robot where it can be planned
  // from, a map that now shows a way): plan again from here after hold_recover_delay_s.
  const bool recoverable = hold_cause_ == HoldCause::kOdometryStale ||
                           hold_cause_ == HoldCause::kTrackingError ||
                           hold_cause_ == HoldCause::kReplanFailed;
  if (!recoverable || !goal_ || !odometry_fresh(now_ns) ||
      seconds_in_state(now_ns) < config_.hold_recover_delay_s) {
    return;
  }
  if (hold_recoveries_ < config_.max_hold_recoveries) {
    ++hold_recoveries_;
    request_plan(MissionState::kReplan, now_ns,
                 std::string("recovering from HOLD (") + to_string(hold_cause_) + ")");
  } else if (!no_retries_noted_) {
    no_retries_noted_ = true;
    set_reason(reason_ + "; no retries left");
  }
}

void MissionFsm::land_safely(int64_t now_ns, const std::string& why) {
  aborting_ = true;
  abort_reason_ = "mission ended: " + why;
  if (column_free(odom_->position_m)) {
    enter(MissionState::kLand, now_ns, "landing in place (free below): " + why);
    return;
  }
  // Back along the flown path to the newest breadcrumb that is free below.
  for (size_t i = breadcrumbs_.size(); i-- > 0;) {
    if (!column_free(breadcrumbs_[i])) continue;
    std::vector<Eigen::Vector3d> way{odom_->position_m};
    for (size_t k = breadcrumbs_.size(); k-- > i;) way.push_back(breadcrumbs_[k]);
    return_path_.emplace(std::move(way));
    manoeuvre_profile_ = {return_path_->length_m(), config_.return_speed_mps,
                          config_.return_acceleration_mps2};
    enter(MissionState::kFlyToLandingSpot, now_ns,
          "not free below " + point(odom_->position_m) + ": flying back " +
              num(return_path_->length_m()) + " m to land at " + point(breadcrumbs_[i]) + "; " +
              why);
    return;
  }
  hold(HoldCause::kNoLandingSpot, now_ns,
       "no landing spot free below here or along the flown path; hovering; " + why);
}

bool MissionFsm::column_free(const Eigen::Vector3d& top_m) const {
  if (!occupied_) return true;
  for (double z = top_m.z(); z > -config_.landing_column_step_m;
       z -= config_.landing_column_step_m) {
    if (occupied_(Eigen::Vector3d(top_m.x(), top_m.y(), std::max(z, 0.0)))) return false;
  }
  return true;
}

void MissionFsm::record_breadcrumb() {
  if (!in_air_ || !odom_ || state_ == MissionState::kFlyToLandingSpot ||
      odom_->position_m.z() < config_.airborne_z_m) {
    return;
  }
  if (!breadcrumbs_.empty() &&
      (odom_->position_m - breadcrumbs_.back()).norm() < config_.breadcrumb_spacing_m) {
    return;
  }
  if (breadcrumbs_.size() >= config_.max_breadcrumbs) breadcrumbs_.erase(breadcrumbs_.begin());
  breadcrumbs_.push_back(odom_->position_m);
}

bool MissionFsm::goal_on_ground() const {
  const double z_thr = trajectory_ ? trajectory_->z_threshold_m : config_.airborne_z_m;
  return goal_ && goal_->z() < z_thr;
}

bool MissionFsm::crawl_manoeuvre_possible(int64_t now_ns) const {
  return config_.turn_around_enabled && !in_air_ && goal_ && odom_ && goal_on_ground() &&
         odometry_fresh(now_ns) && morph_.configuration != MorphConfiguration::kFly &&
         morph_.configuration != MorphConfiguration::kMorphing;
}

bool MissionFsm::manoeuvre_free(const TurnAroundPath& path) const {
  if (!occupied_) return true;
  for (const Eigen::Vector2d& p : path.sample(config_.turn_around_check_spacing_m)) {
    if (occupied_(Eigen::Vector3d(p.x(), p.y(), odom_->position_m.z()))) return false;
  }
  return true;
}

void MissionFsm::start_manoeuvre(const TurnAroundPath& path, int64_t now_ns, std::string reason) {
  ++turn_arounds_;
  turn_around_ = path;
  manoeuvre_profile_ = {path.length_m(), config_.turn_around_speed_mps,
                        config_.turn_around_acceleration_mps2};
  enter(MissionState::kTurnAround, now_ns, std::move(reason));
}

bool MissionFsm::maybe_final_approach(int64_t now_ns, const std::string& why) {
  if (!(config_.final_approach_max_m > 0.0) || !crawl_manoeuvre_possible(now_ns) ||
      turn_arounds_ >= config_.max_turn_arounds) {
    return false;
  }
  const Pose2d pose{odom_->position_m.head<2>(), yaw_of(odom_->orientation)};
  const std::optional<TurnAroundPath> path = final_approach_path(
      pose, goal_->head<2>(), config_.turn_around_radius_m, config_.final_approach_max_m);
  if (!path || !manoeuvre_free(*path)) return false;
  start_manoeuvre(*path, now_ns,
                  why + "; final approach: goal " + point(*goal_) + " " +
                      num((goal_->head<2>() - pose.position_m).norm()) + " m ahead, arc R " +
                      num(path->radius_m) + " m (" + num(path->length_m()) + " m); turn-around " +
                      std::to_string(turn_arounds_ + 1) + " of " +
                      std::to_string(config_.max_turn_arounds));
  return true;
}

bool MissionFsm::maybe_take_off_to_replan(int64_t now_ns, const std::string& why) {
  if (in_air_ || !goal_ || !odom_ || !odometry_fresh(now_ns) || !last_failure_no_way_ ||
      takeoff_recoveries_ >= config_.max_takeoff_recoveries ||
      morph_.configuration == MorphConfiguration::kMorphing) {
    return false;
  }
  const Eigen::Vector3d top =
      odom_->position_m + Eigen::Vector3d(0.0, 0.0, config_.takeoff_height_m);
  if (!column_free(top)) return false;
  ++takeoff_recoveries_;
  enter(MissionState::kStopForTakeoff, now_ns,
        why + "; taking off here to plan from the air (take-off recovery " +
            std::to_string(takeoff_recoveries_) + " of " +
            std::to_string(config_.max_takeoff_recoveries) + ", column above free to " +
            num(top.z()) + " m)");
  return true;
}

bool MissionFsm::maybe_turn_around(int64_t now_ns, double trigger_m, const std::string& why) {
  turn_around_note_.clear();
  if (!crawl_manoeuvre_possible(now_ns)) return false;
  const Pose2d pose{odom_->position_m.head<2>(), yaw_of(odom_->orientation)};
  const TurnAroundConfig tc{config_.turn_around_radius_m, config_.turn_around_goal_distance_m,
                            trigger_m};
  if (!goal_needs_turn_around(pose, goal_->head<2>(), tc)) return false;
  const Eigen::Vector2d g = rotate_to_body(goal_->head<2>() - pose.position_m, pose.yaw_rad);
  const std::string where = "goal " + point(*goal_) + " is " + num(g.norm()) +
                            " m away at bearing " + num(std::atan2(g.y(), g.x()) * 180.0 / kPi) +
                            " deg, unreachable forward with R_min " +
                            num(config_.turn_around_radius_m) + " m";
  if (turn_arounds_ >= config_.max_turn_arounds) {
    // No attempts left: the caller retries/holds; retry_or_hold gives the goal up.
    turn_around_note_ = where + "; no turn-arounds left";
    return false;
  }
  std::string blocked;
  for (const TurnAroundPath& path : turn_around_candidates(pose, goal_->head<2>(), tc)) {
    const std::string side = path.direction > 0 ? "left" : "right";
    if (!manoeuvre_free(path)) {
      blocked += (blocked.empty() ? "" : ", ") + side;
      continue;
    }
    start_manoeuvre(path, now_ns,
                    why + (why.empty() ? "" : "; ") + where + ": " + side + " loop (straight " +
                        num(path.straight_m) + " m, arc " + num(path.arc_rad * 180.0 / kPi) +
                        " deg), goal then " + num(path.goal_distance_m) +
                        " m ahead; turn-around " + std::to_string(turn_arounds_ + 1) + " of " +
                        std::to_string(config_.max_turn_arounds));
    return true;
  }
  turn_around_note_ = where + "; turn-around blocked by the map (" + blocked + " loop)";
  return false;
}

void MissionFsm::enter(MissionState to, int64_t now_ns, std::string reason) {
  last_transition_ = {now_ns, state_, to, reason};
  if (log_.size() >= config_.max_transition_log) log_.erase(log_.begin());
  log_.push_back(last_transition_);
  state_ = to;
  state_entered_ns_ = now_ns;
  set_reason(std::move(reason));
  if (to != MissionState::kHold) hold_cause_ = HoldCause::kNone;
  if (to != MissionState::kCrawlTracking && to != MissionState::kFlyTracking) {
    tracking_error_m_ = 0.0;
  }
  if (to != MissionState::kPlanning && to != MissionState::kReplan) pending_request_id_ = 0;

  switch (to) {
    case MissionState::kTakeoff:
      // in_air_ turns true at the lift-off (step_takeoff_ramp): a HOLD before it is a ground
      // HOLD with the motors off, not a hover at ground level.
      breadcrumbs_.clear();  // the flown path starts with the climb above this point
      capture_hold_pose();
      // One odometry sample is too noisy a start (a 2 sigma sample looked like a lift-off):
      // the mean over the morph, when there was one.
      takeoff_start_z_m_ = ground_z_samples_ > 0 ? ground_z_sum_m_ / ground_z_samples_
                                                 : hold_position_m_.z();
      hold_position_m_.z() = takeoff_start_z_m_;
      takeoff_target_z_m_ = takeoff_start_z_m_ + config_.takeoff_height_m;
      takeoff_z_filtered_m_ = takeoff_start_z_m_;
      takeoff_climb_.reset();
      takeoff_climb_stamp_ns_ = odom_ ? odom_->stamp_ns : 0;
      takeoff_ref_z_m_ = takeoff_start_z_m_ + config_.takeoff_ref_lead_m;
      takeoff_lifted_ = false;
      takeoff_ramp_ns_ = now_ns;
      break;
    case MissionState::kHover:
      hold_position_m_.z() = takeoff_target_z_m_;  // xy and yaw from the take-off point
      hold_tracker_ = ActiveTracker::kAerial;
      break;
    case MissionState::kLand:
      if (last_transition_.from == MissionState::kStopForLanding) {
        hold_position_m_.z() = odom_ ? odom_->position_m.z() : hold_position_m_.z();  // x-y: junction
      } else {
        capture_hold_pose();
      }
      touchdown_since_ns_ = -1;
      break;
    case MissionState::kStopForLanding:
      hold_tracker_ = ActiveTracker::kAerial;  // position and yaw set by the caller
      break;
    case MissionState::kCrawlToFly:
      ground_z_sum_m_ = 0.0;
      ground_z_samples_ = 0;
      ++morph_issue_;
      morph_issued_ns_ = now_ns;
      break;
    case MissionState::kFlyToCrawl:
      ++morph_issue_;
      morph_issued_ns_ = now_ns;
      break;
    case MissionState::kFlyToLandingSpot:
      capture_hold_pose();  // yaw held during the flight back
      break;
    case MissionState::kTurnAround:
    case MissionState::kGoalFailed:
      capture_hold_pose();
      break;
    case MissionState::kPlanning:
    case MissionState::kReplan:
    case MissionState::kStopForTakeoff:
    case MissionState::kGoalReached:
    case MissionState::kHold:
      capture_hold_pose();
      break;
    default:
      break;
  }
}

void MissionFsm::hold(HoldCause cause, int64_t now_ns, std::string reason) {
  hold_reason_ = reason;
  no_retries_noted_ = false;
  enter(MissionState::kHold, now_ns, std::move(reason));
  hold_cause_ = cause;
  if (cause == HoldCause::kPlannerLost) {
    last_probe_ns_ = now_ns;  // first probe one period later
    first_probe_id_ = next_request_id_;
    last_probe_id_ = 0;
  }
}

void MissionFsm::request_plan(MissionState planning_state, int64_t now_ns, const std::string& why) {
  if (goal_refused_pending_) {  // a goal refused during the transition: the old goal is dropped
    goal_refused_pending_ = false;
    hold(HoldCause::kGoalRefused, now_ns, reason_ + " (" + why + ")");
    return;
  }
  if (goal_reached()) {
    enter(MissionState::kGoalReached, now_ns, "goal within tolerance (" + why + ")");
    return;
  }
  if (maybe_turn_around(now_ns, config_.turn_around_trigger_m, why)) return;
  planning_state_ = planning_state;
  enter(planning_state, now_ns, why);
  plan_attempts_ = 0;
  retry_due_ns_.reset();
  first_request_id_of_cycle_ = next_request_id_;
  send_request(now_ns);
}

PlanRequest MissionFsm::make_request(int64_t now_ns) {
  PlanRequest req;
  req.request_id = next_request_id_++;
  req.stamp_ns = now_ns;
  req.start_position_m = odom_->position_m;
  req.start_velocity_mps = odom_->velocity_mps;
  req.start_yaw_rad = yaw_of(odom_->orientation);
  req.start_in_air = in_air_;
  req.goal_m = *goal_;
  return req;
}

void MissionFsm::send_request(int64_t now_ns) {
  const PlanRequest req = make_request(now_ns);
  pending_request_id_ = req.request_id;
  request_sent_ns_ = now_ns;
  ++plan_attempts_;
  request_to_emit_ = req;
}

void MissionFsm::retry_or_hold(HoldCause cause, int64_t now_ns, const std::string& what) {
  const std::string note = turn_around_note_.empty() ? "" : "; " + turn_around_note_;
  if (plan_attempts_ <= config_.max_plan_retries && odometry_fresh(now_ns)) {
    set_reason(what + note + fmt("; retry %.0f of %.0f", plan_attempts_, config_.max_plan_retries));
    if (cause == HoldCause::kPlannerFailure && config_.plan_retry_delay_s > 0.0) {
      retry_due_ns_ = now_ns + static_cast<int64_t>(config_.plan_retry_delay_s * 1e9);
    } else {
      send_request(now_ns);
    }
    return;
  }
  const std::string final_what = what + note + fmt(" (after %.0f attempts)", plan_attempts_);
  if (!in_air_ && turn_arounds_ > 0 && !turn_around_note_.empty()) {
    // Turn-arounds used up and the goal is still behind/unreachable: give it up, stopped.
    enter(MissionState::kGoalFailed, now_ns,
          "goal unreachable on the ground after " + std::to_string(turn_arounds_) +
              " turn-around(s): " + final_what);
    return;
  }
  if (cause == HoldCause::kPlannerFailure && maybe_take_off_to_replan(now_ns, final_what)) return;
  hold(cause, now_ns, final_what);
}

std::string MissionFsm::trajectory_problem(const HybridTrajectory& traj, int64_t now_ns) const {
  if (traj.spline.empty() || !(traj.spline.duration_s() > 0.0)) return "empty trajectory";
  if (!std::isfinite(traj.z_threshold_m)) return "non-finite z threshold";
  if (!odom_) return "no odometry to check the trajectory start";
  const double t = ns_to_seconds(now_ns - traj.start_time_ns);
  const double dist = (traj.spline.position(t) - odom_->position_m).norm();
  const double limit =
      in_air_ ? config_.max_tracking_error_air_m : config_.max_tracking_error_ground_m;
  if (t > traj.spline.duration_s()) {
    return fmt("trajectory already ended %.2f s ago", t - traj.spline.duration_s());
  }
  if (dist > limit) {
    return fmt("trajectory starts %.2f m from the robot (limit %.2f m)", dist, limit);
  }
  return {};
}

void MissionFsm::follow_replan(const HybridTrajectory& traj, int64_t now_ns) {
  const std::string problem = trajectory_problem(traj, now_ns);
  if (!problem.empty()) {
    // The current trajectory is the one the new map blocks: stop (or hover) and plan again.
    ++rejected_inputs_;
    hold(HoldCause::kReplanFailed, now_ns, "re-planned trajectory refused: " + problem);
    return;
  }
  ++replans_followed_;
  if (setpoint_in_air(traj, now_ns) != setpoint_in_air(*trajectory_, now_ns)) {
    accept_trajectory(traj, now_ns);  // the mode changes here: the transition rules apply
    return;
  }
  trajectory_ = traj;  // same mode: tracking goes on, on the new route
  set_reason(fmt("re-planned trajectory followed (%d so far)", replans_followed_));
}

void MissionFsm::accept_trajectory(HybridTrajectory trajectory, int64_t now_ns) {
  trajectory_ = std::move(trajectory);
  yaw_hold_rad_ = yaw_of(odom_->orientation);
  if (setpoint_in_air(*trajectory_, now_ns)) {
    if (in_air_) {
      enter(MissionState::kFlyTracking, now_ns, "trajectory accepted (air)");
    } else {
      enter(MissionState::kStopForTakeoff, now_ns, "trajectory starts in the air: take off first");
    }
  } else if (in_air_) {
    hold_position_m_ = odom_->position_m;
    hold_yaw_rad_ = yaw_of(odom_->orientation);
    enter(MissionState::kStopForLanding, now_ns, "trajectory starts on the ground: land first");
  } else if (morph_.configuration == MorphConfiguration::kFly ||
             morph_.configuration == MorphConfiguration::kMorphing) {
    enter(MissionState::kFlyToCrawl, now_ns, "trajectory starts on the ground: morph to CRAWL");
  } else {
    enter(MissionState::kCrawlTracking, now_ns, "trajectory accepted (ground)");
  }
}

bool MissionFsm::odometry_fresh(int64_t now_ns) const {
  return odom_ && ns_to_seconds(now_ns - odom_->stamp_ns) <= config_.odom_timeout_s;
}

bool MissionFsm::goal_reached() const {
  if (!goal_ || !odom_) return false;
  const Eigen::Vector3d d = *goal_ - odom_->position_m;
  return d.head<2>().norm() <= config_.goal_tolerance_m &&
         std::abs(d.z()) <= config_.goal_height_tolerance_m;
}

double MissionFsm::seconds_in_state(int64_t now_ns) const {
  return ns_to_seconds(now_ns - state_entered_ns_);
}

std::optional<double> MissionFsm::ground_route_heading(const HybridTrajectory& traj,
                                                       double t_s) const {
  const double reach_m = config_.land_facing_ground_route_m;
  if (!(reach_m > 0.0)) return std::nullopt;
  const Eigen::Vector3d junction = traj.spline.position(t_s);
  constexpr double kStepS = 0.05;
  for (double u = t_s; u <= traj.spline.duration_s(); u += kStepS) {
    const Eigen::Vector3d p = traj.spline.position(u);
    if (p.z() >= traj.z_threshold_m) continue;  // still the descent
    const Eigen::Vector2d d = (p - junction).head<2>();
    if (d.norm() >= reach_m) return std::atan2(d.y(), d.x());
  }
  return std::nullopt;  // the ground part ends within reach_m: keep the yaw
}

double MissionFsm::trajectory_time_s(int64_t now_ns) const {
  return trajectory_ ? ns_to_seconds(now_ns - trajectory_->start_time_ns) : 0.0;
}

void MissionFsm::capture_hold_pose() {
  if (odom_) {
    hold_position_m_ = odom_->position_m;
    hold_yaw_rad_ = yaw_of(odom_->orientation);
  }
  if (in_air_) {
    hold_tracker_ = ActiveTracker::kAerial;
  } else if (morph_.configuration == MorphConfiguration::kCrawl ||
             morph_.configuration == MorphConfiguration::kUnknown) {
    hold_tracker_ = ActiveTracker::kGround;
  } else {
    hold_tracker_ = ActiveTracker::kNone;  // partly or fully unfolded on the ground: motors off
  }
}

Outputs MissionFsm::make_outputs(int64_t now_ns) {
  Outputs out;
  out.morph_command_issue = morph_issue_;
  auto hold_outputs = [&]() {
    out.active_tracker = hold_tracker_;
    if (hold_tracker_ == ActiveTracker::kGround) {
      out.ground.position_m = hold_position_m_;
      out.ground.yaw_rad = hold_yaw_rad_;
    } else if (hold_tracker_ == ActiveTracker::kAerial) {
      out.aerial.position_m = hold_position_m_;
      out.aerial.yaw_rad = hold_yaw_rad_;
    }
  };
  const double in_state_s = seconds_in_state(now_ns);
  switch (state_) {
    case MissionState::kIdle:
      break;
    case MissionState::kCrawlTracking:
    case MissionState::kTurnAround:
      out.active_tracker = ActiveTracker::kGround;
      out.ground = ground_sp_;
      break;
    case MissionState::kFlyTracking:
    case MissionState::kFlyToLandingSpot:
      out.active_tracker = ActiveTracker::kAerial;
      out.aerial = aerial_sp_;
      break;
    case MissionState::kCrawlToFly:
      out.morph_command = MorphCommand::kFly;
      break;
    case MissionState::kFlyToCrawl:
      out.morph_command = MorphCommand::kCrawl;
      break;
    case MissionState::kTakeoff: {
      const bool climbing = takeoff_lifted_ && takeoff_ref_z_m_ < takeoff_target_z_m_;
      out.active_tracker = ActiveTracker::kAerial;
      out.aerial.position_m = hold_position_m_;
      out.aerial.position_m.z() = takeoff_ref_z_m_;
      out.aerial.velocity_mps.z() = climbing ? config_.takeoff_speed_mps : 0.0;
      out.aerial.yaw_rad = hold_yaw_rad_;
      out.aerial.liftoff_spool = !takeoff_lifted_;
      break;
    }
    case MissionState::kLand: {
      const double z_ramp = hold_position_m_.z() - config_.land_speed_mps * in_state_s;
      const double z_floor = odom_ ? odom_->position_m.z() - config_.land_ref_undershoot_m : z_ramp;
      out.active_tracker = ActiveTracker::kAerial;
      out.aerial.position_m = hold_position_m_;
      out.aerial.position_m.z() = std::max(z_ramp, z_floor);
      out.aerial.velocity_mps.z() = z_ramp > z_floor ? -config_.land_speed_mps : 0.0;
      out.aerial.yaw_rad = hold_yaw_rad_;
      break;
    }
    case MissionState::kPlanning:
    case MissionState::kReplan:
    case MissionState::kStopForTakeoff:
    case MissionState::kHover:
    case MissionState::kGoalReached:
    case MissionState::kHold:
    case MissionState::kStopForLanding:
    case MissionState::kGoalFailed:
      hold_outputs();
      break;
  }
  out.plan_request = request_to_emit_;

  Status& st = out.status;
  st.state = state_;
  st.has_goal = goal_.has_value();
  if (goal_) st.goal_m = *goal_;
  if (goal_ && odom_) st.distance_to_go_m = (*goal_ - odom_->position_m).norm();
  st.tracking_error_m = tracking_error_m_;
  st.last_transition = last_transition_;
  st.reason = reason_;
  st.reason_seq = reason_seq_;
  st.turn_arounds = turn_arounds_;
  st.hold_cause = hold_cause_;
  st.last_goal_result = last_goal_result_;
  st.pending_request_id = pending_request_id_;
  st.plan_attempts = plan_attempts_;
  st.hold_recoveries = hold_recoveries_;
  st.in_air = in_air_;
  st.morph = morph_.configuration;
  st.odometry_age_s = odom_ ? ns_to_seconds(now_ns - odom_->stamp_ns) : -1.0;
  st.rejected_inputs = rejected_inputs_;
  return out;
}

void MissionFsm::set_reason(std::string reason) {
  reason_ = std::move(reason);
  ++reason_seq_;
}

}  // namespace hyfcq::mode_manager
