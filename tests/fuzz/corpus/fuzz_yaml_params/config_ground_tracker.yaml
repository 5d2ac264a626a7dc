# Parameters of the ground_tracker component (paper Sect. V-A, terrestrial tracking law), with
# their defaults written out. `hyfcq component describe ground_tracker` prints types and ranges.
# Unknown keys are an error. Used as `params: ../ground_tracker.yaml` in a system file.
#
#   psi_dot = K_y (lambda_d e_psi_d + lambda_p e_psi_p),  lambda_d + lambda_p = 1
#   V_t     = |v_d + K_p p_e|                       (x-y)
#   F_thr   = K_thr (V_t - b) / a, in [0, throttle_max]   with the crawl map V = a F_thr + b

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
# Odometry plausibility gate (components/common odometry_gate.hpp; issue 8)
odometry_gate_max_speed_mps: 10.0        # [m/s] speed bound; also bounds position steps, [0.1, 100]
odometry_gate_jump_margin_m: 0.3         # [m] step allowed beyond max speed x dt, [0, 100]
odometry_gate_quaternion_tolerance: 0.05 # [-] allowed | |q| - 1 |, [1e-6, 0.5]
odometry_gate_reanchor_after: 5          # [-] consecutive consistent jumps that re-anchor, [1, 1000]
