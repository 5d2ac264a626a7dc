# Parameters of the mode_manager component (paper Alg. 2, Sect. V-C: hybrid mission state
# machine), with their defaults written out. `hyfcq component describe mode_manager` prints types
# and ranges. Unknown keys are an error. Used as `params: ../mode_manager.yaml` in a system file.
#
# Per update, with setpoint i sampled at the current time and i+1 lookahead_step_s later:
#   z_i < z_thr <= z_i+1  -> STOP_FOR_TAKEOFF -> CRAWL_TO_FLY -> TAKEOFF -> HOVER -> REPLAN
#   z_i >= z_thr > z_i+1  -> STOP_FOR_LANDING (brake to a hover) -> LAND -> FLY_TO_CRAWL -> REPLAN
# A ground goal behind the crawler within its turning radius -> TURN_AROUND (forward loop) -> REPLAN.
# Failsafes (stale odometry, silent/failing/lost planner, refused trajectory or goal, tracking
# error, timeouts) -> HOLD with a reason on mission_status; in the air every HOLD ends after
# air_hold_timeout_s in a safe landing (in place if free below, else back along the flown path)
# -> GOAL_FAILED.

# --- component loop and outputs
rate_hz: 50.0                      # [Hz] state machine update / setpoint rate, [1, 1000]
status_rate_hz: 5.0                # [Hz] mission_status rate (also on every transition), [0.1, 100]
active_tracker_rate_hz: 2.0        # [Hz] active_tracker republish rate (also on change), [0.1, 100]
plan_start_delay_s: 0.0            # [s] PlanRequest.start_time_ns = request time + this, [0, 10]
planner_lost_grace_s: 1.0          # [s] with planner_status liveliness lost, a request unanswered this
                                   #     long fails with "planner lost" (-> retries -> HOLD), [0, 60]
trajectory_start_tolerance_s: 5.0  # [s] trajectories starting further in the past/future are refused, [0.01, 3600]
goal_clearance_m: 0.25             # [m] goals with an occupied map voxel within this box are refused;
                                   #     also the clearance of the turn-around loop and of the column
                                   #     below a safe landing (robot radius 0.2 m + 0.05 m), [0, 5]
exit_on_goal_reached: false        # request process shutdown (exit code 0) when the goal is reached
mission_timeout_s: 0.0             # [s] request shutdown (exit code 3) this long after start; 0 = never

# --- trajectory sampling
lookahead_step_s: 0.1              # [s] time from setpoint i to i+1 (junction test)
min_speed_for_yaw_mps: 0.05        # [m/s] below this setpoint speed the yaw is held
max_yaw_rate_radps: 3.141592653589793  # [rad/s] clamp on the setpoint yaw rate

# --- goal
bounds_min_m: [-50.0, -50.0, -0.5]  # [m] accepted goal box (world); goals outside the map's
bounds_max_m: [50.0, 50.0, 5.0]     #     bounds are refused as well once a map arrived
goal_tolerance_m: 0.15             # [m] x-y distance for GOAL_REACHED
goal_height_tolerance_m: 0.3       # [m] |dz| for GOAL_REACHED

# --- safety
odom_timeout_s: 0.5                # [s] odometry older than this -> HOLD (recovers by itself)
plan_timeout_s: 2.0                # [s] planner answer deadline per request
max_plan_retries: 2                # [-] extra requests after the first before HOLD
plan_retry_delay_s: 0.5          # [s] wait after a planner failure answer before the retry, [0, 10]
max_tracking_error_ground_m: 0.5   # [m] x-y tracking error limit on the ground -> HOLD
max_tracking_error_air_m: 1.0      # [m] 3-D tracking error limit in the air -> HOLD
trajectory_end_grace_s: 3.0        # [s] after the trajectory end without the goal -> REPLAN
hold_recover_delay_s: 1.0          # [s] time in a recoverable HOLD before REPLAN
max_hold_recoveries: 2             # [-] automatic recoveries per goal
hold_on_planner_lost: true         # HOLD while the planner is lost, REPLAN when it is back
planner_probe_period_s: 1.0        # [s] probe plan requests while the planner is lost
airborne_z_m: 0.3                  # [m] in IDLE (after a restart): morph FLY and z above = in the air

# --- ground <-> air transitions
stop_speed_mps: 0.05               # [m/s] "stopped" for STOP_FOR_TAKEOFF
stop_timeout_s: 3.0                # [s]
morph_timeout_s: 5.0               # [s] servo fold/unfold deadline
morph_command_repeat_s: 0.5        # [s] morph command repeated while not started (the bridge
                                   #     refuses it while it still thinks "airborne"), [0.05, 10]
takeoff_height_m: 1.0              # [m] climb above the morph point
takeoff_speed_mps: 0.3             # [m/s] climb rate (px4ctrl's takeoff_land_speed)
takeoff_tolerance_m: 0.1           # [m] take-off reached when z >= target - this
takeoff_timeout_s: 15.0            # [s]
takeoff_liftoff_height_m: 0.05     # [m] until z rose this far: the aerial tracker spools up to
                                   #     lift-off and the climb reference waits (est.)
takeoff_ref_lead_m: 0.1            # [m] the climb reference leads z by at most this (est.)
hover_duration_s: 1.0              # [s] HOVER before REPLAN
land_speed_mps: 0.3                # [m/s] descent rate
land_ref_undershoot_m: 0.3         # [m] the descent reference stops this far below z
touchdown_ref_gap_m: 0.2           # [m] touchdown needs z - z_ref >= this ...
touchdown_speed_mps: 0.1           # [m/s] ... and |v_z| < this ...
touchdown_hold_s: 0.5              # [s] ... both held this long
land_timeout_s: 20.0               # [s]
touchdown_needs_autopilot_landed: true  # LAND: touchdown also needs the bridge's autopilot_state.landed while fresh
autopilot_state_timeout_s: 1.5     # [s] older = unknown (PX4 status at 2 Hz), [0.1, 60]

# --- braking before the descent at the air-ground junction (STOP_FOR_LANDING)
land_brake_speed_mps: 0.1          # [m/s] braked below this horizontal speed ..., [0.01, 5]
land_brake_tolerance_m: 0.15       # [m] ... within this x-y distance of the junction point, [0.01, 5]
land_brake_timeout_s: 4.0          # [s] then descend anyway, [0.1, 60]
land_facing_ground_route_m: 0.0    # [m] > 0: also turn to the ground route's heading (first point this far) before descending; exploration files: 0.5, [0, 10]
land_yaw_tolerance_rad: 0.15       # [rad] ... facing it within this, [0.01, 3.2]

# --- turn-around on the ground (TURN_AROUND): the crawler cannot pivot
turn_around_enabled: true
turn_around_radius_m: 0.5          # [m] loop radius = hybrid_planner min_turning_radius_m, [0.05, 5]
turn_around_goal_distance_m: 0.8   # [m] goal straight ahead at least this far afterwards, [0.1, 10]
turn_around_trigger_m: 1.0         # [m] ground goal behind within this -> turn around first (2 R), [0.1, 20]
turn_around_speed_mps: 0.25        # [m/s] loop speed, [0.01, 2]
turn_around_acceleration_mps2: 0.5 # [m/s^2] loop speed ramp, [0.01, 5]
turn_around_check_spacing_m: 0.1   # [m] map checks along the loop, [0.01, 1]
max_turn_arounds: 2                # [-] per goal, then GOAL_FAILED, [0, 10]
final_approach_max_m: 0.5          # [m] planner failed for a ground goal ahead within this -> crawl the final arc, [0, 5]
max_takeoff_recoveries: 1          # [-] ground planning failed after its retries -> take off in place (column above free), plan from the air; per goal, [0, 10]

# --- every HOLD in the air ends in a safe landing (then GOAL_FAILED with the reason)
air_hold_timeout_s: 15.0           # [s] [1, 600]
landing_column_step_m: 0.1         # [m] map checks below the vehicle, [0.02, 1]
breadcrumb_spacing_m: 0.3          # [m] flown path recorded every this, [0.05, 5]
max_breadcrumbs: 200               # [-] oldest dropped, [1, 10000]
return_speed_mps: 0.3              # [m/s] flight back to a spot free below, [0.05, 2]
return_acceleration_mps2: 0.5      # [m/s^2] [0.05, 5]
return_tolerance_m: 0.2            # [m] arrived at the landing spot, [0.02, 2]
return_timeout_margin_s: 10.0      # [s] flight back deadline = profile duration + this, [0, 600]
max_transition_log: 1000           # [-] transitions kept in memory
# Odometry plausibility gate (components/common odometry_gate.hpp; issue 8)
odometry_gate_max_speed_mps: 10.0        # [m/s] speed bound; also bounds position steps, [0.1, 100]
odometry_gate_jump_margin_m: 0.3         # [m] step allowed beyond max speed x dt, [0, 100]
odometry_gate_quaternion_tolerance: 0.05 # [-] allowed | |q| - 1 |, [1e-6, 0.5]
odometry_gate_reanchor_after: 5          # [-] consecutive consistent jumps that re-anchor, [1, 1000]
