# Parameters of vehicle_sim (simulation defaults; `hyfcq component describe vehicle_sim` lists
# every key with its range and unit). Unknown keys are an error. Paths are relative to the
# working directory (the repository root). Defaults and their sources: components/vehicle_sim/
# include/hyfcq/vehicle_sim/vehicle_config.hpp ("est." = estimate for the paper's 1.6 kg / 5" / 4S robot).

# World and reproducibility
scenario_file: config/scenarios/open_floor.yaml  # obstacles, bounds, start pose
seed: 1                        # seeds every noise source: same seed => same run
dynamics_rate_hz: 1000         # RK4 step and the component's timer (lockstep: simulated time)

# PX4-like output rates (vehicle_odometry: odometry_rate_hz, sensor_combined: imu_rate_hz)
vehicle_status_rate_hz: 5      # fmu/out/vehicle_status (also sent on every change) [Hz]
sim_status_rate_hz: 20         # sim_status: ground truth, morph, collisions [Hz]

# Flight model
mass_kg: 1.6                   # paper: total weight 1.6 kg
hover_throttle: 0.45           # normalized throttle that hovers (est.)
thrust_curve_k3: 0.68          # like PX4 THR_MDL_FAC
rate_time_constant_s: 0.025    # PX4 rate loop lag (est.)
motor_time_constant_s: 0.03    # motor lag (est.)
max_body_rate_radps: 8.0       # rate setpoint clamp per axis
linear_drag_per_s: [0.25, 0.25, 0.10]  # body FLU x, y, z [1/s]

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

# Morphing servo (must match actuator_bridge's servo angles for the `sim` backend)
morph_travel_time_s: 1.5       # DS3230 servo, "a second or two" (est.)
initial_morph: crawl           # crawl | fly
servo_crawl_angle_rad: 0.0
servo_fly_angle_rad: 1.5707963267948966

# PX4 emulation
offboard_warmup_s: 1.0         # OffboardControlMode stream time before OFFBOARD is accepted
offboard_loss_timeout_s: 1.0   # COM_OF_LOSS_T: then failsafe hold (stop on the ground)

# Odometry (VIO-like noise and latency)
odometry_rate_hz: 100
odometry_latency_s: 0.015
odometry_sigma_position_m: 0.01
odometry_sigma_velocity_mps: 0.02
odometry_sigma_yaw_rad: 0.005
odometry_sigma_tilt_rad: 0.002
odometry_sigma_rate_radps: 0.005

# IMU (fmu/out/sensor_combined)
imu_rate_hz: 200
imu_sigma_accel_mps2: 0.05
imu_sigma_gyro_radps: 0.003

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
