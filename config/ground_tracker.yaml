# Parameters of the ground_tracker component (paper Sect. V-A, terrestrial tracking law), with
# their defaults written out. `hyfcq component describe ground_tracker` prints types and ranges.
# Unknown keys are an error. Used as `params: ../ground_tracker.yaml` in a system file.
#
#   psi_dot = K_y (lambda_d e_psi_d + lambda_p e_psi_p),  lambda_d + lambda_p = 1
#   V_t     = |v_d + K_p p_e|                       (x-y)
#   F_thr   = K_thr (V_t - b) / a, in [0, throttle_max]   with the crawl map V = a F_thr + b
#
# mode: paper runs exactly this. mode: improved adds (each switchable, README "Ground tracker:
# paper law and improved law"): psi_dot += psi_dot_d (feed-forward of the reference yaw rate),
# a identified online by RLS (prior: speed_per_throttle_mps), the odometry pose predicted over
# its age, a lead of the reference velocity against the speed lag, and (off by default) the
# yaw-rate effectiveness k identified online, psi_dot divided by it.

mode: improved               # paper | improved
# --- loop and safety
rate_hz: 100.0               # [Hz] control loop rate, range [1, 1000]
status_period_s: 0.5         # [s] component_status period (2 Hz), range [0.01, 60]
setpoint_timeout_s: 0.2      # [s] |now - setpoint stamp| above -> zero command, [0.001, 10]
odometry_timeout_s: 0.1      # [s] |now - odometry stamp| above -> zero command, [0.001, 10]

# --- yaw-rate law
k_y: 8.0                     # [1/s] K_y, yaw-rate gain, [0, 50]
yaw_rate_max_radps: 2.0      # [rad/s] limit on |psi_dot|, [0, 10]
position_deadband_m: 0.02    # [m] |p_e| below: lambda_p = 0 (position bearing ignored), [0, 10]
position_error_threshold_m: 0.15  # [m] |p_e| above: lambda_p = lambda_p_large_error, [0, 10]
lambda_p_small_error: 0.2    # [-] lambda_p between deadband and threshold, [0, 1]
lambda_p_large_error: 0.8    # [-] lambda_p above the threshold (large error), [0, 1]
weight_blend_width_m: 0.05   # [m] linear ramp at each weight switch; 0 = hard switch, [0, 10]
ignore_small_error_behind: true  # small errors behind the robot do not turn it (not in the paper)
setpoint_rest_speed_mps: 0.05   # [m/s] |v_d| up to this: setpoint at rest ("behind" = |e_psi_p| > pi/2), [0, 10]
behind_angle_moving_rad: 2.356194490192345  # [rad] "behind" for a moving setpoint (3 pi/4), [pi/2, pi]

# --- adaptive throttle
k_p: 2.0                     # [1/s] K_p in V_t, [0, 50]
k_thr: 1.0                   # [-] K_thr, throttle gain, [0, 10]
speed_per_throttle_mps: 6.838   # [m/s] a of V = a F_thr + b (paper's regression), [0.001, 100]
speed_offset_mps: 0.0016     # [m/s] b of V = a F_thr + b (paper's regression), [-1, 1]
throttle_max: 0.2            # [-] crawl throttle cap (paper: 0.2), [0, 0.2]
turn_throttle_full_rad: 0.6  # [rad] heading error up to which the throttle is unscaled, [0, 4]
turn_throttle_zero_rad: 1.5  # [rad] heading error from which the throttle is 0 (turn first), [0, 4]
turn_min_speed_mps: 0.15     # [m/s] creep speed while turning round a large error (no pivoting), [0, 1.3]

# --- improved law only (mode: improved)
# online crawl map: RLS on the slope a of V = a F_thr + b (b fixed), quasi-steady samples only
estimate_speed_map: true     # identify a online (false: use speed_per_throttle_mps)
speed_map_min_mps: 3.0       # [m/s] lower bound on the identified a, [0.001, 100]
speed_map_max_mps: 12.0      # [m/s] upper bound on the identified a, [0.001, 100]
speed_map_forgetting_factor: 0.998  # [-] RLS forgetting per accepted sample (~5 s memory at 100 Hz), [0.5, 1]
speed_map_initial_covariance: 50.0  # [1/throttle^2] RLS covariance at start and on reset, [1e-6, 1e6]
speed_map_max_covariance: 100.0     # [1/throttle^2] cap on the RLS covariance, [1e-6, 1e6]
speed_map_min_throttle: 0.03        # [-] lagged throttle below: no update (no excitation), [0.001, 0.2]
speed_map_time_constant_s: 0.2      # [s] speed lag that pairs throttle with measured speed, [0.001, 5]
speed_map_steady_window_s: 0.3      # [s] throttle must have been steady this long, [0, 5]
speed_map_steady_tolerance: 0.6     # [-] allowed (max - min) / lagged throttle in that window, [0, 10]
speed_map_max_age_s: 0.5            # [s] odometry older than this vs the newest command: not paired, [0.01, 5]
speed_map_outlier_mps: 0.3          # [m/s] |speed residual| above: refused, [0.001, 10]
speed_map_outlier_reset_count: 50   # [-] outliers in a row that reset the covariance, [1, 100000]
# online yaw-rate effectiveness k (measured yaw rate = k x lagged commanded yaw rate; skid-steer
# slip gives k < 1): RLS, prior 1, quasi-steady samples only; the commanded yaw rate is divided by k
yaw_gain_estimation: false          # identify k online (false: k = 1, the law as before). Off: README "Ground tracker: paper law and improved law"
yaw_gain_min: 0.3                   # [-] lower bound on the identified k, [0.05, 1]
yaw_gain_max: 1.5                   # [-] upper bound on the identified k, [1, 5]
yaw_gain_forgetting_factor: 0.998   # [-] RLS forgetting per accepted sample (~5 s memory at 100 Hz), [0.5, 1]
yaw_gain_initial_covariance: 1.0    # [s^2/rad^2] RLS covariance at start and on reset, [1e-6, 1e6]
yaw_gain_max_covariance: 2.0        # [s^2/rad^2] cap on the RLS covariance, [1e-6, 1e6]
yaw_gain_min_rate_radps: 0.2        # [rad/s] |lagged commanded yaw rate| below: no update (no excitation), [0.001, 10]
yaw_gain_time_constant_s: 0.2       # [s] yaw-rate lag that pairs command with measured yaw rate, [0.001, 5]
yaw_gain_steady_window_s: 0.3       # [s] yaw-rate command must have been steady this long, [0, 5]
yaw_gain_steady_tolerance: 0.6      # [-] allowed (max - min) / |lagged command| in that window, [0, 10]
yaw_gain_max_age_s: 0.5             # [s] odometry older than this vs the newest command: not paired, [0.01, 5]
yaw_gain_outlier_radps: 0.6         # [rad/s] |yaw-rate residual| above: refused, [0.001, 10]
yaw_gain_outlier_reset_count: 50    # [-] outliers in a row that reset the covariance, [1, 100000]
# yaw-rate feed-forward psi_dot_d, differenced from successive setpoint yaws
yaw_rate_feedforward: true
feedforward_time_constant_s: 0.05   # [s] low-pass on the differenced rate and acceleration, [0, 5]
feedforward_max_gap_s: 0.1          # [s] setpoint gap that restarts the differencing, [0.001, 10]
# odometry latency: predict the pose over (now - odometry stamp) + extra with its v and yaw rate
predict_latency: true
extra_prediction_s: 0.0             # [s] added to the odometry age, [0, 1]
max_prediction_s: 0.2               # [s] limit on the prediction horizon, [0, 1]
# speed lead: V_t = |v_d + T (d|v_d|/dt) v_d/|v_d| + K_p p_e|, rates differenced from successive setpoints
speed_lead_time_s: 0.3              # [s] lead T (about speed lag + odometry latency), [0, 2]
acceleration_limit_mps2: 3.0        # [m/s^2] bound on the differenced a_d, [0.01, 100]
# turn-capability governor (issue 13): the achievable yaw rate per direction, identified online
# as what the robot reaches while the command sits near yaw_rate_max_radps; the speed target is
# limited to max(|v_d|, margin x that / curvature); with retime_max_lag_s > 0 the reference is
# also retimed (tracked at a virtual time that slows down where it needs more turn rate, and
# catches up where it can): on the path, but late
turn_governor: true
turn_capability_prior_radps: 1.2              # [rad/s] before anything is identified (est., README), [0.05, 10]
turn_capability_min_radps: 0.2                # [rad/s] lower bound on the identified value, [0.01, 10]
turn_capability_saturated_fraction: 0.9       # [-] |lagged command| from this x yaw_rate_max_radps on is "the largest command", [0.05, 1]
turn_capability_min_speed_mps: 0.3            # [m/s] learn only above this forward speed (no-pivot limit below), [0, 5]
turn_capability_time_constant_s: 0.2          # [s] yaw-rate lag the command is compared through, [0, 5]
turn_capability_shortfall_radps: 0.1          # [rad/s] not following: |lagged cmd| - |measured| > max(this, fraction x |lagged cmd|), [0, 10]
turn_capability_shortfall_fraction: 0.15      # [-] relative part of that test, [0, 0.99]
turn_capability_window_s: 0.15                # [s] the shortfall must last this long, [0, 5]
turn_capability_filter_time_constant_s: 0.3   # [s] low-pass of the estimate towards the measured rate, [0, 10]
turn_capability_measurement_time_constant_s: 0.1  # [s] low-pass of the measured yaw rate, [0, 5]
retime_turn_margin: 0.95         # [-] fraction of the achievable yaw rate the reference may ask for, [0.05, 1]
retime_speed_margin: 0.9         # [-] fraction of the speed at the throttle cap the reference may ask for, [0.05, 1]
retime_max_rate: 1.5             # [-] bound on d tau/dt while catching up, [1, 5]
retime_min_rate: 0.1             # [-] bound below on d tau/dt while the reference moves, [0.01, 1]
retime_catch_up_time_s: 1.0      # [s] the time lag closes with this time constant, [0.05, 60]
retime_preview_s: 0.5            # [s] look-ahead over the known setpoints while lagging, [0, 10]
retime_history_s: 30.0           # [s] setpoints kept, [0.1, 600]
retime_max_lag_s: 0.0            # [s] bound on the time lag; 0 = no retiming, speed limit only (README), [0, 600]
retime_max_gap_s: 0.2            # [s] setpoint gap that restarts the retiming, [0.001, 10]
retime_jump_m: 0.3               # [m] setpoint step beyond |v| dt + this (a new plan) restarts it, [0, 100]
retime_follow_gain: 2.0          # [1/s] pull of the retimed reference point to the robot while it lags, [0, 50]
retime_follow_lead_m: 0.1        # [m] the retimed point may lead the robot by this along the path, [0, 10]
retime_snap_lag_s: 0.02          # [s] a lag below this closes at once when not limited, [0, 1]

# Odometry plausibility gate (components/common odometry_gate.hpp; issue 8)
odometry_gate_max_speed_mps: 10.0        # [m/s] speed bound; also bounds position steps, [0.1, 100]
odometry_gate_jump_margin_m: 0.3         # [m] step allowed beyond max speed x dt, [0, 100]
odometry_gate_quaternion_tolerance: 0.05 # [-] allowed | |q| - 1 |, [1e-6, 0.5]
odometry_gate_reanchor_after: 5          # [-] consecutive consistent jumps that re-anchor, [1, 1000]
