# Parameters of the aerial_tracker component (paper Sect. V-B: px4ctrl-style cascade with an
# online RLS thrust map), with their defaults written out. Gains follow px4ctrl
# (Fast-Drone-250 ctrl_param_fpv.yaml). `hyfcq component describe aerial_tracker` prints types
# and ranges. Unknown keys are an error.

# --- loop and safety
rate_hz: 100.0               # [Hz] control loop rate, range [1, 1000]
status_period_s: 0.5         # [s] component_status period (2 Hz), [0.01, 60]
setpoint_timeout_s: 0.2      # [s] |now - setpoint stamp| above -> hold the position where it
                             #     went stale (level, current yaw), [0.001, 10]
odometry_timeout_s: 0.1      # [s] |now - odometry stamp| above -> zero body rates and the hover
                             #     throttle estimate (library's safe output), [0.001, 10]
thrust_estimation: true      # run the RLS thrust-map estimator on IMU data while active

# --- position / velocity cascade
gravity_mps2: 9.81           # [m/s^2] g, [9, 10]
position_gain_kp: [1.5, 1.5, 1.5]   # [1/s] K_p per world axis x, y, z, each [0, 50]
velocity_gain_kv: [1.5, 1.5, 1.5]   # [1/s] K_v per world axis x, y, z, each [0, 50]
max_position_error_m: 1.0    # [m] clamp on |e_p|, [0.001, 100]
max_velocity_error_mps: 1.0  # [m/s] clamp on |e_v|, [0.001, 100]
max_tilt_rad: 0.5235987755982988  # [rad] tilt limit (30 deg), [0.01, 1.4]
min_collective_acc_mps2: 3.0 # [m/s^2] lower bound of desired a_z and of the collective, [0.1, 30]

# --- attitude / rates
attitude_gain_k_ang: 20.0    # [1/s] K_ang of the quaternion P law, [0, 100]
max_feedback_rate_radps: 4.0 # [rad/s] clamp on each axis of the feedback rate, [0.01, 20]
max_body_rate_radps: 6.0     # [rad/s] clamp on each axis of the output rate, [0.01, 20]

# --- throttle and thrust map (RLS: a_z = k u, hover throttle = g / k)
throttle_min: 0.0            # [-] output throttle lower bound, [0, 1]
throttle_max: 1.0            # [-] output throttle upper bound, [0, 1]
thrust_delay_min_s: 0.035    # [s] an IMU sample pairs with a throttle at least this old, [0, 0.99]
thrust_delay_max_s: 0.045    # [s] ... and at most this old, [0, 0.99]
hover_throttle_initial: 0.3  # [-] hover-throttle guess; RLS start at process start, [0, 1]
hover_throttle_min: 0.1      # [-] lower bound of the estimated hover throttle, [0, 1]
hover_throttle_max: 0.8      # [-] upper bound of the estimated hover throttle, [0, 1]
rls_forgetting_factor: 0.998 # [-] rho^2 (px4ctrl rho2), [0.5, 1]
rls_initial_covariance: 1000000.0  # [-] P at (re)start, [1e-6, 1e9]
rls_max_covariance: 1000000.0      # [-] cap on P, [1e-6, 1e9]
rls_min_throttle_for_update: 0.05  # [-] throttles below carry no information, [0, 1]
# --- lift-off spool (aerial_tracker/liftoff_spool.hpp): a take-off from the ground raises the
# throttle until the vehicle climbs and measures the hover throttle there, so the take-off does
# not depend on hover_throttle_initial (on the ground the IMU reads +g, the RLS learns nothing).
# All values are estimates: 0.1/s keeps the overshoot above hover small (the lift-off is seen
# ~0.2 s after thrust = weight); the detection thresholds are ~6 sigma of vehicle_sim's
# odometry noise after the filter.
liftoff_spool: true                # on a take-off from the ground (setpoint.liftoff_spool)
spool_start_fraction: 0.7          # [-] the spool starts at this fraction of the guess, [0.05, 1]
spool_rate_per_s: 0.1              # [1/s] throttle rise, [0.01, 2]
spool_max_throttle: 0.8            # [-] no lift-off by this: spool fails, zero throttle, [0.05, 1]
spool_detect_speed_mps: 0.05       # [m/s] lift-off when the filtered vertical speed reaches this
spool_detect_samples: 2            # [-] ... on this many odometry samples in a row
spool_speed_filter_tau_s: 0.03     # [s] vertical-speed filter time constant
spool_latency_s: 0.04              # [s] odometry latency + filter lag taken off the lift-off throttle
# Odometry plausibility gate (components/common odometry_gate.hpp; issue 8)
odometry_gate_max_speed_mps: 10.0        # [m/s] speed bound; also bounds position steps, [0.1, 100]
odometry_gate_jump_margin_m: 0.3         # [m] step allowed beyond max speed x dt, [0, 100]
odometry_gate_quaternion_tolerance: 0.05 # [-] allowed | |q| - 1 |, [1e-6, 0.5]
odometry_gate_reanchor_after: 5          # [-] consecutive consistent jumps that re-anchor, [1, 1000]
latency_compensation: true   # predict odometry from its stamp to now, sample the setpoint at now
