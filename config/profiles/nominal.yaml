# Vehicle model profile `nominal`: a real HyFCQ (1.6 kg, 5" props, 4S, D435i + VIO) on a clean
# indoor floor, with honest margins. Each run draws every range uniformly with its seed; a plain
# number or {value: ...} is fixed. Keys are vehicle_sim parameter names (see config/vehicle_sim.yaml
# and README "Vehicle model profiles"). "est." = an estimate, not a measurement of this robot.
description: "real HyFCQ, indoor: paper's crawl map +-10 %, mild track slip, fresh-ish battery, VIO drift"

# ---- flight
mass_kg: {min: 1.55, max: 1.68, unit: kg, source: "paper 1.6 kg; battery / wiring spread -3..+5 % (est.)"}
hover_throttle: {min: 0.42, max: 0.50, unit: "", source: "0.45 for 1.6 kg / 5 in / 4S with K3 0.68 (est.), +-7 % prop / motor spread (est.)"}
thrust_curve_k3: {min: 0.62, max: 0.74, unit: "", source: "px4ctrl K3 0.6786 fitted on one drone; +-9 % (est.)"}
rate_time_constant_s: {min: 0.02, max: 0.035, unit: s, source: "PX4 rate loop of a 5 in quad, 20-35 ms (est.)"}
motor_time_constant_s: {min: 0.025, max: 0.045, unit: s, source: "5 in motor/ESC lag; simulators use 0.02-0.05 s (RotorS, flightmare)"}
battery_end_thrust_fraction: {min: 0.85, max: 0.92, unit: "", source: "4S LiPo 4.2 -> ~3.8 V/cell under load, thrust ~ V^2: 0.82-0.9 (est.)"}
battery_sag_duration_s: {min: 300, max: 600, unit: s, source: "5-10 min pack for a 1.6 kg 5 in quad (est.)"}
ground_effect_rotor_radius_m: {value: 0.0635, unit: m, source: "paper: 5 in propellers (R = 2.5 in)"}
ground_effect_rotor_height_m: {min: 0.03, max: 0.06, unit: m, source: "rotor plane on an 11 cm tall body (paper 34 x 32 x 11 cm), est."}
motor_thrust_gain_spread: {min: 0.01, max: 0.03, unit: "", source: "motor + prop thrust tolerance 1-3 % (est.)"}
motor_imbalance_rate_bias_radps: {value: 2.0, unit: rad/s, source: "rate-loop residual per unit torque imbalance (est.)"}
wind_mean_speed_mps: {min: 0.0, max: 0.3, unit: m/s, source: "indoor drafts / ventilation (est.)"}
wind_mean_direction_rad: {min: -3.14159, max: 3.14159, unit: rad, source: "any direction"}
wind_gust_sigma_mps: {min: 0.0, max: 0.2, unit: m/s, source: "indoor turbulence, est. (Dryden form MIL-F-8785C)"}

# ---- crawler: its map differs from the one the ground tracker assumes (6.838 / 0.0016)
crawl_speed_gain_mps: {min: 6.2, max: 7.5, unit: m/s, source: "paper regression 6.838 on one robot and floor; +-10 % for floor / tyre / battery (est.)"}
crawl_speed_offset_mps: {min: -0.03, max: 0.03, unit: m/s, source: "paper 0.0016; regression intercept uncertainty (est.)"}
crawl_linear_throttle_limit: {min: 0.25, max: 0.30, unit: "", source: "paper: linearity decreases above 0.28"}
crawl_max_speed_mps: {min: 2.2, max: 2.8, unit: m/s, source: "saturation speed (est.)"}
crawl_speed_time_constant_s: {min: 0.15, max: 0.3, unit: s, source: "skid-steer speed lag 0.15-0.3 s (est., notes control-anchors 3)"}
crawl_yaw_rate_time_constant_s: {min: 0.1, max: 0.2, unit: s, source: "yaw-rate lag 0.1-0.2 s (est.)"}
crawl_max_yaw_rate_radps: {min: 1.2, max: 1.6, unit: rad/s, source: "coupled motors limit the differential (est.)"}
crawl_min_turn_radius_m: {min: 0.28, max: 0.36, unit: m, source: "no pivoting, ~1.1-1.4 x the 0.26 m track (est.)"}
crawl_slip_speed_factor: 1.0
crawl_lateral_drift_mps_per_throttle: {min: 0.05, max: 0.15, unit: m/s, source: "propeller y-thrust (paper Sect. V), value est."}
crawl_track_width_m: {value: 0.26, unit: m, source: "paper: 26 cm wide in CRAWL"}
crawl_icr_expansion: {min: 1.0, max: 1.3, unit: "", source: "track ICR |x| 1.0-1.4 x half track (Mandow et al. 2007; Martinez et al. 2005); hard floor: low end"}
crawl_icr_longitudinal_offset_m: {min: -0.03, max: 0.03, unit: m, source: "ICR offset along x from a CoM off centre (Martinez et al. 2005 report non-zero y_ICR), est."}
crawl_track_efficiency: {min: 0.9, max: 0.97, unit: "", source: "track efficiency 0.9-0.95 (notes: Pentzer et al. JFR 2014), up to 0.97 on a clean floor (est.)"}
crawl_track_efficiency_loss_per_radps: {min: 0.0, max: 0.05, unit: s/rad, source: "more slip in turns (est.)"}
crawl_track_asymmetry: {min: -0.02, max: 0.02, unit: "", source: "left/right motor + wheel mismatch up to 2 % (est.)"}
crawl_breakaway_throttle: {min: 0.01, max: 0.03, unit: "", source: "stiction; paper's intercept 0.0016 suggests a small deadband (est.)"}
crawl_deadband_throttle: {min: 0.005, max: 0.01, unit: "", source: "hysteresis below breakaway (est.)"}

# ---- odometry (VIO -> EKF2 -> vehicle_odometry)
odometry_latency_s: {min: 0.015, max: 0.03, unit: s, source: "VIO + EKF latency 15-30 ms (est.; brief: 15 ms)"}
odometry_latency_jitter_s: {min: 0.0, max: 0.01, unit: s, source: "scheduling jitter (est.)"}
odometry_sigma_position_m: {min: 0.005, max: 0.015, unit: m, source: "brief: about 1 cm"}
odometry_sigma_yaw_rad: {min: 0.003, max: 0.008, unit: rad, source: "est."}
odometry_drift_position_m_per_sqrt_s: {min: 0.002, max: 0.005, unit: m/sqrt(s), source: "VIO drift ~0.5-1 % of distance at < 1 m/s (est.)"}
odometry_drift_yaw_rad_per_sqrt_s: {min: 0.0005, max: 0.002, unit: rad/sqrt(s), source: "VIO yaw drift (est.)"}
odometry_scale_error: {min: -0.01, max: 0.01, unit: "", source: "monocular/stereo VIO scale error ~1 % (est.)"}
odometry_dropout_rate_hz: {min: 0.0, max: 0.05, unit: Hz, source: "tracking loss bursts, rare indoors (est.)"}
odometry_dropout_duration_s: {min: 0.05, max: 0.2, unit: s, source: "est."}
odometry_outlier_probability: {min: 0.0, max: 0.001, unit: "", source: "rare relocalisation jumps (est.)"}
odometry_outlier_magnitude_m: {min: 0.05, max: 0.2, unit: m, source: "est."}

# ---- IMU
imu_accel_bias_mps2: {min: 0.02, max: 0.1, unit: m/s^2, source: "MEMS accel offset after calibration, 2-10 mg (est.)"}
imu_gyro_bias_radps: {min: 0.001, max: 0.005, unit: rad/s, source: "MEMS gyro offset after calibration (est.)"}
imu_accel_bias_walk_mps2_per_sqrt_s: {value: 0.0005, unit: m/s^2/sqrt(s), source: "est."}
imu_gyro_bias_walk_radps_per_sqrt_s: {value: 0.0001, unit: rad/s/sqrt(s), source: "est."}
