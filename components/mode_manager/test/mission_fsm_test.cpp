#include "hyfcq/mode_manager/mission_fsm.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

#include "hyfcq/common/attitude.hpp"
#include "hyfcq/common/units.hpp"

namespace hyfcq::mode_manager {
namespace {

constexpr double kZThreshold = 0.2;

/// Straight-line polyline through `waypoints`, resampled every spacing_m, used as B-spline
/// control points with knot span knot_s (speed spacing/knot). The ends are repeated so the
/// trajectory starts and ends exactly at the waypoints, at rest.
HybridTrajectory make_trajectory(const std::vector<Eigen::Vector3d>& waypoints, int64_t start_ns,
                                 double spacing_m = 0.1, double knot_s = 0.2) {
  std::vector<Eigen::Vector3d> ctrl(3, waypoints.front());
  for (size_t i = 1; i < waypoints.size(); ++i) {
    const Eigen::Vector3d a = waypoints[i - 1], b = waypoints[i];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing_m)));
    for (int k = 1; k <= n; ++k) ctrl.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  ctrl.push_back(waypoints.back());
  ctrl.push_back(waypoints.back());
  HybridTrajectory traj;
  traj.start_time_ns = start_ns;
  traj.spline = UniformBspline(ctrl, knot_s);
  traj.z_threshold_m = kZThreshold;
  traj.classify_segments();
  return traj;
}

/// A scripted world around the FSM: a perfect-follower robot (odometry = the active setpoint,
/// ground clamped at z = 0), a morph servo that takes morph_duration_s, and a planner that
/// answers each request after planner_delay_s with whatever `planner` returns.
struct World {
  using PlannerFn =
      std::function<std::optional<TrajectoryUpdate>(const PlanRequest&, int /*index*/)>;

  explicit World(Config cfg = Config{}) : fsm(cfg) {}

  MissionFsm fsm;
  int64_t now_ns{0};
  double dt_s{0.02};
  Odometry robot;
  Odometry last_published;
  bool publish_odometry{true};
  MorphState morph{MorphConfiguration::kCrawl, 0.0};
  MorphCommand morph_target{MorphCommand::kNone};
  double morph_elapsed_s{0.0};
  double morph_duration_s{1.5};
  double morph_stuck_at{-1.0};  ///< ≥ 0: the servo stalls at this progress
  int refuse_morph_commands{0};  ///< the first this many commands of each target are refused
  int refused_of_target{0};
  int morph_commands_sent{0};
  MorphCommand last_sent_command{MorphCommand::kNone};
  uint32_t last_sent_issue{0};
  PlannerFn planner;
  double planner_delay_s{0.2};
  std::string failure_reason{"no path found"};  ///< of a failed plan ("no path found": no_way)
  std::optional<bool> planner_alive;  ///< sent (once) with the next step
  std::optional<bool> autopilot_landed;  ///< the bridge's "landed", sent with every step if set
  std::deque<std::pair<int64_t, TrajectoryUpdate>> pending_trajectories;
  std::deque<std::pair<int64_t, PlannerReply>> pending_replies;
  std::vector<PlanRequest> requests;
  Outputs out;
  std::vector<ActiveTracker> trackers_seen;
  bool ignore_ground_setpoints{false};  ///< a robot that does not move on the ground
  int64_t aerial_on_ground_until_ns{-1};  ///< the aerial robot stays at z = 0 until then
  double aerial_max_climb_mps{std::numeric_limits<double>::infinity()};  ///< climb-rate limit

  Outputs step(std::optional<Eigen::Vector3d> goal = std::nullopt) {
    now_ns += static_cast<int64_t>(dt_s * kNsPerS);
    Inputs in;
    in.goal_m = goal;
    if (publish_odometry) {
      robot.stamp_ns = now_ns;
      in.odometry = robot;
      last_published = robot;
    }
    in.morph = morph;
    in.planner_alive = std::exchange(planner_alive, std::nullopt);
    in.autopilot_landed = autopilot_landed;
    if (!pending_trajectories.empty() && pending_trajectories.front().first <= now_ns) {
      in.trajectory = pending_trajectories.front().second;
      pending_trajectories.pop_front();
    }
    if (!pending_replies.empty() && pending_replies.front().first <= now_ns) {
      in.planner_reply = pending_replies.front().second;
      pending_replies.pop_front();
    }
    out = fsm.update(in, now_ns);
    apply(out);
    return out;
  }

  void apply(const Outputs& o) {
    if (trackers_seen.empty() || trackers_seen.back() != o.active_tracker) {
      trackers_seen.push_back(o.active_tracker);
    }
    if (o.active_tracker == ActiveTracker::kGround && ignore_ground_setpoints) {
      robot.velocity_mps.setZero();
    } else if (o.active_tracker == ActiveTracker::kGround) {
      robot.position_m = {o.ground.position_m.x(), o.ground.position_m.y(), 0.0};
      robot.velocity_mps = {o.ground.velocity_mps.x(), o.ground.velocity_mps.y(), 0.0};
      robot.orientation = Eigen::AngleAxisd(o.ground.yaw_rad, Eigen::Vector3d::UnitZ());
    } else if (o.active_tracker == ActiveTracker::kAerial) {
      const double z_before = robot.position_m.z();
      robot.position_m = o.aerial.position_m;
      robot.velocity_mps = o.aerial.velocity_mps;
      if (now_ns < aerial_on_ground_until_ns) {
        robot.position_m.z() = 0.0;
      } else if (robot.position_m.z() > z_before + aerial_max_climb_mps * dt_s) {
        robot.position_m.z() = z_before + aerial_max_climb_mps * dt_s;
        robot.velocity_mps.z() = aerial_max_climb_mps;
      }
      if (robot.position_m.z() <= 0.0) {
        robot.position_m.z() = 0.0;
        robot.velocity_mps.z() = 0.0;
      }
      robot.orientation = Eigen::AngleAxisd(o.aerial.yaw_rad, Eigen::Vector3d::UnitZ());
    } else {
      robot.velocity_mps.setZero();
    }
    // Morph servo. A command goes out when it or its issue number changes (as the component
    // publishes it); the first refuse_morph_commands of each new target are refused (as the
    // bridge does while it still thinks the vehicle is airborne).
    if (o.morph_command == MorphCommand::kNone) {
      last_sent_command = MorphCommand::kNone;
    } else if (o.morph_command != last_sent_command || o.morph_command_issue != last_sent_issue) {
      if (o.morph_command != last_sent_command) refused_of_target = 0;
      last_sent_command = o.morph_command;
      last_sent_issue = o.morph_command_issue;
      ++morph_commands_sent;
      if (refused_of_target < refuse_morph_commands) {
        ++refused_of_target;
      } else if (o.morph_command != morph_target) {
        morph_target = o.morph_command;
        morph_elapsed_s = 0.0;
      }
    }
    const bool done =
        (morph_target == MorphCommand::kFly && morph.configuration == MorphConfiguration::kFly) ||
        (morph_target == MorphCommand::kCrawl && morph.configuration == MorphConfiguration::kCrawl);
    if (morph_target != MorphCommand::kNone && !done) {
      morph_elapsed_s += dt_s;
      double progress = std::min(1.0, morph_elapsed_s / morph_duration_s);
      if (morph_stuck_at >= 0.0) progress = std::min(progress, morph_stuck_at);
      if (progress >= 1.0) {
        morph = {morph_target == MorphCommand::kFly ? MorphConfiguration::kFly
                                                    : MorphConfiguration::kCrawl,
                 1.0};
      } else {
        morph = {MorphConfiguration::kMorphing, progress};
      }
    }
    // Planner.
    if (o.plan_request) {
      requests.push_back(*o.plan_request);
      if (planner) {
        const int64_t due = now_ns + static_cast<int64_t>(planner_delay_s * kNsPerS);
        if (auto traj = planner(*o.plan_request, static_cast<int>(requests.size()) - 1)) {
          pending_replies.push_back({due, {o.plan_request->request_id, true, ""}});
          pending_trajectories.push_back({due, std::move(*traj)});
        } else {
          pending_replies.push_back({due,
                                     {o.plan_request->request_id, false, failure_reason,
                                      failure_reason == "no path found"}});
        }
      }
    }
  }

  /// One step without a goal (the FSM sees the robot first), then one with `goal`.
  void send_goal(const Eigen::Vector3d& goal) {
    step();
    step(goal);
  }

  /// Steps until the predicate holds or max_s elapses; returns whether it held.
  bool run_until(const std::function<bool()>& done, double max_s) {
    const int64_t end = now_ns + static_cast<int64_t>(max_s * kNsPerS);
    while (now_ns < end) {
      step();
      if (done()) return true;
    }
    return false;
  }
  bool run_until_state(MissionState s, double max_s) {
    return run_until([&] { return fsm.state() == s; }, max_s);
  }
  void run_for(double s) {
    run_until([] { return false; }, s);
  }

  std::vector<MissionState> visited() const {
    std::vector<MissionState> v;
    for (const Transition& t : fsm.transitions()) v.push_back(t.to);
    return v;
  }
};

/// Planner that returns a straight ground line from the request start to the goal.
std::optional<TrajectoryUpdate> straight_planner(const PlanRequest& r, int) {
  return TrajectoryUpdate{r.request_id,
                          make_trajectory({r.start_position_m, r.goal_m}, r.stamp_ns)};
}

/// Gives `w` the straight planner and sends it `goal_m`.
void start_straight(World& w, const Eigen::Vector3d& goal_m) {
  w.planner = straight_planner;
  w.send_goal(goal_m);
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

/// How a test brings the FSM into a tracking state: planner, goal, state, longest wait.
struct Approach {
  World::PlannerFn planner;
  Eigen::Vector3d goal_m;
  MissionState tracking;
  double max_wait_s;
};

/// Straight ground lines to a goal 4 m ahead: CRAWL_TRACKING within 1 s.
const Approach kCrawlApproach{straight_planner, {4.0, 0.0, 0.0}, MissionState::kCrawlTracking, 1.0};

/// Gives `w` the planner and goal of `approach`, steps until its tracking state (at most
/// max_wait_s), then `tracked_s` more; false if the tracking did not start.
bool reach_tracking(World& w, const Approach& approach, double tracked_s = 0.0) {
  w.planner = approach.planner;
  w.send_goal(approach.goal_m);
  if (!w.run_until_state(approach.tracking, approach.max_wait_s)) return false;
  w.run_for(tracked_s);
  return true;
}

// ---- Config and goals ------------------------------------------------------------------------

TEST(MissionFsm, RejectsInvalidConfig) {
  Config c;
  c.odom_timeout_s = 0.0;
  EXPECT_THROW(MissionFsm{c}, std::invalid_argument);
  c = Config{};
  c.bounds_min_m.x() = 100.0;
  EXPECT_THROW(MissionFsm{c}, std::invalid_argument);
  EXPECT_TRUE(Config{}.validate().empty());
}

TEST(MissionFsm, StartsIdleWithNoTracker) {
  World w;
  w.step();
  EXPECT_EQ(w.out.status.state, MissionState::kIdle);
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kNone);
  EXPECT_EQ(w.out.morph_command, MorphCommand::kNone);
  EXPECT_FALSE(w.out.plan_request.has_value());
}

TEST(MissionFsm, NanGoalIsRefused) {
  World w;
  w.send_goal(Eigen::Vector3d(1.0, std::numeric_limits<double>::quiet_NaN(), 0.0));
  EXPECT_EQ(w.out.status.state, MissionState::kIdle);
  EXPECT_EQ(w.out.status.last_goal_result, GoalResult::kRefusedNonFinite);
  EXPECT_TRUE(contains(w.out.status.reason, "goal refused"));
  EXPECT_FALSE(w.out.status.has_goal);
  EXPECT_FALSE(w.out.plan_request.has_value());
  EXPECT_TRUE(w.fsm.transitions().empty());
}

TEST(MissionFsm, GoalOutsideBoundsOrInObstacleIsRefused) {
  World w;
  w.fsm.set_occupancy_check([](const Eigen::Vector3d& p) {
    return (p - Eigen::Vector3d(5.0, 5.0, 0.0)).cwiseAbs().maxCoeff() < 0.5;  // a 1 m box
  });
  w.send_goal(Eigen::Vector3d(100.0, 0.0, 0.0));
  EXPECT_EQ(w.out.status.last_goal_result, GoalResult::kRefusedOutOfBounds);
  EXPECT_TRUE(contains(w.out.status.reason, "outside the mission bounds"));
  w.step(Eigen::Vector3d(5.2, 4.9, 0.0));
  EXPECT_EQ(w.out.status.last_goal_result, GoalResult::kRefusedOccupied);
  EXPECT_TRUE(contains(w.out.status.reason, "inside an obstacle"));
  EXPECT_EQ(w.out.status.state, MissionState::kIdle);
  EXPECT_TRUE(w.requests.empty());
  w.step(Eigen::Vector3d(6.0, 5.0, 0.0));  // just beside the box: accepted
  EXPECT_EQ(w.out.status.last_goal_result, GoalResult::kAccepted);
  EXPECT_EQ(w.out.status.state, MissionState::kPlanning);
}

TEST(MissionFsm, GoalWithoutOdometryIsRefused) {
  World w;
  w.publish_odometry = false;
  w.step(Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(w.out.status.last_goal_result, GoalResult::kRefusedNoOdometry);
  EXPECT_EQ(w.out.status.state, MissionState::kIdle);
  EXPECT_DOUBLE_EQ(w.out.status.odometry_age_s, -1.0);
}

// ---- Nominal runs ----------------------------------------------------------------------------

TEST(MissionFsm, GroundOnlyRunReachesGoal) {
  World w;
  start_straight(w, Eigen::Vector3d(3.0, 0.0, 0.0));
  ASSERT_EQ(w.out.status.state, MissionState::kPlanning);
  ASSERT_TRUE(w.out.plan_request.has_value());
  const PlanRequest req = *w.out.plan_request;
  EXPECT_EQ(req.request_id, 1u);
  EXPECT_TRUE(req.goal_m.isApprox(Eigen::Vector3d(3.0, 0.0, 0.0)));
  EXPECT_TRUE(req.start_position_m.isZero());
  EXPECT_FALSE(req.start_in_air);
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kGround);  // holding while planning
  EXPECT_TRUE(w.out.ground.velocity_mps.isZero());

  ASSERT_TRUE(w.run_until_state(MissionState::kCrawlTracking, 1.0));
  w.run_for(2.0);
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kGround);
  EXPECT_NEAR(w.out.ground.velocity_mps.x(), 0.5, 0.05);  // 0.1 m per 0.2 s knot
  EXPECT_NEAR(w.out.ground.yaw_rad, 0.0, 1e-9);
  EXPECT_LT(w.out.status.distance_to_go_m, 3.0);
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 10.0));
  EXPECT_EQ(w.visited(),
            (std::vector<MissionState>{MissionState::kPlanning, MissionState::kCrawlTracking,
                                       MissionState::kGoalReached}));
  EXPECT_LT(w.out.status.distance_to_go_m, w.fsm.config().goal_tolerance_m);
  w.step();
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kGround);  // parked with zero velocity
  EXPECT_TRUE(w.out.ground.velocity_mps.isZero());
  EXPECT_EQ(w.requests.size(), 1u);
  for (ActiveTracker t : w.trackers_seen) EXPECT_NE(t, ActiveTracker::kAerial);
}

/// Route over a wall: ground to x = 2, climb to 1 m, fly to x = 4, descend, ground to x = 6.
/// Each request gets the remaining part of the route from its start state.
std::optional<TrajectoryUpdate> hybrid_planner(const PlanRequest& r, int index) {
  const Eigen::Vector3d s = r.start_position_m;
  std::vector<Eigen::Vector3d> pts{s};
  if (index == 0) {
    pts.insert(pts.end(),
               {{2.0, 0.0, 0.0}, {2.5, 0.0, 1.0}, {4.0, 0.0, 1.0}, {4.5, 0.0, 0.0}, r.goal_m});
  } else if (r.start_in_air) {
    pts.insert(pts.end(), {{s.x() + 0.5, 0.0, 1.0}, {4.0, 0.0, 1.0}, {4.5, 0.0, 0.0}, r.goal_m});
  } else {
    pts.push_back(r.goal_m);
  }
  return TrajectoryUpdate{r.request_id, make_trajectory(pts, r.stamp_ns)};
}

/// The route over the wall to x = 6 m: FLY_TRACKING within 30 s.
const Approach kFlightApproach{hybrid_planner, {6.0, 0.0, 0.0}, MissionState::kFlyTracking, 30.0};

TEST(MissionFsm, GroundAirGroundRunPassesEveryState) {
  World w;
  w.planner = hybrid_planner;
  w.send_goal(Eigen::Vector3d(6.0, 0.0, 0.0));
  std::vector<MissionState> states_with_aerial;
  bool saw_fly_command = false, saw_crawl_command = false, saw_takeoff_climb = false;
  double max_z = 0.0;
  const bool reached = w.run_until(
      [&] {
        if (w.out.morph_command == MorphCommand::kFly) saw_fly_command = true;
        if (w.out.morph_command == MorphCommand::kCrawl) saw_crawl_command = true;
        if (w.out.status.state == MissionState::kTakeoff && w.out.aerial.velocity_mps.z() > 0.0) {
          saw_takeoff_climb = true;
        }
        if (w.out.active_tracker == ActiveTracker::kAerial) {
          EXPECT_GE(w.out.aerial.position_m.z(), -0.31);
        }
        max_z = std::max(max_z, w.robot.position_m.z());
        return w.fsm.state() == MissionState::kGoalReached;
      },
      60.0);
  ASSERT_TRUE(reached) << "stuck in " << to_string(w.fsm.state()) << ": " << w.out.status.reason;
  const std::vector<MissionState> expected{
      MissionState::kPlanning,   MissionState::kCrawlTracking, MissionState::kStopForTakeoff,
      MissionState::kCrawlToFly, MissionState::kTakeoff,       MissionState::kHover,
      MissionState::kReplan,     MissionState::kFlyTracking,   MissionState::kStopForLanding,
      MissionState::kLand,       MissionState::kFlyToCrawl,    MissionState::kReplan,
      MissionState::kCrawlTracking, MissionState::kGoalReached};
  std::vector<std::string> names;
  for (MissionState s : w.visited()) names.push_back(to_string(s));
  EXPECT_EQ(w.visited(), expected) << ::testing::PrintToString(names);
  EXPECT_TRUE(saw_fly_command);
  EXPECT_TRUE(saw_crawl_command);
  EXPECT_TRUE(saw_takeoff_climb);
  EXPECT_NEAR(max_z, 1.0, 0.05);  // take-off height above the ground
  EXPECT_EQ(w.trackers_seen,
            (std::vector<ActiveTracker>{ActiveTracker::kNone, ActiveTracker::kGround,
                                        ActiveTracker::kNone,    // CRAWL_TO_FLY
                                        ActiveTracker::kAerial,  // TAKEOFF … LAND
                                        ActiveTracker::kNone,    // FLY_TO_CRAWL
                                        ActiveTracker::kGround}));
  ASSERT_EQ(w.requests.size(), 3u);
  EXPECT_FALSE(w.requests[0].start_in_air);
  EXPECT_TRUE(w.requests[1].start_in_air);
  EXPECT_NEAR(w.requests[1].start_position_m.z(), 1.0, 0.1);
  EXPECT_FALSE(w.requests[2].start_in_air);
  EXPECT_LT(w.requests[0].request_id, w.requests[1].request_id);
  EXPECT_FALSE(w.out.status.in_air);
  // The ground→air junction was detected on the ground, before the climb.
  for (const Transition& t : w.fsm.transitions()) {
    if (t.to == MissionState::kStopForTakeoff) {
      EXPECT_TRUE(contains(t.reason, "ground-air junction"));
    }
    if (t.to == MissionState::kStopForLanding) {
      EXPECT_TRUE(contains(t.reason, "air-ground junction"));
    }
    if (t.to == MissionState::kLand) {
      EXPECT_TRUE(contains(t.reason, "braked at the air-ground junction")) << t.reason;
    }
    if (t.to == MissionState::kFlyToCrawl) {
      EXPECT_TRUE(contains(t.reason, "touchdown"));
    }
  }
}

TEST(MissionFsm, TrackerFollowsSetpointHeightDuringFlight) {
  World w;
  ASSERT_TRUE(reach_tracking(w, kFlightApproach, 0.5));
  ASSERT_EQ(w.fsm.state(), MissionState::kFlyTracking);
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kAerial);
  EXPECT_GE(w.out.aerial.position_m.z(), kZThreshold);
  EXPECT_TRUE(w.out.status.in_air);
}

// ---- Failsafes -------------------------------------------------------------------------------

TEST(MissionFsm, StaleOdometryHoldsThenRecovers) {
  World w;
  ASSERT_TRUE(reach_tracking(w, kCrawlApproach, 1.0));
  w.publish_odometry = false;
  const Eigen::Vector3d last_position = w.last_published.position_m;
  ASSERT_TRUE(w.run_until_state(MissionState::kHold, 1.0));
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kOdometryStale);
  EXPECT_TRUE(contains(w.out.status.reason, "odometry stale"));
  EXPECT_GT(w.out.status.odometry_age_s, 0.5);
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kGround);
  EXPECT_TRUE(w.out.ground.velocity_mps.isZero());  // stop on the ground
  EXPECT_TRUE(w.out.ground.position_m.isApprox(last_position));
  w.run_for(2.0);
  EXPECT_EQ(w.fsm.state(), MissionState::kHold);  // no recovery while blind
  w.publish_odometry = true;
  ASSERT_TRUE(w.run_until_state(MissionState::kReplan, 2.0));
  EXPECT_EQ(w.out.status.hold_recoveries, 1);
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 15.0));
  EXPECT_EQ(w.requests.size(), 2u);
}

TEST(MissionFsm, StaleOdometryInAirHovers) {
  World w;
  ASSERT_TRUE(reach_tracking(w, kFlightApproach, 0.3));
  w.publish_odometry = false;
  ASSERT_TRUE(w.run_until_state(MissionState::kHold, 1.0));
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kAerial);
  EXPECT_GE(w.out.aerial.position_m.z(), kZThreshold);
  EXPECT_TRUE(w.out.aerial.velocity_mps.isZero());
}

TEST(MissionFsm, PlannerLostWhileCrawlingStopsThenReplansWhenAlive) {
  World w;
  ASSERT_TRUE(reach_tracking(w, kCrawlApproach, 1.0));
  const double x_lost = w.robot.position_m.x();
  w.planner_alive = false;
  w.step();
  EXPECT_EQ(w.out.status.state, MissionState::kHold);
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kPlannerLost);
  EXPECT_TRUE(contains(w.out.status.reason, "planner lost")) << w.out.status.reason;
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kGround);
  EXPECT_TRUE(w.out.ground.velocity_mps.isZero());
  // Stays held (no re-plan, no recovery budget used; only the 1 Hz probes) while it is gone.
  const size_t requests = w.requests.size();
  w.run_for(5.0);
  EXPECT_EQ(w.fsm.state(), MissionState::kHold);
  EXPECT_GE(w.requests.size(), requests + 4);
  EXPECT_LE(w.requests.size(), requests + 5);
  EXPECT_NEAR(w.robot.position_m.x(), x_lost, 0.05);
  // Alive again: re-plan from the held position and finish.
  w.planner_alive = true;
  ASSERT_TRUE(w.run_until_state(MissionState::kReplan, 2.0));
  EXPECT_TRUE(contains(w.out.status.reason, "planner alive again")) << w.out.status.reason;
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 20.0));
  EXPECT_EQ(w.out.status.hold_recoveries, 0);
}

TEST(MissionFsm, PlannerLostInFlightHovers) {
  World w;
  ASSERT_TRUE(reach_tracking(w, kFlightApproach, 0.3));
  w.planner_alive = false;
  w.step();
  ASSERT_EQ(w.out.status.state, MissionState::kHold);
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kAerial);
  EXPECT_GE(w.out.aerial.position_m.z(), kZThreshold);
  EXPECT_TRUE(w.out.aerial.velocity_mps.isZero());
  w.run_for(2.0);
  w.planner_alive = true;
  ASSERT_TRUE(w.run_until_state(MissionState::kReplan, 2.0));
  EXPECT_TRUE(w.requests.back().start_in_air);
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 40.0));
}

TEST(MissionFsm, PlannerLostHoldProbesAndWaitsForTheRestartedPlanner) {
  World w;
  ASSERT_TRUE(reach_tracking(w, kCrawlApproach));
  w.planner_alive = false;
  w.step();
  ASSERT_EQ(w.fsm.state(), MissionState::kHold);
  const size_t before = w.requests.size();
  w.run_for(3.1);  // probes at 1, 2, 3 s; their answers are neither plans nor refusals
  EXPECT_EQ(w.requests.size(), before + 3);
  EXPECT_EQ(w.fsm.state(), MissionState::kHold);
  EXPECT_EQ(w.out.status.rejected_inputs, 0u);
  // Alive again (a probe was answered): REPLAN only hold_recover_delay_s later.
  w.planner_alive = true;
  w.run_for(0.5);
  EXPECT_EQ(w.fsm.state(), MissionState::kHold);
  ASSERT_TRUE(w.run_until_state(MissionState::kReplan, 1.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 20.0));
}

TEST(MissionFsm, PlannerLostIsIgnoredWhenConfiguredSo) {
  Config c;
  c.hold_on_planner_lost = false;
  World w(c);
  start_straight(w, Eigen::Vector3d(3.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kCrawlTracking, 1.0));
  w.planner_alive = false;
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 20.0));
}

TEST(MissionFsm, RestartedInTheAirRebuildsFromMorphStateAndHeight) {
  // A fresh FSM (a restarted mode manager) finds the vehicle hovering, unfolded, at 1 m.
  World w;
  w.planner = hybrid_planner;
  w.robot.position_m = {3.0, 0.0, 1.0};
  w.morph = {MorphConfiguration::kFly, 1.0};
  w.fsm.set_first_request_id(5000);
  w.send_goal(Eigen::Vector3d(6.0, 0.0, 0.0));
  ASSERT_EQ(w.out.status.state, MissionState::kPlanning);
  ASSERT_TRUE(w.out.plan_request.has_value());
  EXPECT_EQ(w.out.plan_request->request_id, 5000u);
  EXPECT_TRUE(w.out.plan_request->start_in_air);
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kAerial);  // hovers while planning
  EXPECT_NEAR(w.out.aerial.position_m.z(), 1.0, 1e-9);
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 40.0));
  // IDLE (no tracker) -> aerial at once (hover, fly, land), never the ground tracker in the air.
  ASSERT_GE(w.trackers_seen.size(), 2u);
  EXPECT_EQ(w.trackers_seen[0], ActiveTracker::kNone);
  EXPECT_EQ(w.trackers_seen[1], ActiveTracker::kAerial);
  EXPECT_EQ(w.trackers_seen.back(), ActiveTracker::kGround);  // landed, morphed, crawled
}

TEST(MissionFsm, AGroundGoalIsReachedOnTheGroundNotInFlight) {
  // Hovering right above a ground goal (a rebuilt mission after a restart): the descent passes
  // within goal_height_tolerance_m of the goal while flying; it must land and morph first.
  World w;
  w.planner = [](const PlanRequest& r, int) {
    return std::optional<TrajectoryUpdate>(
        TrajectoryUpdate{r.request_id, make_trajectory({r.start_position_m, r.goal_m}, r.stamp_ns,
                                                       0.05, 0.2)});
  };
  w.robot.position_m = {6.05, 0.0, 0.6};
  w.morph = {MorphConfiguration::kFly, 1.0};
  w.send_goal(Eigen::Vector3d(6.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 30.0));
  const std::vector<MissionState> v = w.visited();
  EXPECT_NE(std::find(v.begin(), v.end(), MissionState::kLand), v.end());
  EXPECT_NE(std::find(v.begin(), v.end(), MissionState::kFlyToCrawl), v.end());
  EXPECT_EQ(w.morph.configuration, MorphConfiguration::kCrawl);
}

/// A config without the take-off recovery, for the tests of the plain retry-then-HOLD path.
Config without_takeoff_recovery() {
  Config c;
  c.max_takeoff_recoveries = 0;
  return c;
}

TEST(MissionFsm, PlannerFailureAnswersAreRetriedAfterTheRetryDelay) {
  // A planner that fails at once (a restarted planner without its map) must not use up every
  // retry before its map can arrive: retries go out plan_retry_delay_s after each failure.
  World w(without_takeoff_recovery());
  w.planner = [](const PlanRequest&, int) { return std::optional<TrajectoryUpdate>(); };
  w.planner_delay_s = 0.01;
  w.send_goal(Eigen::Vector3d(3.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kHold, 10.0)) << w.out.status.reason;
  const Config& c = w.fsm.config();
  ASSERT_GT(c.plan_retry_delay_s, 0.0);
  ASSERT_EQ(w.requests.size(), static_cast<size_t>(1 + c.max_plan_retries));
  for (size_t i = 1; i < w.requests.size(); ++i) {
    const double gap_s =
        static_cast<double>(w.requests[i].stamp_ns - w.requests[i - 1].stamp_ns) / kNsPerS;
    EXPECT_NEAR(gap_s, w.planner_delay_s + c.plan_retry_delay_s, 3.0 * w.dt_s);
  }
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kPlannerFailure);
  EXPECT_TRUE(contains(w.out.status.reason, "after 3 attempts")) << w.out.status.reason;
}

TEST(MissionFsm, PlannerTimeoutRetriesThenHolds) {
  World w;  // no planner: requests are never answered
  w.send_goal(Eigen::Vector3d(3.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kHold, 10.0));
  const Config& c = w.fsm.config();
  ASSERT_EQ(w.requests.size(), static_cast<size_t>(1 + c.max_plan_retries));
  for (size_t i = 1; i < w.requests.size(); ++i) {
    EXPECT_GT(w.requests[i].request_id, w.requests[i - 1].request_id);
    const double gap_s =
        static_cast<double>(w.requests[i].stamp_ns - w.requests[i - 1].stamp_ns) / kNsPerS;
    EXPECT_NEAR(gap_s, c.plan_timeout_s, 2.0 * w.dt_s);
  }
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kPlannerTimeout);
  EXPECT_TRUE(contains(w.out.status.reason, "did not answer"));
  EXPECT_TRUE(contains(w.out.status.reason, "after 3 attempts"));
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kGround);
  EXPECT_TRUE(w.out.ground.velocity_mps.isZero());
  w.run_for(5.0);
  EXPECT_EQ(w.fsm.state(), MissionState::kHold);  // final: waits for a new goal
  EXPECT_EQ(w.requests.size(), 3u);
  w.planner = straight_planner;
  w.step(Eigen::Vector3d(3.0, 0.0, 0.0));
  EXPECT_EQ(w.fsm.state(), MissionState::kPlanning);
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 15.0));
}

TEST(MissionFsm, PlannerFailureRetriesThenHoldsWithReason) {
  World w(without_takeoff_recovery());
  w.planner = [](const PlanRequest&, int) { return std::optional<TrajectoryUpdate>{}; };
  w.send_goal(Eigen::Vector3d(3.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kHold, 5.0));
  EXPECT_EQ(w.requests.size(), 3u);
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kPlannerFailure);
  EXPECT_TRUE(contains(w.out.status.reason, "no path found"));
}

/// Flies over a wall along +x, lands at x = 4.5 and crawls on to the left (+y).
std::optional<TrajectoryUpdate> landing_then_left_planner(const PlanRequest& r, int index) {
  const Eigen::Vector3d s = r.start_position_m;
  std::vector<Eigen::Vector3d> pts{s};
  if (index == 0 || r.start_in_air) {
    if (!r.start_in_air) pts.push_back({1.0, 0.0, 0.0});
    pts.insert(pts.end(), {{1.5, 0.0, 1.0}, {4.0, 0.0, 1.0}, {4.5, 0.0, 0.0}});
  }
  pts.insert(pts.end(), {{4.5, 1.5, 0.0}, r.goal_m});
  return TrajectoryUpdate{r.request_id, make_trajectory(pts, r.stamp_ns)};
}

/// The yaw of the robot when LAND starts, and the reason of that transition.
std::pair<double, std::string> yaw_at_landing(Config cfg) {
  World w(cfg);
  w.planner = landing_then_left_planner;
  w.send_goal(Eigen::Vector3d(4.5, 3.0, 0.0));
  if (!w.run_until_state(MissionState::kLand, 60.0)) return {std::nan(""), w.out.status.reason};
  return {yaw_of(w.robot.orientation), w.out.status.reason};
}

TEST(MissionFsm, LandingCanFaceTheGroundRouteFirst) {
  Config facing;
  facing.land_facing_ground_route_m = 0.5;
  const auto [yaw, reason] = yaw_at_landing(facing);
  // Facing the route to the left: the heading from the junction to the ground point 0.5 m on
  // (the B-spline cuts the corner: about 77 deg), not the flight's +x.
  EXPECT_GT(yaw, 1.0) << reason;
  EXPECT_LT(yaw, kPi / 2.0 + facing.land_yaw_tolerance_rad) << reason;
  EXPECT_TRUE(contains(reason, "braked at the air-ground junction")) << reason;
  const auto [held_yaw, held_reason] = yaw_at_landing(Config{});
  EXPECT_NEAR(held_yaw, 0.0, 0.2) << "off by default: the flight's yaw is held; " << held_reason;
}

/// Fails every request from the ground; from the air: climb-free route to the goal (fly to
/// above it, descend), as the real planner answers a boxed-in crawler once it is hovering.
std::optional<TrajectoryUpdate> air_only_planner(const PlanRequest& r, int) {
  if (!r.start_in_air) return std::nullopt;
  const Eigen::Vector3d above_goal(r.goal_m.x(), r.goal_m.y(), r.start_position_m.z());
  return TrajectoryUpdate{r.request_id,
                          make_trajectory({r.start_position_m, above_goal, r.goal_m}, r.stamp_ns)};
}

TEST(MissionFsm, GroundPlannerFailureTakesOffInPlaceAndPlansFromTheAir) {
  World w;
  w.planner = air_only_planner;
  w.send_goal(Eigen::Vector3d(3.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kCrawlToFly, 5.0)) << w.out.status.reason;
  const Config& c = w.fsm.config();
  EXPECT_EQ(w.requests.size(), static_cast<size_t>(1 + c.max_plan_retries))
      << "the retries come first";
  const Transition& stop = w.fsm.transitions().at(w.fsm.transitions().size() - 2);
  EXPECT_EQ(stop.to, MissionState::kStopForTakeoff);
  EXPECT_TRUE(contains(stop.reason, "no path found")) << stop.reason;
  EXPECT_TRUE(contains(stop.reason, "take-off recovery 1 of 1")) << stop.reason;
  EXPECT_LT(w.robot.position_m.head<2>().norm(), 1e-9) << "it takes off where it stands";
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 60.0)) << w.out.status.reason;
  const std::vector<MissionState> v = w.visited();
  for (MissionState s : {MissionState::kCrawlToFly, MissionState::kTakeoff, MissionState::kHover,
                         MissionState::kFlyTracking, MissionState::kLand}) {
    EXPECT_NE(std::find(v.begin(), v.end(), s), v.end()) << to_string(s);
  }
  EXPECT_TRUE(w.requests.back().start_in_air);
}

TEST(MissionFsm, TakeoffRecoveryNeedsAFreeColumnAndHappensOncePerGoal) {
  {  // something above the robot: HOLD as without the recovery
    World w;
    w.planner = air_only_planner;
    w.fsm.set_occupancy_check([](const Eigen::Vector3d& p) {
      return p.head<2>().norm() < 0.3 && p.z() > 0.6 && p.z() < 0.8;
    });
    w.send_goal(Eigen::Vector3d(3.0, 0.0, 0.0));
    ASSERT_TRUE(w.run_until_state(MissionState::kHold, 5.0)) << w.out.status.reason;
    EXPECT_EQ(w.out.status.hold_cause, HoldCause::kPlannerFailure);
    w.run_for(3.0);
    EXPECT_EQ(w.fsm.state(), MissionState::kHold);
  }
  {  // a failure flying cannot mend (the goal outside the map): HOLD on the ground
    World w;
    w.planner = [](const PlanRequest&, int) { return std::optional<TrajectoryUpdate>{}; };
    w.failure_reason = "goal_invalid: goal outside the map";
    w.send_goal(Eigen::Vector3d(3.0, 0.0, 0.0));
    ASSERT_TRUE(w.run_until_state(MissionState::kHold, 5.0)) << w.out.status.reason;
    EXPECT_EQ(w.out.status.hold_cause, HoldCause::kPlannerFailure);
    for (const Transition& t : w.fsm.transitions()) EXPECT_NE(t.to, MissionState::kStopForTakeoff);
  }
  {  // the planner fails from the air too: one take-off, then HOLD in the air (no second one)
    World w;
    w.planner = [](const PlanRequest&, int) { return std::optional<TrajectoryUpdate>{}; };
    w.send_goal(Eigen::Vector3d(3.0, 0.0, 0.0));
    ASSERT_TRUE(w.run_until_state(MissionState::kHover, 20.0)) << w.out.status.reason;
    ASSERT_TRUE(w.run_until_state(MissionState::kHold, 10.0)) << w.out.status.reason;
    EXPECT_EQ(w.out.status.hold_cause, HoldCause::kPlannerFailure);
    EXPECT_GT(w.robot.position_m.z(), 0.5) << "held in the air, not a second take-off";
    const std::vector<MissionState> v = w.visited();
    EXPECT_EQ(std::count(v.begin(), v.end(), MissionState::kTakeoff), 1);
  }
}

TEST(MissionFsm, PlannerFailureThenSuccessTracks) {
  World w;
  w.planner = [](const PlanRequest& r, int index) {
    return index == 0 ? std::optional<TrajectoryUpdate>{} : straight_planner(r, index);
  };
  w.send_goal(Eigen::Vector3d(3.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kCrawlTracking, 2.0));
  EXPECT_EQ(w.requests.size(), 2u);
}

TEST(MissionFsm, ForeignTrajectoryIsIgnored) {
  World w;
  w.send_goal(Eigen::Vector3d(3.0, 0.0, 0.0));
  w.pending_trajectories.push_back(
      {w.now_ns, {999, make_trajectory({{0, 0, 0}, {3, 0, 0}}, w.now_ns)}});
  w.step();
  EXPECT_EQ(w.fsm.state(), MissionState::kPlanning);
  EXPECT_EQ(w.out.status.rejected_inputs, 1u);
}

TEST(MissionFsm, TrajectoryFarFromRobotIsRejectedAndRetried) {
  World w;
  w.planner = [](const PlanRequest& r, int index) {
    if (index == 0) {  // starts 2 m away from the robot
      return std::optional<TrajectoryUpdate>{
          TrajectoryUpdate{r.request_id, make_trajectory({{2, 2, 0}, r.goal_m}, r.stamp_ns)}};
    }
    return straight_planner(r, index);
  };
  w.send_goal(Eigen::Vector3d(3.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kCrawlTracking, 2.0));
  EXPECT_EQ(w.requests.size(), 2u);
  EXPECT_EQ(w.out.status.rejected_inputs, 1u);
}

TEST(MissionFsm, MorphThatNeverFinishesHoldsWithReason) {
  World w;
  w.planner = hybrid_planner;
  w.morph_stuck_at = 0.4;
  w.send_goal(Eigen::Vector3d(6.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kCrawlToFly, 20.0));
  const int64_t morph_start = w.now_ns;
  ASSERT_TRUE(w.run_until_state(MissionState::kHold, 10.0));
  const double waited_s = static_cast<double>(w.now_ns - morph_start) / kNsPerS;
  EXPECT_NEAR(waited_s, w.fsm.config().morph_timeout_s, 2.0 * w.dt_s);
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kMorphTimeout);
  EXPECT_TRUE(contains(w.out.status.reason, "morph to FLY did not finish"));
  EXPECT_TRUE(contains(w.out.status.reason, "40 %"));
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kNone);  // half-unfolded: no tracker
  EXPECT_EQ(w.out.morph_command, MorphCommand::kNone);
  EXPECT_FALSE(w.out.status.in_air);
  w.run_for(3.0);
  EXPECT_EQ(w.fsm.state(), MissionState::kHold);  // not recovered automatically
}

// Issue 14 (seed 7 r037): the take-off ramp ran on while the vehicle was still on the ground
// (a hover throttle above the tracker's guess), and the vehicle climbed at 0.55 m/s to catch
// up. Now the tracker spools up while the setpoint says liftoff_spool, the ramp waits for the
// lift-off, and the reference never leads the vehicle by more than takeoff_ref_lead_m.
TEST(MissionFsm, TakeoffWaitsForLiftOffAndTheReferenceNeverRunsAway) {
  World w;
  w.planner = hybrid_planner;
  w.send_goal(Eigen::Vector3d(6.0, 0.0, 0.0));
  w.aerial_on_ground_until_ns = std::numeric_limits<int64_t>::max();
  ASSERT_TRUE(w.run_until_state(MissionState::kTakeoff, 30.0));
  const Config& c = w.fsm.config();
  const int64_t takeoff_ns = w.now_ns;
  w.aerial_on_ground_until_ns = takeoff_ns + 2 * kNsPerS;  // 2 s of spool on the ground
  w.aerial_max_climb_mps = 0.2;                            // then a climb slower than the ramp
  double max_lead_m = 0.0, max_ref_speed_mps = 0.0, prev_ref_z = -1.0;
  bool spool_seen = false;
  double max_z_with_spool = 0.0;
  const bool hovering = w.run_until(
      [&] {
        if (w.fsm.state() != MissionState::kTakeoff) return w.fsm.state() == MissionState::kHover;
        const double ref_z = w.out.aerial.position_m.z();
        const double z = w.last_published.position_m.z();
        if (w.now_ns < w.aerial_on_ground_until_ns) {
          EXPECT_TRUE(w.out.aerial.liftoff_spool) << "on the ground: spool";
          EXPECT_DOUBLE_EQ(w.out.aerial.velocity_mps.z(), 0.0);
          EXPECT_NEAR(ref_z, c.takeoff_ref_lead_m, 1e-9) << "the ramp waits";
          spool_seen = true;
        } else if (w.out.aerial.liftoff_spool) {
          max_z_with_spool = std::max(max_z_with_spool, z);
        }
        max_lead_m = std::max(max_lead_m, ref_z - z);
        if (prev_ref_z >= 0.0) max_ref_speed_mps = std::max(max_ref_speed_mps, (ref_z - prev_ref_z) / w.dt_s);
        prev_ref_z = ref_z;
        return false;
      },
      20.0);
  ASSERT_TRUE(hovering) << to_string(w.fsm.state()) << ": " << w.out.status.reason;
  EXPECT_TRUE(spool_seen);
  // The lift-off is seen in the vertical speed (the climb detector, a few samples), at the
  // latest on the low-passed height (0.1 s) past takeoff_liftoff_height_m.
  EXPECT_LE(max_z_with_spool, c.takeoff_liftoff_height_m);
  EXPECT_LE(max_lead_m, c.takeoff_ref_lead_m + 0.2 * w.dt_s + 1e-9);
  EXPECT_LE(max_ref_speed_mps, c.takeoff_speed_mps + 1e-9);
  // 2 s on the ground, then 1 m at 0.2 m/s (the tolerance ends it 0.1 m early).
  const double takeoff_s = static_cast<double>(w.now_ns - takeoff_ns) / kNsPerS;
  EXPECT_NEAR(takeoff_s, 2.0 + (c.takeoff_height_m - c.takeoff_tolerance_m) / 0.2, 0.3);
}

// Issue 14 (seed 7 r037, second round): the planner killed during the lift-off spool. The
// take-off asks for a plan right after the hover, so without a planner it does not leave the
// ground: a ground HOLD with the motors off (arms in FLY), and the take-off again once the
// planner is back. Once lifted, the climb goes on to the hover.
TEST(MissionFsm, PlannerLostBeforeTheLiftOffStaysOnTheGround) {
  World w;
  w.planner = hybrid_planner;
  w.send_goal(Eigen::Vector3d(6.0, 0.0, 0.0));
  w.aerial_on_ground_until_ns = std::numeric_limits<int64_t>::max();  // spooling
  ASSERT_TRUE(w.run_until_state(MissionState::kTakeoff, 30.0));
  w.run_for(0.5);
  EXPECT_FALSE(w.out.status.in_air) << "not in the air before the lift-off";
  w.planner_alive = false;
  w.step();
  ASSERT_EQ(w.fsm.state(), MissionState::kHold);
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kPlannerLost);
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kNone) << "arms in FLY on the ground: motors off";
  EXPECT_FALSE(w.out.status.in_air);
  w.run_for(20.0);
  EXPECT_EQ(w.fsm.state(), MissionState::kHold) << "no air-HOLD timeout on the ground";
  w.planner_alive = true;
  w.aerial_on_ground_until_ns = -1;
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 60.0))
      << to_string(w.fsm.state()) << ": " << w.out.status.reason;
}

TEST(MissionFsm, PlannerLostAfterTheLiftOffTheClimbGoesOnToTheHover) {
  World w;
  w.planner = hybrid_planner;
  w.send_goal(Eigen::Vector3d(6.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kTakeoff, 30.0));
  ASSERT_TRUE(w.run_until([&] { return w.out.status.in_air; }, 5.0)) << "lifted";
  w.planner_alive = false;
  w.step();
  EXPECT_EQ(w.fsm.state(), MissionState::kTakeoff) << "after the lift-off the climb goes on";
  ASSERT_TRUE(w.run_until_state(MissionState::kHover, 10.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kHold, 5.0));
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kPlannerLost);
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kAerial) << "hovering";
  EXPECT_GE(w.out.aerial.position_m.z(), 0.9);
}

// Issue 13 (wall seed 13 on `nominal`): the bridge refused the CRAWL command sent at the
// FSM's touchdown because its own airborne detector had not yet seen the landing; the command
// was never sent again and the FSM held after the morph timeout.
TEST(MissionFsm, RefusedMorphCommandsAreRepeatedUntilTheMechanismFollows) {
  World w;
  w.planner = hybrid_planner;
  w.refuse_morph_commands = 2;  // the FLY and the CRAWL command are each refused twice
  w.send_goal(Eigen::Vector3d(6.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kCrawlToFly, 20.0));
  const int64_t fly_start = w.now_ns;
  ASSERT_TRUE(w.run_until_state(MissionState::kTakeoff, w.fsm.config().morph_timeout_s));
  const double fly_wait_s = static_cast<double>(w.now_ns - fly_start) / kNsPerS;
  // Two repeats 0.5 s apart, then the 1.5 s morph.
  EXPECT_NEAR(fly_wait_s, 2.0 * w.fsm.config().morph_command_repeat_s + w.morph_duration_s,
              3.0 * w.dt_s);
  EXPECT_EQ(w.morph_commands_sent, 3);
  ASSERT_TRUE(w.run_until_state(MissionState::kFlyToCrawl, 30.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 30.0));
  EXPECT_EQ(w.morph_commands_sent, 6);
  for (const Transition& t : w.fsm.transitions()) EXPECT_NE(t.to, MissionState::kHold) << t.reason;
}

TEST(MissionFsm, MorphUnderWayIsNotCommandedAgain) {
  World w;
  w.planner = hybrid_planner;
  w.morph_stuck_at = 0.4;  // started, never finishes: MORPHING until the timeout
  w.send_goal(Eigen::Vector3d(6.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kHold, 30.0));
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kMorphTimeout);
  EXPECT_EQ(w.morph_commands_sent, 1);
}

// ---- Re-plans the planner makes while the FSM tracks (a new map, issue 15) ------------------

/// While CRAWL_TRACKING toward (4, 0): the planner's re-plan of the tracked request, starting
/// where the robot is now and detouring through `via`.
TrajectoryUpdate replan_through(const World& w, const Eigen::Vector3d& via) {
  const uint64_t tracked = w.requests.back().request_id;
  return TrajectoryUpdate{tracked,
                          make_trajectory({w.robot.position_m, via, {4.0, 0.0, 0.0}}, w.now_ns)};
}

TEST(MissionFsm, ReplanOfTheTrackedRequestIsFollowedWithoutATransition) {
  World w;
  ASSERT_TRUE(reach_tracking(w, kCrawlApproach, 0.5));
  const size_t transitions = w.fsm.transitions().size();
  const uint64_t rejected = w.out.status.rejected_inputs;
  w.pending_trajectories.push_back({w.now_ns, replan_through(w, {2.0, 1.0, 0.0})});
  w.step();
  EXPECT_EQ(w.fsm.state(), MissionState::kCrawlTracking);
  EXPECT_EQ(w.fsm.transitions().size(), transitions) << "a re-plan is no new state";
  EXPECT_EQ(w.out.status.rejected_inputs, rejected);
  EXPECT_TRUE(contains(w.out.status.reason, "re-planned trajectory followed"))
      << w.out.status.reason;
  // The robot now goes round through (2, 1) and still reaches the goal.
  double max_y_m = 0.0;
  const bool reached = w.run_until(
      [&] {
        max_y_m = std::max(max_y_m, w.robot.position_m.y());
        return w.fsm.state() == MissionState::kGoalReached;
      },
      30.0);
  EXPECT_TRUE(reached) << to_string(w.fsm.state()) << ": " << w.out.status.reason;
  EXPECT_GT(max_y_m, 0.8) << "the re-planned detour was not tracked";
}

TEST(MissionFsm, ReplanThatStartsFarFromTheRobotIsRefusedAndTheRobotHolds) {
  World w;
  ASSERT_TRUE(reach_tracking(w, kCrawlApproach, 0.5));
  const uint64_t rejected = w.out.status.rejected_inputs;
  TrajectoryUpdate far = replan_through(w, {2.0, 1.0, 0.0});
  far.trajectory = make_trajectory({{0.0, 3.0, 0.0}, {4.0, 0.0, 0.0}}, w.now_ns);
  w.pending_trajectories.push_back({w.now_ns, far});
  w.step();
  // The current trajectory is the one a new map blocks: no driving on along it.
  ASSERT_EQ(w.fsm.state(), MissionState::kHold);
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kReplanFailed);
  EXPECT_EQ(w.out.status.rejected_inputs, rejected + 1);
  EXPECT_TRUE(contains(w.out.status.reason, "re-planned trajectory refused"))
      << w.out.status.reason;
  EXPECT_LT(std::abs(w.robot.position_m.y()), 0.05) << "the far start was not followed";
  EXPECT_TRUE(w.run_until_state(MissionState::kReplan, Config{}.hold_recover_delay_s + 1.0));
}

TEST(MissionFsm, ReplanOfAnotherRequestIsNotFollowed) {
  World w;
  ASSERT_TRUE(reach_tracking(w, kCrawlApproach, 0.5));
  const uint64_t rejected = w.out.status.rejected_inputs;
  TrajectoryUpdate other = replan_through(w, {2.0, 1.0, 0.0});
  other.request_id += 100;
  w.pending_trajectories.push_back({w.now_ns, other});
  w.step();
  EXPECT_EQ(w.out.status.rejected_inputs, rejected + 1);
  w.run_for(1.0);
  EXPECT_LT(std::abs(w.robot.position_m.y()), 0.05);
}

TEST(MissionFsm, FailedReplanWhileTrackingHoldsThenPlansAgainFromThere) {
  World w;
  ASSERT_TRUE(reach_tracking(w, kCrawlApproach, 0.5));
  const uint64_t tracked = w.requests.back().request_id;
  const size_t requests = w.requests.size();
  w.pending_replies.push_back({w.now_ns, {tracked, false, "no_path: open set exhausted"}});
  w.step();
  ASSERT_EQ(w.fsm.state(), MissionState::kHold);
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kReplanFailed);
  EXPECT_TRUE(contains(w.out.status.reason, "re-plan failed: no_path")) << w.out.status.reason;
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kGround);
  // A new map may show a way: after hold_recover_delay_s it plans again from where it stopped.
  ASSERT_TRUE(w.run_until_state(MissionState::kReplan, Config{}.hold_recover_delay_s + 1.0));
  ASSERT_GT(w.requests.size(), requests);
  EXPECT_LT((w.requests.back().start_position_m - w.robot.position_m).norm(), 0.05);
  EXPECT_TRUE(w.run_until_state(MissionState::kGoalReached, 30.0)) << w.out.status.reason;
}

TEST(MissionFsm, LargeTrackingErrorHoldsThenReplans) {
  World w;
  ASSERT_TRUE(reach_tracking(w, kCrawlApproach, 1.0));
  w.robot.position_m.y() += 0.8;  // pushed sideways
  w.step();
  ASSERT_EQ(w.fsm.state(), MissionState::kHold);
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kTrackingError);
  EXPECT_TRUE(contains(w.out.status.reason, "tracking error"));
  EXPECT_NEAR(w.out.ground.position_m.y(), 0.8, 1e-9);  // holds where it is
  ASSERT_TRUE(w.run_until_state(MissionState::kReplan, 2.0));
  EXPECT_TRUE(w.requests.back().start_position_m.isApprox(w.robot.position_m));
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 15.0));
}

TEST(MissionFsm, RecoveriesAreBounded) {
  Config c;
  c.max_hold_recoveries = 1;
  World w(c);
  start_straight(w, Eigen::Vector3d(4.0, 0.0, 0.0));
  for (int round = 0; round < 2; ++round) {
    ASSERT_TRUE(w.run_until_state(MissionState::kCrawlTracking, 3.0));
    w.run_for(0.5);
    w.robot.position_m.y() += 0.8;
    w.step();
    ASSERT_EQ(w.fsm.state(), MissionState::kHold);
  }
  w.run_for(3.0);
  EXPECT_EQ(w.fsm.state(), MissionState::kHold);
  EXPECT_TRUE(contains(w.out.status.reason, "no retries left"));
  EXPECT_EQ(w.requests.size(), 2u);
}

TEST(MissionFsm, NewGoalDuringTrackingReplans) {
  World w;
  ASSERT_TRUE(reach_tracking(w, kCrawlApproach, 1.0));
  w.step(Eigen::Vector3d(1.0, 2.0, 0.0));
  EXPECT_EQ(w.fsm.state(), MissionState::kPlanning);
  ASSERT_TRUE(w.out.plan_request.has_value());
  EXPECT_TRUE(w.out.plan_request->goal_m.isApprox(Eigen::Vector3d(1.0, 2.0, 0.0)));
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 15.0));
  EXPECT_LT((w.robot.position_m - Eigen::Vector3d(1.0, 2.0, 0.0)).head<2>().norm(), 0.15);
}

TEST(MissionFsm, TransitionLogIsBounded) {
  Config c;
  c.max_transition_log = 2;
  World w(c);
  start_straight(w, Eigen::Vector3d(1.0, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 10.0));
  ASSERT_EQ(w.fsm.transitions().size(), 2u);
  EXPECT_EQ(w.fsm.transitions().back().to, MissionState::kGoalReached);
  EXPECT_EQ(w.out.status.last_transition.from, MissionState::kCrawlTracking);
}

// ---- Braking before the descent (issue 13) ------------------------------------------------------

/// Starts the route over the wall (hybrid_planner) to (6, 0, 0).
void start_route(World& w) {
  w.planner = hybrid_planner;
  w.send_goal(Eigen::Vector3d(6.0, 0.0, 0.0));
}

TEST(MissionFsm, BrakesToAHoverAtTheJunctionBeforeDescending) {
  World w;
  start_route(w);
  ASSERT_TRUE(w.run_until_state(MissionState::kStopForLanding, 40.0));
  const Eigen::Vector3d junction = w.out.aerial.position_m;
  EXPECT_GE(junction.z(), kZThreshold - 0.05);
  // Still moving forward (a vehicle that overshoots): no descent, the reference stays at the
  // junction point with zero velocity.
  for (int i = 0; i < 100; ++i) {  // 2 s
    w.robot.velocity_mps = {0.4 * (1.0 - i / 100.0) + 0.15, 0.0, 0.0};
    w.step();
    ASSERT_EQ(w.fsm.state(), MissionState::kStopForLanding) << w.out.status.reason;
    EXPECT_EQ(w.out.active_tracker, ActiveTracker::kAerial);
    EXPECT_TRUE(w.out.aerial.position_m.isApprox(junction));
    EXPECT_TRUE(w.out.aerial.velocity_mps.isZero());
  }
  // Braked: descend at the junction point.
  ASSERT_TRUE(w.run_until_state(MissionState::kLand, 0.5));
  EXPECT_TRUE(contains(w.out.status.reason, "braked")) << w.out.status.reason;
  w.step();
  EXPECT_NEAR(w.out.aerial.position_m.x(), junction.x(), 1e-9);
  EXPECT_LT(w.out.aerial.position_m.z(), junction.z());
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 30.0));
}

TEST(MissionFsm, TouchdownWaitsWhileTheAutopilotSideCountsTheVehicleAirborne) {
  World w;
  start_route(w);
  ASSERT_TRUE(w.run_until_state(MissionState::kLand, 40.0));
  // The bridge still counts the vehicle airborne (e.g. PX4 holding it just above the floor):
  // at rest under the descending reference is not a touchdown.
  w.autopilot_landed = false;
  w.run_for(4.0);
  ASSERT_EQ(w.fsm.state(), MissionState::kLand) << w.out.status.reason;
  EXPECT_NEAR(w.robot.position_m.z(), 0.0, 1e-9) << "the simulated robot is down";
  EXPECT_TRUE(contains(w.out.status.reason, "autopilot side still counts")) << w.out.status.reason;
  // The bridge agrees: touchdown, then the morph.
  w.autopilot_landed = true;
  ASSERT_TRUE(w.run_until_state(MissionState::kFlyToCrawl, 1.0)) << w.out.status.reason;
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 30.0)) << w.out.status.reason;
}

TEST(MissionFsm, StaleOrDisabledAutopilotStateDoesNotBlockTheTouchdown) {
  for (const bool needs : {true, false}) {
    Config cfg;
    cfg.touchdown_needs_autopilot_landed = needs;
    World w(cfg);
    start_route(w);
    ASSERT_TRUE(w.run_until_state(MissionState::kLand, 40.0));
    w.autopilot_landed = false;
    if (needs) {
      w.step();
      w.autopilot_landed.reset();  // the bridge went silent: its last "airborne" goes stale
    }
    ASSERT_TRUE(w.run_until_state(MissionState::kFlyToCrawl, 10.0)) << w.out.status.reason;
  }
}

TEST(MissionFsm, BrakeTimeoutDescendsAnyway) {
  World w;
  start_route(w);
  ASSERT_TRUE(w.run_until_state(MissionState::kStopForLanding, 40.0));
  const int64_t start = w.now_ns;
  while (w.fsm.state() == MissionState::kStopForLanding && w.now_ns - start < 10 * kNsPerS) {
    w.robot.velocity_mps = {0.5, 0.0, 0.0};
    w.step();
  }
  EXPECT_EQ(w.fsm.state(), MissionState::kLand);
  EXPECT_NEAR(static_cast<double>(w.now_ns - start) / kNsPerS,
              w.fsm.config().land_brake_timeout_s, 2.0 * w.dt_s);
  EXPECT_TRUE(contains(w.out.status.reason, "descending anyway")) << w.out.status.reason;
}

// ---- Turn-around (issue 13) --------------------------------------------------------------------

/// A forward-only ground planner like the real one: no plan to a goal behind the start heading
/// or inside a turning circle (R 0.5 m); otherwise a straight line.
std::optional<TrajectoryUpdate> forward_only_planner(const PlanRequest& r, int index) {
  const Pose2d pose{r.start_position_m.head<2>(), r.start_yaw_rad};
  if (goal_needs_turn_around(pose, r.goal_m.head<2>(), {0.5, 0.8, 1e9})) return std::nullopt;
  return straight_planner(r, index);
}

TEST(MissionFsm, GoalJustBehindIsReachedWithATurnAround) {
  World w;
  w.planner = forward_only_planner;
  w.robot.position_m = {9.27, 0.0, 0.0};  // issue 13: touched down 0.27 m past the goal
  w.send_goal(Eigen::Vector3d(9.0, 0.0, 0.0));
  ASSERT_EQ(w.fsm.state(), MissionState::kTurnAround) << w.out.status.reason;
  EXPECT_TRUE(w.requests.empty());  // no hopeless plan first
  EXPECT_TRUE(contains(w.out.status.reason, "turn-around 1 of 2")) << w.out.status.reason;
  // The loop: forward, curvature ≤ 1/R_min, speed ≤ the loop speed, inside a bounded area.
  const Config& c = w.fsm.config();
  Eigen::Vector3d previous = w.out.ground.position_m;
  double previous_yaw = w.out.ground.yaw_rad;
  while (w.fsm.state() == MissionState::kTurnAround) {
    w.step();
    if (w.fsm.state() != MissionState::kTurnAround) break;
    ASSERT_EQ(w.out.active_tracker, ActiveTracker::kGround);
    const Eigen::Vector3d p = w.out.ground.position_m;
    const double step = (p - previous).head<2>().norm();
    EXPECT_LE(w.out.ground.velocity_mps.norm(), c.turn_around_speed_mps + 1e-9);
    if (step > 1e-4) {
      EXPECT_LE(std::abs(angle_diff(w.out.ground.yaw_rad, previous_yaw)) / step,
                1.0 / c.turn_around_radius_m * 1.01);
    }
    EXPECT_LT((p - Eigen::Vector3d(9.27, 0.0, 0.0)).norm(), 2.5);
    previous = p;
    previous_yaw = w.out.ground.yaw_rad;
  }
  // Then a plan from a pose facing the goal, and the goal on the ground.
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 20.0)) << w.out.status.reason;
  ASSERT_EQ(w.requests.size(), 1u);
  const PlanRequest& r = w.requests.front();
  const Eigen::Vector2d to_goal = (r.goal_m - r.start_position_m).head<2>();
  EXPECT_NEAR(angle_diff(std::atan2(to_goal.y(), to_goal.x()), r.start_yaw_rad), 0.0, 0.05);
  EXPECT_GE(to_goal.norm(), c.turn_around_goal_distance_m - 0.05);
  EXPECT_EQ(w.out.status.turn_arounds, 1);
}

TEST(MissionFsm, PlannerFailureForAGoalBehindTurnsAround) {
  World w;
  w.planner = forward_only_planner;
  w.send_goal(Eigen::Vector3d(-1.6, 0.3, 0.0));  // behind, beyond turn_around_trigger_m
  ASSERT_EQ(w.fsm.state(), MissionState::kPlanning);
  ASSERT_TRUE(w.run_until_state(MissionState::kTurnAround, 2.0));
  EXPECT_TRUE(contains(w.out.status.reason, "planner failed")) << w.out.status.reason;
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 40.0)) << w.out.status.reason;
  EXPECT_EQ(w.requests.size(), 2u);
}

/// The real planner's failure seen in a fault campaign: no ground fit to a goal closer than
/// 0.3 m ("ground part violates the crawl limit"); otherwise forward-only.
std::optional<TrajectoryUpdate> no_short_plan_planner(const PlanRequest& r, int index) {
  if ((r.goal_m - r.start_position_m).head<2>().norm() < 0.3) return std::nullopt;
  return forward_only_planner(r, index);
}

/// Landed 0.16 m short of the goal (outside the 0.15 m tolerance), heading 20° right of it.
World landed_short_of_the_goal(const Config& cfg) {
  World w(cfg);
  w.planner = no_short_plan_planner;
  w.robot.position_m = {8.85, 0.04, 0.0};
  w.robot.orientation = Eigen::AngleAxisd(-20.0 * kPi / 180.0, Eigen::Vector3d::UnitZ());
  w.send_goal(Eigen::Vector3d(9.0, 0.0, 0.0));
  return w;
}

TEST(MissionFsm, PlannerFailureForAGoalJustAheadCrawlsTheFinalArc) {
  World w = landed_short_of_the_goal(Config{});
  ASSERT_TRUE(w.run_until_state(MissionState::kTurnAround, 2.0)) << w.out.status.reason;
  EXPECT_TRUE(contains(w.out.status.reason, "final approach")) << w.out.status.reason;
  EXPECT_EQ(w.requests.size(), 1u) << "the first failure starts it, no retries first";
  double max_speed = 0.0;
  while (w.fsm.state() == MissionState::kTurnAround) {
    w.step();
    max_speed = std::max(max_speed, w.out.ground.velocity_mps.norm());
  }
  EXPECT_GT(max_speed, 0.0);
  EXPECT_LE(max_speed, w.fsm.config().turn_around_speed_mps + 1e-9);
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalReached, 5.0)) << w.out.status.reason;
  EXPECT_LT((w.robot.position_m - Eigen::Vector3d(9.0, 0.0, 0.0)).head<2>().norm(),
            w.fsm.config().goal_tolerance_m);
  EXPECT_EQ(w.out.status.turn_arounds, 1);
}

TEST(MissionFsm, WithoutTheFinalApproachAGoalJustAheadHolds) {
  Config cfg = without_takeoff_recovery();
  cfg.final_approach_max_m = 0.0;
  World w = landed_short_of_the_goal(cfg);
  ASSERT_TRUE(w.run_until_state(MissionState::kHold, 5.0)) << w.out.status.reason;
  EXPECT_TRUE(contains(w.out.status.reason, "planner failed")) << w.out.status.reason;
}

TEST(MissionFsm, TurnAroundsAreBoundedThenTheGoalFails) {
  Config cfg;
  cfg.max_tracking_error_ground_m = 10.0;
  World w(cfg);
  w.planner = forward_only_planner;
  w.ignore_ground_setpoints = true;  // the robot does not move: the goal stays behind
  w.send_goal(Eigen::Vector3d(-0.3, 0.0, 0.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalFailed, 60.0)) << w.out.status.reason;
  EXPECT_EQ(w.out.status.turn_arounds, cfg.max_turn_arounds);
  EXPECT_TRUE(contains(w.out.status.reason, "unreachable on the ground")) << w.out.status.reason;
  EXPECT_TRUE(contains(w.out.status.reason, "no turn-arounds left")) << w.out.status.reason;
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kGround);
  EXPECT_TRUE(w.out.ground.velocity_mps.isZero());
  const size_t requests = w.requests.size();
  w.run_for(5.0);
  EXPECT_EQ(w.fsm.state(), MissionState::kGoalFailed);  // final until a new goal
  EXPECT_EQ(w.requests.size(), requests);
}

TEST(MissionFsm, TurnAroundBlockedByTheMapIsNotDriven) {
  World w(without_takeoff_recovery());
  w.planner = forward_only_planner;
  // Obstacles close ahead and on both sides: neither loop fits.
  w.fsm.set_occupancy_check([](const Eigen::Vector3d& p) {
    return p.x() > 0.3 || std::abs(p.y()) > 0.4;
  });
  w.send_goal(Eigen::Vector3d(-0.3, 0.0, 0.0));
  EXPECT_NE(w.fsm.state(), MissionState::kTurnAround);
  ASSERT_TRUE(w.run_until_state(MissionState::kHold, 5.0));
  EXPECT_TRUE(contains(w.out.status.reason, "turn-around blocked")) << w.out.status.reason;
  for (const Transition& t : w.fsm.transitions()) EXPECT_NE(t.to, MissionState::kTurnAround);
}

// ---- Air HOLD timeout and safe landing (issue 20) ---------------------------------------------

/// Flies the hybrid route until FLY_TRACKING beyond x_m.
void fly_until(World& w, double x_m) {
  start_route(w);
  ASSERT_TRUE(w.run_until(
      [&] { return w.fsm.state() == MissionState::kFlyTracking && w.robot.position_m.x() > x_m; },
      40.0));
}

TEST(MissionFsm, PlannerFailureInFlightLandsInPlaceWithinTheTimeout) {
  World w;
  fly_until(w, 2.8);
  w.planner = [](const PlanRequest&, int) { return std::optional<TrajectoryUpdate>{}; };
  w.step(Eigen::Vector3d(3.0, 1.5, 1.0));  // a new goal the planner cannot solve
  const int64_t t0 = w.now_ns;
  const Eigen::Vector3d hold_at = w.robot.position_m;
  ASSERT_TRUE(w.run_until_state(MissionState::kHold, 5.0));
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kPlannerFailure);
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kAerial);
  const int64_t t_hold = w.now_ns;
  ASSERT_TRUE(w.run_until_state(MissionState::kLand, 30.0));
  EXPECT_NEAR(static_cast<double>(w.now_ns - t_hold) / kNsPerS,
              w.fsm.config().air_hold_timeout_s, 2.0 * w.dt_s);
  EXPECT_TRUE(contains(w.out.status.reason, "landing in place")) << w.out.status.reason;
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalFailed, 30.0));
  EXPECT_LT(static_cast<double>(w.now_ns - t0) / kNsPerS, 30.0);
  EXPECT_TRUE(contains(w.out.status.reason, "landed safely")) << w.out.status.reason;
  EXPECT_TRUE(contains(w.out.status.reason, "planner failed")) << w.out.status.reason;
  EXPECT_NEAR(w.robot.position_m.z(), 0.0, 1e-9);
  EXPECT_LT((w.robot.position_m - hold_at).head<2>().norm(), 0.05);
  EXPECT_EQ(w.morph.configuration, MorphConfiguration::kCrawl);
  EXPECT_FALSE(w.out.status.in_air);
  EXPECT_EQ(w.out.active_tracker, ActiveTracker::kGround);
  EXPECT_TRUE(w.out.ground.velocity_mps.isZero());
  const size_t requests = w.requests.size();
  w.run_for(3.0);
  EXPECT_EQ(w.fsm.state(), MissionState::kGoalFailed);
  EXPECT_EQ(w.requests.size(), requests);
}

TEST(MissionFsm, GoalRefusedInFlightDropsTheMissionHoversThenLands) {
  World w;
  // A wall under the route (x 2.6 .. 4.0, up to 0.8 m): the route flies over it.
  auto wall = [](const Eigen::Vector3d& p) {
    return p.x() > 2.6 && p.x() < 4.0 && p.z() < 0.8;
  };
  w.fsm.set_occupancy_check(wall);
  fly_until(w, 1.5);
  ASSERT_LT(w.robot.position_m.x(), 2.6);
  w.step(Eigen::Vector3d(2.65, 0.0, 0.5));  // inside the wall
  EXPECT_EQ(w.fsm.state(), MissionState::kHold);
  EXPECT_EQ(w.out.status.hold_cause, HoldCause::kGoalRefused);
  EXPECT_TRUE(contains(w.out.status.reason, "goal refused: (2.65, 0.00, 0.50)"))
      << w.out.status.reason;
  EXPECT_TRUE(contains(w.out.status.reason, "stopped the mission to (6.00, 0.00, 0.00)"))
      << w.out.status.reason;
  const int64_t t0 = w.now_ns;
  ASSERT_TRUE(w.run_until_state(MissionState::kGoalFailed, 30.0)) << w.out.status.reason;
  EXPECT_LT(static_cast<double>(w.now_ns - t0) / kNsPerS, 30.0);
  EXPECT_TRUE(contains(w.out.status.reason, "goal refused")) << w.out.status.reason;
  EXPECT_NEAR(w.robot.position_m.z(), 0.0, 1e-9);
}

TEST(MissionFsm, NotFreeBelowFliesBackAlongTheFlownPathToLand) {
  World w;
  auto wall = [](const Eigen::Vector3d& p) {
    return p.x() > 2.6 && p.x() < 4.0 && p.z() < 0.8;
  };
  w.fsm.set_occupancy_check(wall);
  fly_until(w, 3.3);  // above the wall
  w.planner = [](const PlanRequest&, int) { return std::optional<TrajectoryUpdate>{}; };
  w.step(Eigen::Vector3d(5.0, 1.0, 1.0));
  ASSERT_TRUE(w.run_until_state(MissionState::kFlyToLandingSpot, 30.0)) << w.out.status.reason;
  EXPECT_TRUE(contains(w.out.status.reason, "flying back")) << w.out.status.reason;
  bool above_the_wall_low = false;
  ASSERT_TRUE(w.run_until(
      [&] {
        const Eigen::Vector3d& p = w.robot.position_m;
        if (wall(p)) above_the_wall_low = true;
        return w.fsm.state() == MissionState::kGoalFailed;
      },
      60.0))
      << to_string(w.fsm.state()) << ": " << w.out.status.reason;
  EXPECT_FALSE(above_the_wall_low);
  EXPECT_LT(w.robot.position_m.x(), 2.6);  // landed before the wall
  EXPECT_NEAR(w.robot.position_m.z(), 0.0, 1e-9);
  EXPECT_TRUE(contains(w.out.status.reason, "landed safely")) << w.out.status.reason;
}

// ---- Reasons (issue 20, item 6) -----------------------------------------------------------------

TEST(MissionFsm, ReasonAlwaysNamesTheLatestRefusedGoal) {
  World w;
  w.fsm.set_occupancy_check([](const Eigen::Vector3d& p) { return p.x() > 4.0 && p.x() < 5.0; });
  w.send_goal(Eigen::Vector3d(100.0, 0.0, 0.0));
  EXPECT_TRUE(contains(w.out.status.reason, "(100.00, 0.00, 0.00)")) << w.out.status.reason;
  const uint64_t seq = w.out.status.reason_seq;
  w.step(Eigen::Vector3d(4.5, 1.0, 0.0));
  EXPECT_TRUE(contains(w.out.status.reason, "(4.50, 1.00, 0.00)")) << w.out.status.reason;
  EXPECT_FALSE(contains(w.out.status.reason, "100.00")) << w.out.status.reason;
  EXPECT_GT(w.out.status.reason_seq, seq);
  Inputs in;
  in.refused_goal = "(7.00, 0.00, 0.00) is outside the map bounds";
  w.now_ns += 20'000'000;
  w.robot.stamp_ns = w.now_ns;
  in.odometry = w.robot;
  w.out = w.fsm.update(in, w.now_ns);
  EXPECT_EQ(w.out.status.reason, "goal refused: (7.00, 0.00, 0.00) is outside the map bounds");
  EXPECT_EQ(w.out.status.last_goal_result, GoalResult::kRefusedByCaller);
  // The same refusal again is a new event.
  const uint64_t seq2 = w.out.status.reason_seq;
  w.step(Eigen::Vector3d(4.5, 1.0, 0.0));
  w.step(Eigen::Vector3d(4.5, 1.0, 0.0));
  EXPECT_EQ(w.out.status.reason_seq, seq2 + 2);
  // Huge coordinates print compactly.
  w.step(Eigen::Vector3d(1e308, 0.0, 0.0));
  EXPECT_TRUE(contains(w.out.status.reason, "(1e+308, 0.00, 0.00)")) << w.out.status.reason;
  EXPECT_LT(w.out.status.reason.size(), 100u);
}

TEST(MissionFsm, RefusalInAnExhaustedHoldIsNotRewrittenByTheHold) {
  Config c;
  c.max_hold_recoveries = 0;
  World w(c);
  ASSERT_TRUE(reach_tracking(w, kCrawlApproach));
  w.robot.position_m.y() += 0.8;
  w.step();
  ASSERT_EQ(w.fsm.state(), MissionState::kHold);
  w.run_for(2.0);
  EXPECT_TRUE(contains(w.out.status.reason, "no retries left")) << w.out.status.reason;
  w.step(Eigen::Vector3d(100.0, 0.0, 0.0));
  w.run_for(2.0);
  EXPECT_EQ(w.out.status.reason,
            "goal refused: (100.00, 0.00, 0.00) is outside the mission bounds; stopped the "
            "mission to (4.00, 0.00, 0.00)");
}

TEST(TrajectorySampling, MatchesSpline) {
  const HybridTrajectory traj = make_trajectory({{0, 0, 0}, {1, 0, 0}, {1, 0, 1}}, 0);
  const TrajectorySample s = sample(traj, 0.7);
  EXPECT_TRUE(s.position_m.isApprox(traj.spline.position(0.7)));
  EXPECT_TRUE(s.velocity_mps.isApprox(traj.spline.velocity(0.7)));
  EXPECT_EQ(traj.mode_at(0.0), SegmentMode::kGround);
  EXPECT_EQ(traj.mode_at(traj.end_time_s()), SegmentMode::kAir);
}

}  // namespace
}  // namespace hyfcq::mode_manager
