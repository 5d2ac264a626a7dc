# Vehicle model profile `harsh`: worn tracks on a dusty floor, a low battery, outdoor gusts and a
# poor VIO. Each run draws every range uniformly with its seed; a plain number or {value: ...} is
# fixed. Keys are vehicle_sim parameter names. "est." = an estimate.
description: "worn tracks, low battery, gusts, poor VIO: crawl map +-15 %, strong slip and asymmetry"

# ---- flight
mass_kg: {min: 1.6, max: 1.75, unit: kg, source: "paper 1.6 kg + up to 150 g payload / larger pack (est.)"}
hover_throttle: {min: 0.42, max: 0.55, unit: "", source: "0.45 (est.) raised by payload and worn props (est.)"}
thrust_curve_k3: {min: 0.58, max: 0.76, unit: "", source: "px4ctrl K3 0.6786; +-13 % (est.)"}
rate_time_constant_s: {min: 0.025, max: 0.045, unit: s, source: "soft mounts, lower loop gains (est.)"}
motor_time_constant_s: {min: 0.03, max: 0.055, unit: s, source: "low-voltage ESC response (est.)"}
battery_end_thrust_fraction: {min: 0.75, max: 0.85, unit: "", source: "4S pack near 3.5 V/cell under load, thrust ~ V^2 (est.)"}
battery_sag_duration_s: {min: 120, max: 300, unit: s, source: "a low pack: the sag happens within the mission (est.)"}
ground_effect_rotor_radius_m: {value: 0.0635, unit: m, source: "paper: 5 in propellers"}
ground_effect_rotor_height_m: {min: 0.02, max: 0.06, unit: m, source: "11 cm tall body (est.)"}
motor_thrust_gain_spread: {min: 0.03, max: 0.06, unit: "", source: "a chipped prop / tired motor: 3-6 % (est.)"}
motor_imbalance_rate_bias_radps: {value: 2.0, unit: rad/s, source: "est."}
wind_mean_speed_mps: {min: 1.0, max: 3.0, unit: m/s, source: "light breeze outdoors, Beaufort 1-2"}
wind_mean_direction_rad: {min: -3.14159, max: 3.14159, unit: rad, source: "any direction"}
wind_gust_sigma_mps: {min: 0.5, max: 1.5, unit: m/s, source: "MIL-F-8785C low altitude: sigma_w = 0.1 W20, sigma_u ~ 2 sigma_w; W20 5-7 m/s light-moderate"}

# ---- crawler: worn tracks
crawl_speed_gain_mps: {min: 5.8, max: 7.9, unit: m/s, source: "paper regression 6.838 +-15 % (worn tracks, other floor; est.)"}
crawl_speed_offset_mps: {min: -0.05, max: 0.05, unit: m/s, source: "paper 0.0016; est."}
crawl_linear_throttle_limit: {min: 0.24, max: 0.30, unit: "", source: "paper 0.28; est."}
crawl_max_speed_mps: {min: 2.0, max: 2.6, unit: m/s, source: "est."}
crawl_speed_time_constant_s: {min: 0.2, max: 0.4, unit: s, source: "slipping tracks respond slower (est.)"}
crawl_yaw_rate_time_constant_s: {min: 0.15, max: 0.3, unit: s, source: "est."}
crawl_max_yaw_rate_radps: {min: 1.0, max: 1.5, unit: rad/s, source: "est."}
crawl_min_turn_radius_m: {min: 0.3, max: 0.45, unit: m, source: "est."}
crawl_slip_speed_factor: 1.0
crawl_lateral_drift_mps_per_throttle: {min: 0.1, max: 0.25, unit: m/s, source: "propeller y-thrust on a slippery floor (est.)"}
crawl_track_width_m: {value: 0.26, unit: m, source: "paper: 26 cm"}
crawl_icr_expansion: {min: 1.2, max: 1.6, unit: "", source: "soft / dusty ground: ICRs spread beyond 1.4 x half track (Mandow et al. 2007 report higher values on soft ground; est.)"}
crawl_icr_longitudinal_offset_m: {min: -0.06, max: 0.06, unit: m, source: "est."}
crawl_track_efficiency: {min: 0.8, max: 0.92, unit: "", source: "worn tracks below the 0.9-0.95 of new ones (est.)"}
crawl_track_efficiency_loss_per_radps: {min: 0.05, max: 0.15, unit: s/rad, source: "est."}
crawl_track_asymmetry: {min: -0.05, max: 0.05, unit: "", source: "unequal wear / one weak motor (est.)"}
crawl_breakaway_throttle: {min: 0.03, max: 0.06, unit: "", source: "dirt in the drive (est.)"}
crawl_deadband_throttle: {min: 0.015, max: 0.025, unit: "", source: "est."}

# ---- odometry: poor VIO (low texture, motion blur)
odometry_latency_s: {min: 0.02, max: 0.04, unit: s, source: "slow VIO frontend (est.)"}
odometry_latency_jitter_s: {min: 0.01, max: 0.02, unit: s, source: "latency 20-60 ms in total (est.)"}
odometry_sigma_position_m: {min: 0.01, max: 0.03, unit: m, source: "est."}
odometry_sigma_yaw_rad: {min: 0.005, max: 0.015, unit: rad, source: "est."}
odometry_drift_position_m_per_sqrt_s: {min: 0.005, max: 0.015, unit: m/sqrt(s), source: "VIO drift 1-3 % of distance (est.)"}
odometry_drift_yaw_rad_per_sqrt_s: {min: 0.002, max: 0.005, unit: rad/sqrt(s), source: "est."}
odometry_scale_error: {min: -0.03, max: 0.03, unit: "", source: "est."}
odometry_dropout_rate_hz: {min: 0.05, max: 0.2, unit: Hz, source: "tracking loss every 5-20 s (est.)"}
odometry_dropout_duration_s: {min: 0.1, max: 0.5, unit: s, source: "est."}
odometry_outlier_probability: {min: 0.001, max: 0.005, unit: "", source: "relocalisation jumps (est.)"}
odometry_outlier_magnitude_m: {min: 0.1, max: 0.5, unit: m, source: "est."}

# ---- IMU
imu_sigma_accel_mps2: {min: 0.05, max: 0.2, unit: m/s^2, source: "vibration from worn props (est.)"}
imu_accel_bias_mps2: {min: 0.1, max: 0.3, unit: m/s^2, source: "poorly calibrated MEMS, 10-30 mg (est.)"}
imu_gyro_bias_radps: {min: 0.005, max: 0.02, unit: rad/s, source: "est."}
imu_accel_bias_walk_mps2_per_sqrt_s: {value: 0.002, unit: m/s^2/sqrt(s), source: "est."}
imu_gyro_bias_walk_radps_per_sqrt_s: {value: 0.0005, unit: rad/s/sqrt(s), source: "est."}
