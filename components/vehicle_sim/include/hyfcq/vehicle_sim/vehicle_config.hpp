#pragma once
/// @file Configuration of the vehicle simulator. Every default names its source; "(est.)" marks
/// an estimate (notes/control-anchors.md §3 "Platform, 1.6 kg / 5 in / 4S (est.)" unless stated).
#include <Eigen/Core>
#include <cstdint>

#include "hyfcq/vehicle_sim/sim_types.hpp"

namespace hyfcq::vehicle_sim {

/// 6-DoF flight model.
struct FlightConfig {
  double mass_kg{1.6};  ///< paper, Fig. "detailed components": total weight 1.6 kg
  double gravity_mps2{9.81};
  /// Normalized throttle that hovers the vehicle (est.: 1.6 kg, 4S, 5" with K3 = 0.68 gives
  /// about 0.45; control-anchors §3).
  double hover_throttle{0.45};
  /// Thrust curve F = F_max (K3 u^2 + (1 - K3) u), K3 like PX4 THR_MDL_FAC (px4ctrl K3 0.6786).
  double thrust_curve_k3{0.68};
  /// First-order response of the body rates to the rate setpoint: the PX4 rate loop (est. 25 ms).
  double rate_time_constant_s{0.025};
  /// First-order motor (collective thrust) lag (est.; sims use 0.02-0.05 s, control-anchors §3).
  double motor_time_constant_s{0.03};
  /// Rate setpoints are clamped to this magnitude per axis (est.; flightmare clamps at 6 rad/s).
  double max_body_rate_radps{8.0};
  /// Linear drag per unit mass in body FLU axes [1/s] (est.; ZJU 7" rotor drag ≈ 0.23 s^-1).
  Eigen::Vector3d linear_drag_per_s{0.25, 0.25, 0.10};
  /// Coulomb friction coefficient on the ground in FLY configuration (est.).
  double ground_friction_coeff{0.6};
  /// Lift-off needs vertical thrust above weight * (1 + margin) (est.; avoids chatter).
  double liftoff_margin{0.02};
  // ---- realism effects (defaults = off; config/profiles/ switch them on)
  /// Battery sag: thrust for a given throttle falls linearly over the mission time from 1 to
  /// this fraction at battery_sag_duration_s, then stays there (1 = off). A 4S LiPo sags from
  /// 4.2 to about 3.6 V/cell under load and thrust scales roughly with V^2 (est.).
  double battery_end_thrust_fraction{1.0};
  double battery_sag_duration_s{600.0};  ///< time to reach the end fraction (est. 10 min pack)
  /// Ground effect (Cheeseman & Bennett 1955): T_IGE / T_OGE = 1 / (1 - (R / 4 z)^2), z = rotor
  /// height above ground, clamped at z >= R / 2 (gain <= 4/3). 0 = off; a 5" prop has R 0.0635.
  double ground_effect_rotor_radius_m{0.0};
  double ground_effect_rotor_height_m{0.03};  ///< rotor plane above the reference point (est.)
  /// Motor-to-motor thrust gain spread: each motor's gain is drawn uniformly in 1 +- spread
  /// from the seed; their mean is a collective thrust error and their imbalance a body-rate
  /// bias (0 = off).
  double motor_thrust_gain_spread{0.0};
  /// Body-rate bias [rad/s] per unit normalized torque imbalance ((left - right) / 4 of the
  /// motor gains): what the rate loop's finite gain leaves of a torque disturbance (est.).
  double motor_imbalance_rate_bias_radps{2.0};
};

/// Crawler model in CRAWL configuration.
struct CrawlConfig {
  /// Steady forward speed V = gain * F + offset for 0 < F <= linear_throttle_limit (paper eq.,
  /// "V = 6.838 F_thr + 0.0016", linear regression on the real platform).
  double speed_gain_mps{6.838};
  double speed_offset_mps{0.0016};
  /// Above this throttle the speed saturates (paper: "when F_thr exceeds 0.28, the linearity
  /// ... decreases"); the curve keeps the slope at the limit and tends to max_speed_mps.
  double linear_throttle_limit{0.28};
  double max_speed_mps{2.5};              ///< saturation speed (est.)
  double speed_time_constant_s{0.2};      ///< est., 0.15-0.3 s (control-anchors §3 crawler)
  double yaw_rate_time_constant_s{0.15};  ///< est., 0.1-0.2 s
  double max_yaw_rate_radps{1.5};         ///< est.; differential of coupled motors is limited
  /// |yaw rate| <= |speed| / radius: the motors cannot be set independently so the robot cannot
  /// pivot (paper §I; est. value, about 1.2 x the 0.26 m crawl track).
  double min_turn_radius_m{0.3};
  /// Wheel slip as a speed factor (1 = none beyond what the paper's measured remap contains).
  double slip_speed_factor{1.0};
  /// Lateral drift [m/s per unit throttle] along body +y (left) caused by the propeller thrust
  /// (paper: "propellers generate thrust in both the y-axis and z-axis"; value est.).
  double lateral_drift_mps_per_throttle{0.1};
  // ---- realism effects (defaults = off; config/profiles/ switch them on)
  /// ICR skid-steer kinematics (Martinez et al. 2005, Mandow et al. 2007): the commanded
  /// (v, r) become track speeds V_l,r = v -+ r B / 2 for the nominal track width B; the robot
  /// then moves with r = (a_r V_r - a_l V_l) / (x_r - x_l), v_x = (a_l V_l x_r - a_r V_r x_l) /
  /// (x_r - x_l), v_y = -y_ICR r, track ICRs at x_l,r = -+ expansion B / 2. Active only when one
  /// of the values below differs from its default (then the ideal path is bit-identical).
  double track_width_m{0.26};  ///< paper: 26 cm wide in CRAWL
  double icr_expansion{1.0};   ///< |x_ICR| / (B / 2), >= 1 (notes: 1.0-1.4)
  /// Longitudinal ICR offset y_ICR along body x [m]: lateral slip v_y = -y_ICR r.
  double icr_longitudinal_offset_m{0.0};
  double track_efficiency{1.0};  ///< a_l = a_r = a (notes: 0.9-0.95)
  /// Track efficiency lost per rad/s of commanded turn rate (longitudinal slip grows in turns).
  double track_efficiency_loss_per_radps{0.0};
  /// Left/right asymmetry: a_r = a (1 + asym), a_l = a (1 - asym) -> a yaw-rate bias
  /// proportional to speed (worn / unequal tracks or motors).
  double track_asymmetry{0.0};
  /// Stiction: a robot at rest starts only above this throttle ...
  double breakaway_throttle{0.0};
  /// ... and a moving robot stops at or below this one (deadband; <= breakaway: hysteresis).
  double deadband_throttle{0.0};
};

/// Servo morphing.
struct MorphConfig {
  double travel_time_s{1.5};  ///< est. from the paper's "a second or two" (DS3230 servo)
  MorphConfiguration initial{MorphConfiguration::kCrawl};
};

/// PX4 emulation (commander + offboard + a simple internal position hold).
struct Px4Config {
  /// OffboardControlMode must arrive faster than this [Hz] (PX4 docs: "> 2 Hz").
  double offboard_min_rate_hz{2.0};
  /// ... continuously for this long before OFFBOARD is accepted (PX4 docs: about 1 s).
  double offboard_warmup_s{1.0};
  /// COM_OF_LOSS_T: offboard loss -> failsafe (hold) after this [s] (PX4 default 1.0).
  double offboard_loss_timeout_s{1.0};
  /// Internal position hold (AUTO_LOITER / land), est. gains in the px4ctrl range.
  double hold_kp_per_s2{2.0};
  double hold_kv_per_s{2.5};
  double hold_attitude_gain_per_s{8.0};
  double hold_max_accel_mps2{4.0};
  double hold_max_tilt_rad{0.6};
  double hold_max_rate_radps{3.0};
  double land_speed_mps{0.5};  ///< MPC_LAND_SPEED default 0.7; slower here (est.)
  // ---- PX4 v1.14 rules (see px4_emulator.hpp for the sources) ----
  /// EKF2 has a global position / origin (GPS or a set origin). false = indoor, VIO only, no
  /// origin set: AUTO_LOITER (Hold) and Return cannot run. (config/vehicle_sim.yaml sets true:
  /// the robot sets the origin at bring-up.)
  bool global_position_valid{false};
  /// EKF2 has a valid local position (VIO fused). OFFBOARD needs a valid estimate.
  bool local_position_valid{true};
  /// An RC link is present (needed by the Position/Altitude/Stabilized fallbacks).
  bool rc_available{false};
  /// COM_OBL_RC_ACT: 0 Position (PX4 default), 1 Altitude, 2 Stabilized, 3 Return, 4 Land,
  /// 5 Hold, 6 Terminate, 7 Disarm.
  int offboard_loss_action{0};
  /// COM_DISARM_LAND [s]: auto-disarm after landing; <= 0 disables. PX4 default 2.0; the
  /// robot must use -1 (it crawls armed on the ground), so -1 here.
  double disarm_land_s{-1.0};
  /// COM_DISARM_PRFLT [s]: auto-disarm when no take-off after arming; <= 0 disables. PX4
  /// default 10; the robot must use -1 (it crawls armed), so -1 here.
  double disarm_preflight_s{-1.0};
  /// LNDMC_TRIG_TIME [s]: land detector trigger time (PX4 default 1.0); each of the stages
  /// ground contact / maybe landed / landed needs a third of it.
  double land_trigger_time_s{1.0};
  /// LNDMC_Z_VEL_MAX [m/s] (PX4 default 0.5) and LNDMC_XY_VEL_MAX [m/s] (PX4 default 1.5).
  double land_max_vertical_speed_mps{0.5};
  double land_max_horizontal_speed_mps{1.5};
  /// LNDMC_ROT_MAX [rad/s] (PX4 default 20 deg/s).
  double land_max_rotation_radps{0.349};
  /// "Low thrust" of the land detector: collective throttle below this (PX4 uses
  /// MPC_THR_MIN + 0.3 (MPC_THR_HOVER - MPC_THR_MIN) = 0.12 + 0.3 (0.45 - 0.12) = 0.22 with
  /// the PX4 default MPC_THR_MIN and this vehicle's hover throttle).
  double land_low_throttle{0.22};
};

/// Odometry (VIO / EKF output) noise and latency.
struct OdometryConfig {
  double rate_hz{100.0};            ///< PX4 vehicle_odometry limit 100 Hz
  double latency_s{0.015};          ///< brief: 15 ms
  double sigma_position_m{0.01};    ///< brief: about 1 cm
  double sigma_velocity_mps{0.02};  ///< est.
  double sigma_yaw_rad{0.005};      ///< est.
  double sigma_tilt_rad{0.002};     ///< roll / pitch (est.)
  double sigma_rate_radps{0.005};   ///< est.
  // ---- VIO-like effects (defaults = off). Their draws come from their own noise stream.
  /// Latency = latency_s + U[0, jitter]; release order is kept (a sample never overtakes).
  double latency_jitter_s{0.0};
  double drift_position_m_per_sqrt_s{0.0};  ///< random walk of the position offset (x, y, z)
  double drift_yaw_rad_per_sqrt_s{0.0};     ///< random walk of the yaw offset (about the start)
  double scale_error{0.0};                  ///< estimated displacement = (1 + e) true displacement
  double dropout_rate_hz{0.0};              ///< dropout bursts per second (Poisson)
  double dropout_duration_s{0.2};           ///< mean burst length (exponential)
  double outlier_probability{0.0};          ///< per sample: a jump of outlier_magnitude_m
  double outlier_magnitude_m{0.3};
};

/// IMU noise (white).
struct ImuConfig {
  double rate_hz{200.0};
  double sigma_accel_mps2{0.05};   ///< est., MEMS class
  double sigma_gyro_radps{0.003};  ///< est.
  // ---- biases (defaults = off): each axis' constant bias is drawn uniformly in +-value at
  // start from the seed, then walks (random walk per sqrt(s)).
  double accel_bias_mps2{0.0};
  double gyro_bias_radps{0.0};
  double accel_bias_walk_mps2_per_sqrt_s{0.0};
  double gyro_bias_walk_radps_per_sqrt_s{0.0};
};

/// Intel RealSense D435i-like depth camera (paper: "Range: 0.3-3 m").
struct DepthCameraConfig {
  bool enabled{false};
  double rate_hz{30.0};
  /// Default resolution is reduced from 640x480 to keep the simulation fast; any size works.
  int width_px{160};
  int height_px{120};
  double horizontal_fov_rad{87.0 * 3.14159265358979323846 / 180.0};  ///< D435i depth FOV
  double vertical_fov_rad{58.0 * 3.14159265358979323846 / 180.0};
  double min_depth_m{0.3};
  double max_depth_m{3.0};
  /// Depth noise sigma = coeff * z^2 (est.; spec < 2 % at 2 m; control-anchors §5).
  double noise_coeff_per_m{0.01};
  /// Camera mount on the body (FLU) and its pitch (positive = looking down) (est.).
  Eigen::Vector3d mount_position_m{0.12, 0.0, 0.05};
  double mount_pitch_rad{0.0};
  bool include_ground_points{true};  ///< returns from the floor plane z = 0
};

/// Robot-obstacle contact model.
struct CollisionConfig {
  /// Collision sphere radius (paper: 34 x 32 x 11 cm in FLY, 34 x 26 x 11 cm in CRAWL).
  double radius_m{0.17};
  /// Height of the sphere centre above the vehicle reference point (half of 11 cm).
  double center_height_m{0.055};
  /// Keep the robot out of obstacles (a step into contact is undone and velocity zeroed).
  bool block_motion{true};
};

/// Wind in flight: a mean wind plus Dryden gusts (MIL-F-8785C / MIL-HDBK-1797 low-altitude
/// form). The wind acts through the linear drag (air-relative velocity).
struct WindConfig {
  double mean_speed_mps{0.0};      ///< 0 = no mean wind
  double mean_direction_rad{0.0};  ///< direction the wind blows towards (world, from +x)
  /// Horizontal gust sigma sigma_u = sigma_v at the model's 10 ft floor; sigma_w follows the
  /// low-altitude ratio (0 = no gusts).
  double gust_sigma_mps{0.0};
};

/// Whole simulator.
struct VehicleSimConfig {
  uint64_t seed{1};                 ///< seeds every noise source (same seed => same run)
  double dynamics_rate_hz{1000.0};  ///< fixed RK4 step, >= 500 Hz
  FlightConfig flight;
  CrawlConfig crawl;
  MorphConfig morph;
  Px4Config px4;
  OdometryConfig odometry;
  ImuConfig imu;
  DepthCameraConfig camera;
  CollisionConfig collision;
  WindConfig wind;
};

}  // namespace hyfcq::vehicle_sim
