# Vehicle model profile `ideal`: exactly today's simulator (the values of config/vehicle_sim.yaml,
# every realism effect off). With `profile: ideal` a run is bit-identical to no profile.
# Format and sources: README "Vehicle model profiles"; keys are vehicle_sim parameter names.
description: "today's model: the controller's own crawl map, no slip, white-noise odometry"

# Flight model (config/vehicle_sim.yaml)
mass_kg: 1.6                      # paper: total weight 1.6 kg
hover_throttle: 0.45              # est.
thrust_curve_k3: 0.68             # px4ctrl K3 0.6786
rate_time_constant_s: 0.025       # est.
motor_time_constant_s: 0.03       # est.
max_body_rate_radps: 8.0
battery_end_thrust_fraction: 1.0  # off
ground_effect_rotor_radius_m: 0.0 # off
motor_thrust_gain_spread: 0.0     # off
wind_mean_speed_mps: 0.0          # off
wind_gust_sigma_mps: 0.0          # off

# Crawler: the paper's regression, exactly what the ground tracker assumes
crawl_speed_gain_mps: 6.838       # paper: V = 6.838 F + 0.0016
crawl_speed_offset_mps: 0.0016
crawl_linear_throttle_limit: 0.28 # paper
crawl_max_speed_mps: 2.5
crawl_speed_time_constant_s: 0.2
crawl_yaw_rate_time_constant_s: 0.15
crawl_max_yaw_rate_radps: 1.5
crawl_min_turn_radius_m: 0.3
crawl_slip_speed_factor: 1.0
crawl_lateral_drift_mps_per_throttle: 0.1
crawl_icr_expansion: 1.0          # off (no ICR slip)
crawl_icr_longitudinal_offset_m: 0.0
crawl_track_efficiency: 1.0
crawl_track_efficiency_loss_per_radps: 0.0
crawl_track_asymmetry: 0.0
crawl_breakaway_throttle: 0.0     # off (no stiction)
crawl_deadband_throttle: 0.0

# Odometry: white noise, fixed 15 ms latency
odometry_latency_s: 0.015
odometry_sigma_position_m: 0.01
odometry_sigma_velocity_mps: 0.02
odometry_sigma_yaw_rad: 0.005
odometry_sigma_tilt_rad: 0.002
odometry_sigma_rate_radps: 0.005
odometry_latency_jitter_s: 0.0    # off
odometry_drift_position_m_per_sqrt_s: 0.0
odometry_drift_yaw_rad_per_sqrt_s: 0.0
odometry_scale_error: 0.0
odometry_dropout_rate_hz: 0.0
odometry_outlier_probability: 0.0

# IMU: white noise, no bias
imu_sigma_accel_mps2: 0.05
imu_sigma_gyro_radps: 0.003
imu_accel_bias_mps2: 0.0
imu_gyro_bias_radps: 0.0
imu_accel_bias_walk_mps2_per_sqrt_s: 0.0
imu_gyro_bias_walk_radps_per_sqrt_s: 0.0
