# Parameters of vehicle_sim (simulation defaults; `hyfcq component describe vehicle_sim` lists
# every key with its range and unit). Unknown keys are an error. Paths are relative to the
# working directory (the repository root). Defaults and their sources: components/vehicle_sim/
# include/hyfcq/vehicle_sim/vehicle_config.hpp ("est." = estimate for the paper's 1.6 kg / 5" / 4S robot).

# World and reproducibility
scenario_file: config/scenarios/open_floor.yaml  # obstacles, bounds, start pose
seed: 1                        # seeds every noise source: same seed => same run
# Vehicle model profile: '' = none (the values below as they are); ideal | nominal | harsh =
# config/profiles/<name>.yaml (found from the working directory, next to this file or in the
# source tree); anything else = a profile file path. Each run draws the profile's ranges with its
# seed (same seed => same vehicle); a drawn value replaces the key of the same name below.
# Profile keys are exactly these parameter names (README "Vehicle model profiles").
profile: ""
profile_report_file: ""        # if set: JSON {"profile", "seed", "drawn": {key: value}} at start
dynamics_rate_hz: 1000         # RK4 step and the component's timer (lockstep: simulated time)

# PX4-like output rates (vehicle_odometry: odometry_rate_hz, sensor_combined: imu_rate_hz)
vehicle_status_rate_hz: 2      # fmu/out/vehicle_status (+ on every change), as PX4 v1.14 [Hz]
sim_status_rate_hz: 20         # sim_status: ground truth, morph, collisions [Hz]

# Flight model
mass_kg: 1.6                   # paper: total weight 1.6 kg
hover_throttle: 0.45           # normalized throttle that hovers (est.)
thrust_curve_k3: 0.68          # like PX4 THR_MDL_FAC
rate_time_constant_s: 0.025    # PX4 rate loop lag (est.)
motor_time_constant_s: 0.03    # motor lag (est.)
max_body_rate_radps: 8.0       # rate setpoint clamp per axis
linear_drag_per_s: [0.25, 0.25, 0.10]  # body FLU x, y, z [1/s]
# Flight realism effects (off here; config/profiles/ switch them on)
battery_end_thrust_fraction: 1.0      # thrust fraction left at battery_sag_duration_s (1 = off)
battery_sag_duration_s: 600           # linear sag over this mission time [s]
ground_effect_rotor_radius_m: 0.0     # Cheeseman-Bennett 1/(1-(R/4z)^2); 0 = off (5": 0.0635)
ground_effect_rotor_height_m: 0.03    # rotor plane above the reference point [m]
motor_thrust_gain_spread: 0.0         # per-motor gain U[1-s, 1+s] from the seed (0 = off)
motor_imbalance_rate_bias_radps: 2.0  # body-rate bias per unit torque imbalance
wind_mean_speed_mps: 0.0              # mean wind (0 = none)
wind_mean_direction_rad: 0.0          # direction it blows towards (world)
wind_gust_sigma_mps: 0.0              # Dryden (MIL-F-8785C low altitude) horizontal sigma (0 = none)

# Crawler model (paper: V = 6.838 F + 0.0016, linear up to F = 0.28)
crawl_speed_gain_mps: 6.838
crawl_speed_offset_mps: 0.0016
crawl_linear_throttle_limit: 0.28
crawl_max_speed_mps: 2.5               # saturation (est.)
crawl_speed_time_constant_s: 0.2       # est.
crawl_yaw_rate_time_constant_s: 0.15   # est.
crawl_max_yaw_rate_radps: 1.5          # est.
crawl_min_turn_radius_m: 0.3           # no pivoting: |yaw rate| <= |v| / r (est.)
crawl_slip_speed_factor: 1.0           # 1 = no slip beyond the measured remap
crawl_lateral_drift_mps_per_throttle: 0.1  # drift to the left from propeller thrust (est.)
# Crawler realism effects (off here): ICR skid-steer slip (Martinez 2005, Mandow 2007), asymmetry,
# stiction. The ICR model is active when any of expansion/offset/efficiency/loss/asymmetry is set.
crawl_track_width_m: 0.26              # nominal track width B (paper: 26 cm in CRAWL)
crawl_icr_expansion: 1.0               # track ICRs at +-expansion * B/2 (1 = no slip)
crawl_icr_longitudinal_offset_m: 0.0   # ICR offset along body x: lateral slip -offset * yaw rate
crawl_track_efficiency: 1.0            # track speed efficiency (1 = no slip)
crawl_track_efficiency_loss_per_radps: 0.0  # efficiency lost per rad/s of commanded turn
crawl_track_asymmetry: 0.0             # right/left efficiency 1 +- asym: yaw bias ~ speed
crawl_breakaway_throttle: 0.0          # stiction: no motion from rest at or below this throttle
crawl_deadband_throttle: 0.0           # a moving robot stops at or below this (<= breakaway)

# Morphing servo (must match actuator_bridge's servo angles for the `sim` backend)
morph_travel_time_s: 1.5       # DS3230 servo, "a second or two" (est.)
initial_morph: crawl           # crawl | fly
servo_crawl_angle_rad: 0.0
servo_fly_angle_rad: 1.5707963267948966

# PX4 emulation
offboard_warmup_s: 1.0         # OffboardControlMode stream time before OFFBOARD is accepted
offboard_loss_timeout_s: 0.5   # COM_OF_LOSS_T as the robot must set it (PX4 default 1.0) [s]
global_position_valid: true    # the robot sets the EKF origin at bring-up (README); false =
                               # no origin: PX4 refuses Hold, falls back to Land
offboard_loss_action: 5        # COM_OBL_RC_ACT as the robot must set it: 5 = Hold

# Odometry (VIO-like noise and latency)
odometry_rate_hz: 100
odometry_latency_s: 0.015
odometry_sigma_position_m: 0.01
odometry_sigma_velocity_mps: 0.02
odometry_sigma_yaw_rad: 0.005
odometry_sigma_tilt_rad: 0.002
odometry_sigma_rate_radps: 0.005
# VIO-like effects (off here; own noise stream, so the white noise above stays the same)
odometry_latency_jitter_s: 0.0         # latency = latency + U[0, jitter], samples stay in order
odometry_drift_position_m_per_sqrt_s: 0.0  # position random-walk drift
odometry_drift_yaw_rad_per_sqrt_s: 0.0 # yaw random-walk drift (rotates the estimate about the start)
odometry_scale_error: 0.0              # estimated displacement = (1 + e) * true
odometry_dropout_rate_hz: 0.0          # dropout bursts per second (Poisson)
odometry_dropout_duration_s: 0.2       # mean burst length (exponential)
odometry_outlier_probability: 0.0      # per sample: a position jump of outlier_magnitude_m
odometry_outlier_magnitude_m: 0.3

# IMU (fmu/out/sensor_combined)
imu_rate_hz: 200
imu_sigma_accel_mps2: 0.05
imu_sigma_gyro_radps: 0.003
imu_accel_bias_mps2: 0.0               # constant bias per axis U[-v, v] from the seed (0 = off)
imu_gyro_bias_radps: 0.0
imu_accel_bias_walk_mps2_per_sqrt_s: 0.0  # bias random walks
imu_gyro_bias_walk_radps_per_sqrt_s: 0.0

# Depth camera (D435i-like; publishes depth_points when enabled)
camera_enabled: false
camera_rate_hz: 30
camera_width_px: 160           # reduced from 640 x 480 to keep the simulation fast
camera_height_px: 120
camera_min_depth_m: 0.3
camera_max_depth_m: 3.0
camera_noise_coeff_per_m: 0.01 # depth sigma = coeff * z^2
camera_mount_pitch_rad: 0.0    # positive = looking down

# Contacts
collision_radius_m: 0.17       # collision sphere (paper: 34 x 32 x 11 cm)
