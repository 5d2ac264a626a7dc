#pragma once
/// @file The mode manager of the paper (Alg. 2, Sect. V-C) as a pure, time-driven state machine.
/// No DDS headers, no threads, no clock of its own: the caller passes every input and the time
/// to update(). Deterministic: the same inputs and times give the same outputs.
///
/// Alg. 2 per update, with setpoint i sampled from the trajectory at the current time and
/// setpoint i+1 one lookahead_step_s later (z_thr = the trajectory's z_threshold_m):
///   z_i < z_thr ≤ z_{i+1}   → STOP_FOR_TAKEOFF → CRAWL_TO_FLY → TAKEOFF → HOVER → REPLAN
///   z_i ≥ z_thr > z_{i+1}   → STOP_FOR_LANDING → LAND → FLY_TO_CRAWL → REPLAN
///   z_i ≥ z_thr             → FLY_TRACKING   (aerial tracker)
///   otherwise               → CRAWL_TRACKING (ground tracker)
/// until the goal is within goal_tolerance_m (x-y) and goal_height_tolerance_m (z) → GOAL_REACHED.
/// STOP_FOR_LANDING hovers at the junction point until the horizontal speed is below
/// land_brake_speed_mps within land_brake_tolerance_m of it (or land_brake_timeout_s passed),
/// so the vehicle does not touch down still moving forward.
///
/// Turn-around (the crawler cannot pivot; the planner's ground search only drives forward): on
/// the ground, before a plan for a ground goal that is behind the robot within
/// turn_around_trigger_m or inside one of its turning circles, and when the planner fails for a
/// ground goal behind the robot, the FSM crawls a forward loop of radius turn_around_radius_m
/// (TURN_AROUND, manoeuvres.hpp) that ends with the goal straight ahead at least
/// turn_around_goal_distance_m away, then REPLANs. The loop is checked against the occupancy
/// check (with its clearance) every turn_around_check_spacing_m; at most max_turn_arounds per
/// goal, then the planner's failure ends in GOAL_FAILED (stopped on the ground).
/// Final approach: when the planner fails for a ground goal ahead within final_approach_max_m
/// (a B-spline over a few centimetres breaks the crawl limit; seen after a landing 0.16 m short
/// of the goal), the FSM crawls the one forward arc of radius ≥ turn_around_radius_m that ends
/// on the goal, in the TURN_AROUND state, and counts it as one of the goal's turn-arounds.
/// Take-off recovery (issue 15): when the planner still fails on the ground after its retries
/// (a crawler boxed in by what a new map shows, facing a wall it cannot turn away from), and the
/// column above the robot is free up to takeoff_height_m (the occupancy check, with its
/// clearance), the FSM takes off in place (STOP_FOR_TAKEOFF ... HOVER) and plans from the air,
/// where the search is not bound to the crawler's heading; at most max_takeoff_recoveries per
/// goal, then HOLD as before.
///
/// Failsafes → HOLD (ground: ground setpoint at the held position with zero velocity; air: aerial
/// setpoint at the held position; while morphing: no tracker). HOLD carries a cause and a reason:
///   odometry older than odom_timeout_s, planner silent for plan_timeout_s or failing (both
///   retried max_plan_retries times first), tracking error above the ground/air limit, morph not
///   finished within morph_timeout_s, stop/takeoff/landing not finished within their timeouts,
///   a new goal refused during a mission (the latest command wins: the old goal is dropped).
/// HOLDs for stale odometry and tracking error recover by themselves (REPLAN once odometry is
/// fresh, after hold_recover_delay_s, at most max_hold_recoveries times per goal); the others
/// wait for a new goal.
/// Every HOLD in the air ends after air_hold_timeout_s (with fresh odometry) in a safe landing:
/// if the column below the vehicle is free (occupancy check every landing_column_step_m down
/// to the ground) it lands in place, else it flies back along the flown path (breadcrumbs every
/// breadcrumb_spacing_m, the take-off climb included) to the newest spot that is free below
/// (FLY_TO_LANDING_SPOT), then LAND → FLY_TO_CRAWL → GOAL_FAILED with the reason.
/// A lost planner (Inputs::planner_alive = false, hold_on_planner_lost) holds in the states
/// that follow or wait for a plan (tracking, PLANNING, REPLAN): the trajectory's author is gone
/// and nobody could re-plan around a new obstacle. While held, a probe request goes out every
/// planner_probe_period_s (a planner that was frozen, not restarted, proves itself alive with
/// its answer; answers to probes are ignored). The HOLD recovers (REPLAN from the held pose)
/// hold_recover_delay_s after the planner is alive again (time for a restarted planner to get
/// its map); these recoveries do not use max_hold_recoveries.
/// Status::reason always describes the latest event (transition, refusal, retry).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/bspline.hpp"
#include "hyfcq/common/climb_detector.hpp"
#include "hyfcq/common/mission_state.hpp"
#include "hyfcq/common/references.hpp"
#include "hyfcq/mode_manager/manoeuvres.hpp"

namespace hyfcq::mode_manager {

/// The mission states are shared with everything that reads MissionStatus (common).
using hyfcq::MissionState;
using hyfcq::to_string;

enum class ActiveTracker : uint8_t { kNone = 0, kGround, kAerial };
enum class MorphCommand : uint8_t { kNone = 0, kCrawl, kFly };
enum class MorphConfiguration : uint8_t { kUnknown = 0, kCrawl, kMorphing, kFly };

enum class GoalResult : uint8_t {
  kNone = 0,
  kAccepted,
  kRefusedNonFinite,
  kRefusedOutOfBounds,
  kRefusedOccupied,
  kRefusedNoOdometry,  ///< no fresh odometry to plan from
  kRefusedByCaller,    ///< refused before the FSM (Inputs::refused_goal, e.g. outside the map)
};

enum class HoldCause : uint8_t {
  kNone = 0,
  kOdometryStale,
  kPlannerTimeout,
  kPlannerFailure,
  kInvalidTrajectory,
  kTrackingError,
  kStopTimeout,
  kMorphTimeout,
  kTakeoffTimeout,
  kLandTimeout,
  kPlannerLost,    ///< the planner process is gone (planner_status liveliness lost)
  kGoalRefused,    ///< a new goal was refused: the old one is dropped (the latest command wins)
  kNoLandingSpot,  ///< in the air, nothing free below here or along the way back
  kReturnTimeout,  ///< the flight back to the landing spot did not arrive in time
  kReplanFailed,   ///< while tracking, the planner's re-plan for a new map failed or was refused
};

const char* to_string(ActiveTracker tracker);
const char* to_string(MorphCommand command);
const char* to_string(MorphConfiguration configuration);
const char* to_string(GoalResult result);
const char* to_string(HoldCause cause);

/// Parameters. Times in seconds, lengths in metres, world frame z up with the ground at z = 0.
struct Config {
  // Trajectory sampling.
  double lookahead_step_s{0.1};        ///< time from setpoint i to i+1 (junction test) [s]
  double min_speed_for_yaw_mps{0.05};  ///< below: the setpoint yaw is held [m/s]
  double max_yaw_rate_radps{kPi};      ///< clamp on the setpoint yaw rate [rad/s]
  // Goal.
  Eigen::Vector3d bounds_min_m{-50.0, -50.0, -0.5};  ///< accepted goal box [m]
  Eigen::Vector3d bounds_max_m{50.0, 50.0, 5.0};
  double goal_tolerance_m{0.15};        ///< x-y distance for GOAL_REACHED [m]
  double goal_height_tolerance_m{0.3};  ///< |dz| for GOAL_REACHED [m]
  // Safety.
  double odom_timeout_s{0.5};               ///< odometry age limit [s]
  double plan_timeout_s{2.0};               ///< planner answer deadline per request [s]
  int max_plan_retries{2};                  ///< extra requests after the first [-]
  /// Wait between a planner's failure answer and the retry [s]. A planner that answers at once
  /// (e.g. "no map received yet" right after a restart) would otherwise use up every retry
  /// within a few milliseconds, before its map arrives (seen in the planner-kill fault test).
  double plan_retry_delay_s{0.5};
  double max_tracking_error_ground_m{0.5};  ///< x-y error limit on the ground [m]
  double max_tracking_error_air_m{1.0};     ///< 3-D error limit in the air [m]
  double trajectory_end_grace_s{3.0};       ///< after the end without the goal → replan [s]
  double hold_recover_delay_s{1.0};         ///< time in a recoverable HOLD before REPLAN [s]
  int max_hold_recoveries{2};               ///< automatic recoveries per goal [-]
  bool hold_on_planner_lost{true};          ///< HOLD while the planner is lost (see above)
  double planner_probe_period_s{1.0};       ///< probe requests while the planner is lost [s]
  /// In IDLE (e.g. after a restart of the mode manager) the vehicle counts as airborne when the
  /// morph state is FLY and the odometry is this high: plans then start in the air and holds
  /// hover with the aerial tracker [m].
  double airborne_z_m{0.3};
  // Transitions.
  double stop_speed_mps{0.05};  ///< "stopped" for STOP_FOR_TAKEOFF [m/s]
  double stop_timeout_s{3.0};
  double morph_timeout_s{5.0};      ///< servo fold/unfold deadline [s]
  /// While morphing, the morph command is issued again this often as long as the mechanism
  /// has neither started nor finished (the command was refused or lost): the bridge refuses a
  /// morph while its airborne detector still says "airborne", which after a touchdown can lag
  /// the FSM's own touchdown detection (issue 13, wall seed 13 on `nominal`) [s] (est.: the
  /// bridge's landed time 0.5 s).
  double morph_command_repeat_s{0.5};
  double takeoff_height_m{1.0};     ///< climb above the morph point [m]
  double takeoff_speed_mps{0.3};    ///< px4ctrl's takeoff_land_speed [m/s]
  double takeoff_tolerance_m{0.1};  ///< reached when z ≥ target - this [m]
  double takeoff_timeout_s{15.0};
  /// Lift-off: until z has risen this far above the morph point the aerial setpoint asks the
  /// tracker to spool up (AerialSetpoint::liftoff_spool) and the climb ramp waits [m] (est.).
  double takeoff_liftoff_height_m{0.05};
  /// The climb reference never leads the vehicle by more than this, so a slow lift-off or a
  /// slow climb cannot wind the reference up and end in an overspeed [m] (est.).
  double takeoff_ref_lead_m{0.1};
  double hover_duration_s{1.0};       ///< HOVER before REPLAN [s]
  double land_speed_mps{0.3};         ///< descent rate [m/s]
  double land_ref_undershoot_m{0.3};  ///< the descent reference stops this far below z [m]
  double touchdown_ref_gap_m{0.2};    ///< touchdown needs z - z_ref ≥ this ... [m]
  double touchdown_speed_mps{0.1};    ///< ... and |v_z| < this ... [m/s]
  double touchdown_hold_s{0.5};       ///< ... both held this long [s]
  double land_timeout_s{20.0};
  /// Touchdown also needs the autopilot side to say "landed" while its state is fresh: the
  /// bridge refuses the morph while it counts the vehicle airborne, and a vehicle held by PX4
  /// a few cm above the floor (its tracker dead) looks at rest under the descending reference
  /// (fault campaign seed 2027 run 15: the FSM "landed" at z 0.12 m, the morph was refused).
  bool touchdown_needs_autopilot_landed{true};
  double autopilot_state_timeout_s{1.5};  ///< older = unknown (PX4 status at 2 Hz: 3 samples) [s]
  // Braking before the descent at the air-ground junction (issue 13).
  double land_brake_speed_mps{0.1};     ///< "braked": horizontal speed below this ... [m/s] (est.)
  double land_brake_tolerance_m{0.15};  ///< ... within this x-y distance of the junction [m] (est.)
  double land_brake_timeout_s{4.0};     ///< then descend anyway [s] (est.: px4ctrl settles in ~2 s)
  /// STOP_FOR_LANDING also turns the vehicle to the heading of the trajectory's ground part
  /// (its first point this far from the junction) and descends once within
  /// land_yaw_tolerance_rad (or at land_brake_timeout_s): a forward camera then sees the route
  /// the crawler takes after the touchdown (exploration). 0 = off: the yaw is held [m].
  double land_facing_ground_route_m{0.0};
  double land_yaw_tolerance_rad{0.15};  ///< [rad] (est.)
  // Turn-around on the ground (issue 13).
  bool turn_around_enabled{true};
  double turn_around_radius_m{0.5};  ///< loop radius; = hybrid_planner min_turning_radius_m [m]
  double turn_around_goal_distance_m{0.8};  ///< goal ahead at least this far afterwards [m] (est.)
  double turn_around_trigger_m{1.0};        ///< goal behind within this: turn first (2 R) [m]
  double turn_around_speed_mps{0.25};       ///< loop speed [m/s] (est.; yaw rate v/R = 0.5 rad/s)
  double turn_around_acceleration_mps2{0.5};  ///< loop speed ramp [m/s²] (est.)
  double turn_around_check_spacing_m{0.1};    ///< occupancy checks along the loop [m]
  int max_turn_arounds{2};                    ///< per goal [-]
  /// Planner failed for a ground goal ahead within this: crawl the final arc to it [m] (est.:
  /// the planner fitted every goal of 0.3 m and more in a heading sweep; 0 = off).
  double final_approach_max_m{0.5};
  /// Ground planning failed after its retries: take off in place and plan from the air, at
  /// most this often per goal (0 = off) [-].
  int max_takeoff_recoveries{1};
  // Air HOLD timeout and safe landing (issue 20).
  double air_hold_timeout_s{15.0};      ///< every HOLD in the air ends in a safe landing [s]
  double landing_column_step_m{0.1};    ///< occupancy checks below the vehicle [m]
  double breadcrumb_spacing_m{0.3};     ///< flown path recorded every this [m]
  size_t max_breadcrumbs{200};          ///< oldest dropped beyond this [-]
  double return_speed_mps{0.3};         ///< flight back to the landing spot [m/s] (est.)
  double return_acceleration_mps2{0.5};  ///< [m/s²] (est.)
  double return_tolerance_m{0.2};       ///< "arrived" at the landing spot [m]
  double return_timeout_margin_s{10.0};  ///< flight back deadline = profile duration + this [s]
  size_t max_transition_log{1000};  ///< oldest entries are dropped beyond this

  /// Empty string if usable, else a description of the first problem.
  std::string validate() const;
};

// ---- Inputs ----------------------------------------------------------------------------------

struct Odometry {
  int64_t stamp_ns{0};
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  ///< body (FLU) → world
};

struct MorphState {
  MorphConfiguration configuration{MorphConfiguration::kUnknown};
  double progress{0.0};  ///< 0..1 while kMorphing
};

/// The planner's answer to a PlanRequest.
struct PlannerReply {
  uint64_t request_id{0};
  bool success{false};
  std::string reason;
  /// A failure because the planner found no way from this start (not a bad goal, a bad start
  /// or a timeout): a plan from the air may still find one (take-off recovery).
  bool no_way{false};
};

/// A trajectory published by the planner for a PlanRequest.
struct TrajectoryUpdate {
  uint64_t request_id{0};
  HybridTrajectory trajectory;
};

/// Everything that arrived since the previous update (one-shot events) plus the latest samples.
struct Inputs {
  std::optional<Eigen::Vector3d> goal_m;  ///< a new goal [m]
  std::optional<Odometry> odometry;       ///< latest odometry sample, if any new
  std::optional<MorphState> morph;        ///< latest morph state, if any new
  std::optional<PlannerReply> planner_reply;
  std::optional<TrajectoryUpdate> trajectory;
  std::optional<bool> planner_alive;      ///< planner liveliness, when it changed
  /// The autopilot side's "on the ground" (the bridge's airborne detector, autopilot_state),
  /// when a sample arrived. While fresh, LAND's touchdown also needs it (see
  /// Config::touchdown_needs_autopilot_landed).
  std::optional<bool> autopilot_landed;
  /// A goal the caller refused before the FSM (e.g. outside the map), with the reason: counts
  /// as the latest goal command (see HoldCause::kGoalRefused).
  std::optional<std::string> refused_goal;
};

// ---- Outputs ---------------------------------------------------------------------------------

/// For the ground tracker (paper: p_d, v_d, ψ_d).
using GroundSetpoint = GroundReference;

/// For the aerial tracker (px4ctrl's PositionCommand), with the take-off flag.
struct AerialSetpoint : AerialReference {
  /// On the ground at the start of a take-off: the tracker spools up to lift-off.
  bool liftoff_spool{false};
};

/// Request to the hybrid planner: plan from the start state to the goal.
struct PlanRequest {
  uint64_t request_id{0};
  int64_t stamp_ns{0};
  Eigen::Vector3d start_position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d start_velocity_mps{Eigen::Vector3d::Zero()};
  Eigen::Vector3d start_acceleration_mps2{Eigen::Vector3d::Zero()};
  double start_yaw_rad{0.0};
  bool start_in_air{false};
  Eigen::Vector3d goal_m{Eigen::Vector3d::Zero()};
};

struct Transition {
  int64_t stamp_ns{0};
  MissionState from{MissionState::kIdle};
  MissionState to{MissionState::kIdle};
  std::string reason;
};

struct Status {
  MissionState state{MissionState::kIdle};
  bool has_goal{false};
  Eigen::Vector3d goal_m{Eigen::Vector3d::Zero()};
  double distance_to_go_m{0.0};  ///< ‖goal - p‖ (0 without goal or odometry) [m]
  double tracking_error_m{0.0};  ///< in tracking states: setpoint vs odometry [m]
  Transition last_transition;
  std::string reason;  ///< the latest event: why we are in this state / the last refusal
  uint64_t reason_seq{0};  ///< incremented on every change of reason (also to the same text)
  HoldCause hold_cause{HoldCause::kNone};
  GoalResult last_goal_result{GoalResult::kNone};
  uint64_t pending_request_id{0};  ///< 0 when no plan is outstanding
  int plan_attempts{0};            ///< requests sent for the current plan
  int hold_recoveries{0};          ///< automatic recoveries used for this goal
  int turn_arounds{0};             ///< turn-around manoeuvres used for this goal
  bool in_air{false};
  MorphConfiguration morph{MorphConfiguration::kUnknown};
  double odometry_age_s{0.0};   ///< -1 without odometry [s]
  uint64_t rejected_inputs{0};  ///< non-finite odometry, stale/invalid trajectories, …
};

struct Outputs {
  ActiveTracker active_tracker{ActiveTracker::kNone};
  GroundSetpoint ground;                            ///< valid when active_tracker == kGround
  AerialSetpoint aerial;                            ///< valid when active_tracker == kAerial
  MorphCommand morph_command{MorphCommand::kNone};  ///< desired configuration while morphing
  /// Incremented each time morph_command must go out (again): on entering CRAWL_TO_FLY /
  /// FLY_TO_CRAWL, and every morph_command_repeat_s while the morph state is neither the
  /// target nor MORPHING. Publish the command when it or this number changes.
  uint32_t morph_command_issue{0};
  std::optional<PlanRequest> plan_request;          ///< set on the update that issues it
  Status status;
};

/// Returns true if the point [m] is inside an obstacle or closer to one than the robot's
/// clearance (supplied by the caller, e.g. a map). Used for goals, the turn-around loop and the
/// column below the vehicle before a safe landing.
using OccupancyCheck = std::function<bool(const Eigen::Vector3d&)>;

/// Position and derivatives of a trajectory at trajectory time t [s] (clamped to its span).
struct TrajectorySample {
  Eigen::Vector3d position_m, velocity_mps, acceleration_mps2, jerk_mps3;
};
TrajectorySample sample(const HybridTrajectory& trajectory, double t_s);

/// The mode manager. Not thread-safe; call from one executor.
class MissionFsm {
 public:
  /// @throws std::invalid_argument if config.validate() is not empty.
  explicit MissionFsm(const Config& config = Config{}, OccupancyCheck occupied = {});

  void set_occupancy_check(OccupancyCheck occupied) { occupied_ = std::move(occupied); }
  /// First plan request id (default 1). A restarted mode manager starts above the ids of its
  /// previous instance so a latched old trajectory is never taken as the answer to a new request.
  void set_first_request_id(uint64_t id) { next_request_id_ = std::max<uint64_t>(id, 1); }

  /// Consumes the inputs and advances the machine to now_ns [ns] (at most one transition per
  /// call, apart from entry checks). Call periodically (e.g. 50-100 Hz) and on every input.
  Outputs update(const Inputs& inputs, int64_t now_ns);

  MissionState state() const { return state_; }
  /// Transitions so far, oldest first (bounded by Config::max_transition_log).
  const std::vector<Transition>& transitions() const { return log_; }
  const Config& config() const { return config_; }

 private:
  void ingest(const Inputs& in, int64_t now_ns);
  void handle_goal(const Eigen::Vector3d& goal, int64_t now_ns);
  void handle_planner(const Inputs& in, int64_t now_ns);
  void step(int64_t now_ns);
  void step_tracking(int64_t now_ns);
  void step_hold(int64_t now_ns);
  void step_turn_around(int64_t now_ns);
  void step_return(int64_t now_ns);
  void refuse_goal(GoalResult result, const std::string& why, int64_t now_ns);
  /// Starts a turn-around if the geometry needs one (a goal behind within trigger_m) and a loop
  /// is free; true if started.
  bool maybe_turn_around(int64_t now_ns, double trigger_m, const std::string& why);
  /// Starts the final approach arc if the goal is a short way ahead and the arc is free; true
  /// if started.
  bool maybe_final_approach(int64_t now_ns, const std::string& why);
  /// Takes off in place (STOP_FOR_TAKEOFF) to plan from the air if the robot is on the ground
  /// and the column above it is free; true if started.
  bool maybe_take_off_to_replan(int64_t now_ns, const std::string& why);
  /// Heading from the trajectory point at t_s to its first ground point land_facing_ground_route_m
  /// away in x-y; none when off or the ground part is shorter.
  std::optional<double> ground_route_heading(const HybridTrajectory& traj, double t_s) const;
  /// On the ground, in CRAWL, with fresh odometry and a ground goal: a crawl manoeuvre may start.
  bool crawl_manoeuvre_possible(int64_t now_ns) const;
  /// The path is clear of the occupancy check every turn_around_check_spacing_m.
  bool manoeuvre_free(const TurnAroundPath& path) const;
  /// Enters TURN_AROUND along `path`.
  void start_manoeuvre(const TurnAroundPath& path, int64_t now_ns, std::string reason);
  /// Ends the mission safely from the air: land in place, or fly back to a free spot first.
  void land_safely(int64_t now_ns, const std::string& why);
  bool column_free(const Eigen::Vector3d& top_m) const;
  void record_breadcrumb();
  bool goal_on_ground() const;
  void set_reason(std::string reason);
  std::string morph_timeout_reason(const char* target) const;
  /// In CRAWL_TO_FLY / FLY_TO_CRAWL: issues the command again if it was not followed.
  void repeat_morph_command_if_not_followed(MorphConfiguration target, int64_t now_ns);
  /// Alg. 2's wait for the morph (CRAWL_TO_FLY, FLY_TO_CRAWL): true once the mechanism reports
  /// `target`; until then the command is repeated if not followed, and after morph_timeout_s
  /// the FSM holds (HoldCause::kMorphTimeout).
  bool morph_reached(MorphConfiguration target, double in_state_s, int64_t now_ns);
  /// TAKEOFF: lift-off detection and the lead-limited climb reference.
  void step_takeoff_ramp(int64_t now_ns);

  void enter(MissionState to, int64_t now_ns, std::string reason);
  void hold(HoldCause cause, int64_t now_ns, std::string reason);
  void request_plan(MissionState planning_state, int64_t now_ns, const std::string& why);
  void send_request(int64_t now_ns);
  /// A request from the current odometry to the goal, with the next request id.
  PlanRequest make_request(int64_t now_ns);
  void retry_or_hold(HoldCause cause, int64_t now_ns, const std::string& what);
  void accept_trajectory(HybridTrajectory trajectory, int64_t now_ns);
  /// Why a trajectory cannot be tracked from here (empty, ended, starts too far from the
  /// robot), or an empty string.
  std::string trajectory_problem(const HybridTrajectory& traj, int64_t now_ns) const;
  /// While tracking: the planner's re-plan of the tracked request replaces the trajectory
  /// after the checks of trajectory_problem. Refused, the FSM holds (HoldCause::kReplanFailed):
  /// the current trajectory is the one the new map blocks.
  void follow_replan(const HybridTrajectory& traj, int64_t now_ns);

  bool odometry_fresh(int64_t now_ns) const;
  bool goal_reached() const;
  double seconds_in_state(int64_t now_ns) const;
  double trajectory_time_s(int64_t now_ns) const;
  void capture_hold_pose();
  void build_trajectory_setpoints(int64_t now_ns, Outputs* out);
  Outputs make_outputs(int64_t now_ns);

  Config config_;
  OccupancyCheck occupied_;

  MissionState state_{MissionState::kIdle};
  int64_t state_entered_ns_{0};
  std::vector<Transition> log_;
  Transition last_transition_;
  std::string reason_;
  uint64_t reason_seq_{0};
  std::string hold_reason_;  ///< the reason the current HOLD was entered with
  bool no_retries_noted_{false};
  HoldCause hold_cause_{HoldCause::kNone};
  GoalResult last_goal_result_{GoalResult::kNone};
  uint64_t rejected_inputs_{0};

  std::optional<Odometry> odom_;
  MorphState morph_;
  bool planner_alive_{true};
  int64_t planner_alive_since_ns_{0};  ///< when the planner was last seen alive again
  int64_t last_probe_ns_{-1};
  uint64_t first_probe_id_{0};  ///< probe ids of the current planner-lost HOLD: [first, last]
  uint64_t last_probe_id_{0};
  bool in_air_{false};

  std::optional<Eigen::Vector3d> goal_;
  int hold_recoveries_{0};
  int turn_arounds_{0};
  int takeoff_recoveries_{0};
  bool last_failure_no_way_{false};   ///< the last planner failure was PlannerReply::no_way
  bool goal_refused_pending_{false};  ///< refused during a transition: HOLD at its end
  bool aborting_{false};              ///< landing to end the mission (→ GOAL_FAILED)
  std::string abort_reason_;

  // Planning.
  MissionState planning_state_{MissionState::kPlanning};
  uint64_t next_request_id_{1};
  uint64_t pending_request_id_{0};
  uint64_t first_request_id_of_cycle_{0};
  int64_t request_sent_ns_{0};
  std::optional<int64_t> retry_due_ns_;  ///< a delayed retry after a planner failure
  int plan_attempts_{0};
  std::optional<PlanRequest> request_to_emit_;

  // Tracking.
  std::optional<HybridTrajectory> trajectory_;
  uint64_t tracked_request_id_{0};  ///< the request trajectory_ answers
  int replans_followed_{0};         ///< the planner's re-plans followed while tracking
  double yaw_hold_rad_{0.0};
  double tracking_error_m_{0.0};

  // Transition manoeuvres and holds.
  GroundSetpoint ground_sp_;  ///< tracking setpoints of this update
  AerialSetpoint aerial_sp_;
  Eigen::Vector3d hold_position_m_{Eigen::Vector3d::Zero()};
  double hold_yaw_rad_{0.0};
  ActiveTracker hold_tracker_{ActiveTracker::kNone};
  double takeoff_target_z_m_{0.0};
  double takeoff_start_z_m_{0.0};   ///< mean ground z over CRAWL_TO_FLY (else z at TAKEOFF)
  double takeoff_z_filtered_m_{0.0};  ///< low-passed z while waiting for the lift-off
  double ground_z_sum_m_{0.0};       ///< sum of the odometry z over CRAWL_TO_FLY
  int ground_z_samples_{0};
  /// Time constant of the height filter of the lift-off detection [s] (est.: odometry noise
  /// 0.01-0.013 m becomes ~4 mm, a tenth of takeoff_liftoff_height_m).
  static constexpr double kLiftoffHeightFilterS = 0.1;
  ClimbDetector takeoff_climb_;          ///< lift-off seen in the vertical speed
  int64_t takeoff_climb_stamp_ns_{0};    ///< stamp of the last odometry sample it saw
  double takeoff_ref_z_m_{0.0};     ///< the climb reference (lead-limited ramp)
  bool takeoff_lifted_{false};      ///< z rose takeoff_liftoff_height_m above the start
  int64_t takeoff_ramp_ns_{0};      ///< time of the last ramp step
  int64_t touchdown_since_ns_{-1};
  std::optional<bool> autopilot_landed_;  ///< last autopilot_state "landed"
  int64_t autopilot_landed_ns_{0};        ///< when it arrived
  uint32_t morph_issue_{0};        ///< see Outputs::morph_command_issue
  int64_t morph_issued_ns_{0};     ///< when the morph command was last issued
  std::optional<TurnAroundPath> turn_around_;
  std::string turn_around_note_;  ///< why the last maybe_turn_around() did not start one
  SpeedProfile manoeuvre_profile_;
  std::vector<Eigen::Vector3d> breadcrumbs_;  ///< flown positions in the air, oldest first
  std::optional<Polyline> return_path_;
};

}  // namespace hyfcq::mode_manager
