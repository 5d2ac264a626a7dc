// vehicle_sim: stands in for PX4 + the HyFCQ + its depth camera on the bus.
//
// DDS glue only: the physics, the PX4 emulation and the sensors live in hyfcq_vehicle_sim
// (VehicleSim facade). This component
//  - steps the simulator from a timer at the dynamics rate (simulated time in lockstep);
//  - speaks PX4 v1.14's uXRCE-DDS interface, as PX4 would: it publishes fmu/out/vehicle_odometry
//    (NED/FRD, 100 Hz), fmu/out/vehicle_status (5 Hz and on change), fmu/out/sensor_combined
//    (FRD, 200 Hz) and subscribes fmu/in/offboard_control_mode, fmu/in/vehicle_rates_setpoint and
//    fmu/in/vehicle_command. PX4 timestamps are microseconds of the node clock (what PX4 sends
//    with UXRCE_DDS_SYNCT=1: time-synchronised to the agent's clock);
//  - takes the servo command of the actuator bridge's `sim` servo backend;
//  - publishes the ground truth (sim_status, 20 Hz) and, when enabled, depth point clouds.
// Collisions with scenario obstacles are logged as warnings and counted on sim_status.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <memory>
#include <string>

#include "hyfcq/px4/frames.hpp"
#include "hyfcq/px4/px4_types.hpp"
#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/common/scenario.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"
#include "hyfcq/vehicle_sim/vehicle_profile.hpp"
#include "hyfcq/vehicle_sim/vehicle_sim.hpp"

namespace hyfcq::vehicle_sim {
namespace {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;
namespace px4m = px4_msgs::msg;

/// PX4 VehicleStatus constants (v1.14 vehicle_status.msg / MAVLink).
constexpr uint8_t kVehicleTypeRotaryWing = 1;
constexpr uint8_t kMavTypeQuadrotor = 2;


std::array<float, 3> to_f3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

/// SimStatus.morph_state code of the mechanism's phase.
uint8_t morph_state_code(MorphStatus::Phase phase) {
  switch (phase) {
    case MorphStatus::Phase::kMorphing: return m::MORPH_STATE_MORPHING;
    case MorphStatus::Phase::kFly: return m::MORPH_STATE_FLY;
    case MorphStatus::Phase::kCrawl: break;
  }
  return m::MORPH_STATE_CRAWL;
}


template <class Params>
void declare_effects(Params& p, VehicleSimConfig& c);

/// Simulator configuration from the component parameters (defaults = VehicleSimConfig's).
/// `Params` is rt::Parameters or ProfiledParameters (the same declarations, drawn values).
template <class Params>
VehicleSimConfig declare_config(Params& p) {
  VehicleSimConfig c;
  p.bind("seed", c.seed, {0, 9.0e15}, "", "seeds every noise source (same seed => same run)");
  p.bind("dynamics_rate_hz", c.dynamics_rate_hz, {500, 100000}, "Hz",
         "fixed RK4 step rate; also the component's timer");
  // Flight model.
  auto& f = c.flight;
  p.bind("mass_kg", f.mass_kg, {0.1, 50}, "kg", "vehicle mass");
  p.bind("hover_throttle", f.hover_throttle, {0.05, 0.95}, "",
         "normalized throttle that hovers the vehicle");
  p.bind("thrust_curve_k3", f.thrust_curve_k3, {0, 1}, "",
         "thrust curve factor (like PX4 THR_MDL_FAC)");
  p.bind("rate_time_constant_s", f.rate_time_constant_s, {0.001, 1}, "s",
         "PX4 rate loop first-order lag");
  p.bind("motor_time_constant_s", f.motor_time_constant_s, {0.001, 1}, "s",
         "motor (collective thrust) first-order lag");
  p.bind("max_body_rate_radps", f.max_body_rate_radps, {0.1, 50}, "rad/s",
         "rate setpoint clamp per axis");
  const auto drag =
      p.declare_doubles("linear_drag_per_s",
                        {f.linear_drag_per_s.x(), f.linear_drag_per_s.y(), f.linear_drag_per_s.z()},
                        {0, 10}, "1/s", "linear drag per unit mass, body FLU x, y, z");
  if (drag.size() != 3) {
    throw rt::ParameterError(p.owner() + ": linear_drag_per_s needs 3 values (x, y, z)");
  }
  f.linear_drag_per_s = Eigen::Vector3d(drag[0], drag[1], drag[2]);
  // Crawler model.
  auto& k = c.crawl;
  p.bind("crawl_speed_gain_mps", k.speed_gain_mps, {0, 50}, "m/s",
         "V = gain * F + offset (paper: 6.838)");
  p.bind("crawl_speed_offset_mps", k.speed_offset_mps, {-1, 1}, "m/s",
         "V = gain * F + offset (paper: 0.0016)");
  p.bind("crawl_linear_throttle_limit", k.linear_throttle_limit, {0.01, 1}, "",
         "throttle above which the speed saturates (paper: 0.28)");
  p.bind("crawl_max_speed_mps", k.max_speed_mps, {0.1, 20}, "m/s", "saturation speed");
  p.bind("crawl_speed_time_constant_s", k.speed_time_constant_s, {0.001, 5}, "s",
         "forward speed first-order lag");
  p.bind("crawl_yaw_rate_time_constant_s", k.yaw_rate_time_constant_s, {0.001, 5}, "s",
         "yaw rate first-order lag");
  p.bind("crawl_max_yaw_rate_radps", k.max_yaw_rate_radps, {0.01, 20}, "rad/s",
         "crawl yaw-rate limit");
  p.bind("crawl_min_turn_radius_m", k.min_turn_radius_m, {0, 10}, "m",
         "|yaw rate| <= |speed| / radius");
  p.bind("crawl_slip_speed_factor", k.slip_speed_factor, {0, 1}, "",
         "wheel slip as a speed factor (1 = none)");
  p.bind("crawl_lateral_drift_mps_per_throttle", k.lateral_drift_mps_per_throttle, {-5, 5}, "m/s",
         "lateral drift along body +y per unit throttle");
  // Morphing.
  p.bind("morph_travel_time_s", c.morph.travel_time_s, {0.01, 30}, "s", "servo full travel time");
  c.morph.initial = p.declare_string("initial_morph", "crawl", "arm configuration at start",
                                     {"crawl", "fly"}) == "fly"
                        ? MorphConfiguration::kFly
                        : MorphConfiguration::kCrawl;
  // PX4 emulation.
  p.bind("offboard_warmup_s", c.px4.offboard_warmup_s, {0, 10}, "s",
         "stream time before OFFBOARD accepted");
  p.bind("offboard_loss_timeout_s", c.px4.offboard_loss_timeout_s, {0.1, 10}, "s",
         "COM_OF_LOSS_T: offboard loss -> failsafe hold");
  p.bind("global_position_valid", c.px4.global_position_valid,
         "EKF2 global position / origin set (false = indoor: PX4 refuses Hold)");
  p.bind("rc_available", c.px4.rc_available, "an RC link is present (position-mode fallbacks)");
  p.bind("offboard_loss_action", c.px4.offboard_loss_action, {0, 7}, "",
         "COM_OBL_RC_ACT: 0 Position, 1 Altitude, 2 Stabilized, 3 Return, 4 Land, 5 Hold, "
         "6 Terminate, 7 Disarm");
  p.bind("disarm_land_s", c.px4.disarm_land_s, {-1, 60}, "s",
         "COM_DISARM_LAND: auto-disarm after landing; <= 0 off");
  p.bind("disarm_preflight_s", c.px4.disarm_preflight_s, {-1, 60}, "s",
         "COM_DISARM_PRFLT: auto-disarm without take-off; <= 0 off");
  // Odometry.
  auto& o = c.odometry;
  p.bind("odometry_rate_hz", o.rate_hz, {1, 1000}, "Hz",
         "vehicle_odometry rate (PX4 limit 100 Hz)");
  p.bind("odometry_latency_s", o.latency_s, {0, 1}, "s", "odometry latency");
  p.bind("odometry_sigma_position_m", o.sigma_position_m, {0, 10}, "m", "position noise sigma");
  p.bind("odometry_sigma_velocity_mps", o.sigma_velocity_mps, {0, 10}, "m/s",
         "velocity noise sigma");
  p.bind("odometry_sigma_yaw_rad", o.sigma_yaw_rad, {0, 1}, "rad", "yaw noise sigma");
  p.bind("odometry_sigma_tilt_rad", o.sigma_tilt_rad, {0, 1}, "rad", "roll / pitch noise sigma");
  p.bind("odometry_sigma_rate_radps", o.sigma_rate_radps, {0, 10}, "rad/s",
         "body rate noise sigma");
  // IMU.
  p.bind("imu_rate_hz", c.imu.rate_hz, {1, 2000}, "Hz", "sensor_combined rate");
  p.bind("imu_sigma_accel_mps2", c.imu.sigma_accel_mps2, {0, 10}, "m/s^2",
         "accelerometer noise sigma");
  p.bind("imu_sigma_gyro_radps", c.imu.sigma_gyro_radps, {0, 10}, "rad/s", "gyro noise sigma");
  // Depth camera.
  auto& cam = c.camera;
  p.bind("camera_enabled", cam.enabled, "simulate the D435i depth camera and publish depth_points");
  p.bind("camera_rate_hz", cam.rate_hz, {0.1, 120}, "Hz", "depth frame rate");
  p.bind("camera_width_px", cam.width_px, {2, 1920}, "px", "depth image width");
  p.bind("camera_height_px", cam.height_px, {2, 1080}, "px", "depth image height");
  p.bind("camera_min_depth_m", cam.min_depth_m, {0, 100}, "m", "nearest valid return");
  p.bind("camera_max_depth_m", cam.max_depth_m, {0.1, 100}, "m", "farthest valid return");
  p.bind("camera_noise_coeff_per_m", cam.noise_coeff_per_m, {0, 1}, "1/m",
         "depth sigma = coeff * z^2");
  p.bind("camera_mount_pitch_rad", cam.mount_pitch_rad, {-kPi / 2, kPi / 2}, "rad",
         "camera pitch on the body (positive = down)");
  // Collisions.
  p.bind("collision_radius_m", c.collision.radius_m, {0, 2}, "m", "collision sphere radius");
  declare_effects(p, c);
  return c;
}

/// The realism effects (defaults = off, i.e. today's model); config/profiles/ switch them on.
template <class Params>
void declare_effects(Params& p, VehicleSimConfig& c) {
  auto& f = c.flight;
  p.bind("battery_end_thrust_fraction", f.battery_end_thrust_fraction, {0.3, 1}, "",
         "battery sag: thrust fraction left at battery_sag_duration_s (1 = off)");
  p.bind("battery_sag_duration_s", f.battery_sag_duration_s, {1, 1e5}, "s",
         "time over which the thrust falls linearly");
  p.bind("ground_effect_rotor_radius_m", f.ground_effect_rotor_radius_m, {0, 1}, "m",
         "Cheeseman-Bennett ground effect rotor radius (0 = off)");
  p.bind("ground_effect_rotor_height_m", f.ground_effect_rotor_height_m, {-0.5, 0.5}, "m",
         "rotor plane above the vehicle reference point");
  p.bind("motor_thrust_gain_spread", f.motor_thrust_gain_spread, {0, 0.5}, "",
         "per-motor thrust gain drawn in 1 +- spread (0 = off)");
  p.bind("motor_imbalance_rate_bias_radps", f.motor_imbalance_rate_bias_radps, {0, 20}, "rad/s",
         "body-rate bias per unit torque imbalance of the motor gains");
  p.bind("wind_mean_speed_mps", c.wind.mean_speed_mps, {0, 30}, "m/s",
         "mean wind speed (0 = none)");
  p.bind("wind_mean_direction_rad", c.wind.mean_direction_rad, {-2 * kPi, 2 * kPi}, "rad",
         "direction the mean wind blows towards (world)");
  p.bind("wind_gust_sigma_mps", c.wind.gust_sigma_mps, {0, 10}, "m/s",
         "Dryden horizontal gust sigma (0 = none)");
  auto& k = c.crawl;
  p.bind("crawl_track_width_m", k.track_width_m, {0.05, 2}, "m",
         "nominal track width of the ICR model");
  p.bind("crawl_icr_expansion", k.icr_expansion, {0.5, 3}, "",
         "track ICR spread / half track (1 = no slip)");
  p.bind("crawl_icr_longitudinal_offset_m", k.icr_longitudinal_offset_m, {-1, 1}, "m",
         "ICR offset along body x: lateral slip v_y = -offset * yaw rate");
  p.bind("crawl_track_efficiency", k.track_efficiency, {0.1, 1.5}, "",
         "track speed efficiency (1 = no slip)");
  p.bind("crawl_track_efficiency_loss_per_radps", k.track_efficiency_loss_per_radps, {0, 1},
         "s/rad", "efficiency lost per rad/s of commanded turn");
  p.bind("crawl_track_asymmetry", k.track_asymmetry, {-0.5, 0.5}, "",
         "right/left efficiency asymmetry");
  p.bind("crawl_breakaway_throttle", k.breakaway_throttle, {0, 0.5}, "",
         "stiction: throttle to start from rest");
  p.bind("crawl_deadband_throttle", k.deadband_throttle, {0, 0.5}, "",
         "a moving robot stops at or below this");
  auto& o = c.odometry;
  p.bind("odometry_latency_jitter_s", o.latency_jitter_s, {0, 1}, "s",
         "latency = latency + U[0, jitter], in order");
  p.bind("odometry_drift_position_m_per_sqrt_s", o.drift_position_m_per_sqrt_s, {0, 1}, "m/sqrt(s)",
         "position random-walk drift");
  p.bind("odometry_drift_yaw_rad_per_sqrt_s", o.drift_yaw_rad_per_sqrt_s, {0, 1}, "rad/sqrt(s)",
         "yaw random-walk drift");
  p.bind("odometry_scale_error", o.scale_error, {-0.5, 0.5}, "",
         "estimated displacement = (1 + e) true displacement");
  p.bind("odometry_dropout_rate_hz", o.dropout_rate_hz, {0, 100}, "Hz",
         "dropout bursts per second (0 = none)");
  p.bind("odometry_dropout_duration_s", o.dropout_duration_s, {0.001, 60}, "s",
         "mean dropout burst length (exponential)");
  p.bind("odometry_outlier_probability", o.outlier_probability, {0, 1}, "",
         "per-sample probability of a position jump");
  p.bind("odometry_outlier_magnitude_m", o.outlier_magnitude_m, {0, 10}, "m",
         "size of an outlier jump");
  auto& i = c.imu;
  p.bind("imu_accel_bias_mps2", i.accel_bias_mps2, {0, 5}, "m/s^2",
         "constant accel bias, per axis U[-v, v]");
  p.bind("imu_gyro_bias_radps", i.gyro_bias_radps, {0, 1}, "rad/s",
         "constant gyro bias, per axis U[-v, v]");
  p.bind("imu_accel_bias_walk_mps2_per_sqrt_s", i.accel_bias_walk_mps2_per_sqrt_s, {0, 1},
         "m/s^2/sqrt(s)", "accel bias random walk");
  p.bind("imu_gyro_bias_walk_radps_per_sqrt_s", i.gyro_bias_walk_radps_per_sqrt_s, {0, 1},
         "rad/s/sqrt(s)", "gyro bias random walk");
}

/// Where a named profile may live: the working directory's config/profiles (the repository
/// root, like scenario_file), profiles/ next to the params file, the source tree's.
std::vector<std::string> profile_search_dirs(const std::string& params_source) {
  std::vector<std::string> dirs{"config/profiles"};
  const std::string first = params_source.substr(0, params_source.find(" + "));
  std::error_code ec;
  if (std::filesystem::is_regular_file(first, ec)) {
    dirs.push_back((std::filesystem::path(first).parent_path() / "profiles").string());
  }
#ifdef HYFCQ_SOURCE_DIR
  dirs.push_back(std::string(HYFCQ_SOURCE_DIR) + "/config/profiles");
#endif
  return dirs;
}

/// The drawn profile of this run (empty when no profile is set).
struct ProfileSetup {
  std::string name;
  std::string path;
  DrawnProfile drawn;
};

/// rt::Parameters with a profile's draw on top: every declaration goes to the real parameters
/// (file value, range check, describe), then a drawn value of the same name replaces the value.
/// `seed` is declared first and draws the profile. Afterwards check() rejects keys that no
/// numeric declaration matched and ranges outside the declared ones.
class ProfiledParameters : public rt::ParameterBinding<ProfiledParameters> {
 public:
  ProfiledParameters(rt::Parameters& params, const ProfileRanges* ranges, ProfileSetup& setup)
      : p_(params), ranges_(ranges), setup_(setup) {}

  const std::string& owner() const { return p_.owner(); }

  double declare_double(const std::string& name, double default_value, rt::Range range,
                        const std::string& unit, const std::string& description) {
    const double value = p_.declare_double(name, default_value, range, unit, description);
    limits_[name] = ProfileLimit{range.min, range.max, false};
    return drawn(name).value_or(value);
  }
  int64_t declare_int(const std::string& name, int64_t default_value, rt::Range range,
                      const std::string& unit, const std::string& description) {
    const int64_t value = p_.declare_int(name, default_value, range, unit, description);
    if (name == "seed") {
      if (ranges_) setup_.drawn = draw_profile(*ranges_, static_cast<uint64_t>(value));
      setup_.drawn.seed = static_cast<uint64_t>(value);
      return value;
    }
    limits_[name] = ProfileLimit{range.min, range.max, true};
    const std::optional<double> d = drawn(name);
    if (!d) return value;
    // Integers: rounded inside the profile's range.
    const ProfileRange& r = *ranges_->find(name);
    const double rounded = std::clamp(std::round(*d), std::ceil(r.min), std::floor(r.max));
    for (auto& [key, v] : setup_.drawn.values) {
      if (key == name) v = rounded;
    }
    return static_cast<int64_t>(rounded);
  }
  bool declare_bool(const std::string& name, bool default_value, const std::string& description) {
    return p_.declare_bool(name, default_value, description);
  }
  std::string declare_string(const std::string& name, const std::string& default_value,
                             const std::string& description,
                             const std::vector<std::string>& allowed = {}) {
    return p_.declare_string(name, default_value, description, allowed);
  }
  std::vector<double> declare_doubles(const std::string& name,
                                      const std::vector<double>& default_value, rt::Range range,
                                      const std::string& unit, const std::string& description) {
    return p_.declare_doubles(name, default_value, range, unit, description);
  }

  /// @throws ProfileError for a key no numeric parameter matched or a range outside its own.
  void check() const {
    if (ranges_) check_profile(*ranges_, limits_);
  }

 private:
  std::optional<double> drawn(const std::string& name) const {
    return ranges_ ? setup_.drawn.value(name) : std::nullopt;
  }

  rt::Parameters& p_;
  const ProfileRanges* ranges_;
  ProfileSetup& setup_;
  std::map<std::string, ProfileLimit> limits_;
};

/// The config from the parameters and, with parameter `profile`, the profile drawn with the
/// seed; writes `profile_report_file` if set.
VehicleSimConfig make_config(rt::Node& node, ProfileSetup& setup) {
  rt::Parameters& p = node.params();
  setup.name = p.declare_string(
      "profile", "",
      "vehicle model profile: ideal | nominal | harsh (config/profiles/<name>.yaml) or a file "
      "path; each run draws its parameters from the ranges with its seed ('' = none)");
  const std::string report_file = p.declare_string(
      "profile_report_file", "", "write {profile, seed, drawn} as JSON at start ('' = no)");
  std::optional<ProfileRanges> ranges;
  VehicleSimConfig c;
  try {
    if (!setup.name.empty()) {
      setup.path = resolve_profile_path(setup.name, profile_search_dirs(p.source()));
      ranges = load_profile(setup.path);
    }
    ProfiledParameters profiled(p, ranges ? &*ranges : nullptr, setup);
    c = declare_config(profiled);
    profiled.check();
  } catch (const ProfileError& e) {
    throw rt::ParameterError("component '" + p.owner() + "': parameter 'profile': " + e.what());
  }
  if (!report_file.empty()) {
    std::error_code ec;
    const std::filesystem::path parent = std::filesystem::path(report_file).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    std::ofstream out(report_file);
    out << profile_report_json(setup.name, setup.drawn);
    if (!out) {
      throw rt::ParameterError("component '" + p.owner() + "': cannot write profile_report_file '" +
                               report_file + "'");
    }
  }
  return c;
}

}  // namespace

/// The vehicle simulator component (see the file comment).
class VehicleSimComponent final : public rt::Component {
 public:
  explicit VehicleSimComponent(rt::Node& node)
      : node_(node),
        scenario_file_(node.params().declare_string(
            "scenario_file", "config/scenarios/open_floor.yaml",
            "scenario YAML (obstacles, start pose); relative to the working directory")),
        config_(make_config(node, profile_)),
        status_period_ns_(rt::rate_to_period_ns(node.params().declare_double(
            "vehicle_status_rate_hz", 2.0, {0.5, 100}, "Hz",
            "fmu/out/vehicle_status rate, also published on every change (PX4 v1.14 "
            "Commander: every 500 ms + on change)"))),
        sim_status_period_ns_(rt::rate_to_period_ns(node.params().declare_double(
            "sim_status_rate_hz", 20.0, {0.5, 1000}, "Hz", "sim_status (ground truth) rate"))),
        servo_crawl_angle_rad_(node.params().declare_double(
            "servo_crawl_angle_rad", 0.0, {-2 * kPi, 2 * kPi}, "rad",
            "servo angle of the CRAWL configuration (as in actuator_bridge)")),
        servo_fly_angle_rad_(node.params().declare_double(
            "servo_fly_angle_rad", kPi / 2, {-2 * kPi, 2 * kPi}, "rad",
            "servo angle of the FLY configuration (as in actuator_bridge)")),
        sim_(std::make_unique<VehicleSim>(config_, load_scenario(scenario_file_), node.now_ns())),
        odometry_pub_(node.create_publisher(rt::topics::kPx4Odometry)),
        status_pub_(node.create_publisher(rt::topics::kPx4Status)),
        imu_pub_(node.create_publisher(rt::topics::kPx4SensorCombined)),
        sim_status_pub_(node.create_publisher(rt::topics::kSimStatus)) {
    if (config_.camera.enabled) depth_pub_ = node.create_publisher(rt::topics::kDepthPoints);
    if (std::abs(servo_fly_angle_rad_ - servo_crawl_angle_rad_) < 1e-6) {
      throw rt::ParameterError(node.name() +
                               ": servo_crawl_angle_rad and servo_fly_angle_rad must differ");
    }
    ocm_sub_ = node.create_subscription(
        rt::topics::kPx4OffboardControlMode,
        [this](const px4m::OffboardControlMode& msg) { on_offboard_control_mode(msg); });
    rates_sub_ = node.create_subscription(
        rt::topics::kPx4RatesSetpoint,
        [this](const px4m::VehicleRatesSetpoint& msg) { on_rates_setpoint(msg); });
    command_sub_ = node.create_subscription(
        rt::topics::kPx4VehicleCommand,
        [this](const px4m::VehicleCommand& msg) { on_vehicle_command(msg); });
    servo_sub_ = node.create_subscription(
        rt::topics::kServoCommand, [this](const m::ServoCommand& msg) { on_servo_command(msg); });
    next_status_ns_ = node.now_ns() + status_period_ns_;
    // sim_status on a fixed grid (t0 + k period), so its stamps line up with the odometry's.
    next_sim_status_ns_ = node.now_ns() + sim_status_period_ns_;
    timer_ = node.create_timer(sim_->step_ns(), [this] { tick(); });
    node.logger().info("scenario '{}' ({}), {} boxes, {} cylinders; dynamics {} Hz, seed {}{}",
                       sim_->scenario().name, scenario_file_, sim_->scenario().boxes.size(),
                       sim_->scenario().cylinders.size(), config_.dynamics_rate_hz, config_.seed,
                       config_.camera.enabled ? ", depth camera on" : "");
    if (!profile_.name.empty()) {
      node.logger().info("profile '{}' ({}): {} values drawn with seed {}", profile_.name,
                         profile_.path, profile_.drawn.values.size(), config_.seed);
    }
  }

 private:
  /// Brings the simulator up to the node clock (inputs then take effect at "now").
  void advance() { sim_->step_to(node_.now_ns()); }

  // ------------------------------------------------------------------------- inputs

  void on_offboard_control_mode(const px4m::OffboardControlMode& msg) {
    advance();
    OffboardControlModeIn in;
    in.position = msg.position();
    in.velocity = msg.velocity();
    in.acceleration = msg.acceleration();
    in.attitude = msg.attitude();
    in.body_rate = msg.body_rate();
    in.actuator = msg.actuator();
    sim_->on_offboard_control_mode(in);
  }

  void on_rates_setpoint(const px4m::VehicleRatesSetpoint& msg) {
    advance();
    RatesSetpointIn in;
    in.roll_radps = msg.roll();
    in.pitch_radps = msg.pitch();
    in.yaw_radps = msg.yaw();
    for (int i = 0; i < 3; ++i) in.thrust_body[i] = msg.thrust_body()[i];
    sim_->on_rates_setpoint(in);  // the emulator drops (and counts) non-finite setpoints
  }

  void on_vehicle_command(const px4m::VehicleCommand& msg) {
    // PX4 ignores commands addressed to another system (0 = broadcast).
    if (msg.target_system() != 0 && msg.target_system() != kSystemId) {
      node_.logger().debug("vehicle_command {} for system {} ignored", msg.command(),
                           msg.target_system());
      return;
    }
    advance();
    VehicleCommandIn in;
    in.command = msg.command();
    in.param1 = msg.param1();
    in.param2 = msg.param2();
    in.param3 = msg.param3();
    const VehicleCommandAck ack = sim_->on_vehicle_command(in);
    node_.logger().info("vehicle_command {} ({}, {}, {}) -> result {}", in.command, in.param1,
                        in.param2, in.param3, static_cast<int>(ack.result));
    publish_vehicle_status();  // PX4 publishes vehicle_status on every change
  }

  void on_servo_command(const m::ServoCommand& msg) {
    if (!std::isfinite(msg.angle_rad())) {
      node_.logger().warn("servo_command with non-finite angle rejected");
      return;
    }
    advance();
    const bool to_fly = std::abs(msg.angle_rad() - servo_fly_angle_rad_) <
                        std::abs(msg.angle_rad() - servo_crawl_angle_rad_);
    const MorphConfiguration target = to_fly ? MorphConfiguration::kFly : MorphConfiguration::kCrawl;
    if (!sim_->on_servo_command(target)) {
      node_.logger().warn("servo_command to {} refused: airborne", to_fly ? "fly" : "crawl");
      return;
    }
    node_.logger().info("servo -> {} ({:.3f} rad)", to_fly ? "fly" : "crawl", msg.angle_rad());
  }

  // ------------------------------------------------------------------------- outputs

  void tick() {
    advance();
    const int64_t now = node_.now_ns();
    for (const OdometrySample& s : sim_->take_odometry()) publish_odometry(s);
    for (const ImuSample& s : sim_->take_imu()) publish_imu(s);
    for (const CollisionEvent& e : sim_->take_collisions()) {
      ++collisions_;
      last_collision_ = e;
      node_.logger().warn("COLLISION #{} at t={:.3f} s, position ({:.3f}, {:.3f}, {:.3f}) m",
                          collisions_, e.timestamp_ns * 1e-9, e.position_m.x(), e.position_m.y(),
                          e.position_m.z());
    }
    for (const TouchdownEvent& e : sim_->take_touchdowns()) {
      node_.logger().info("touchdown at ({:.2f}, {:.2f}) m, vertical speed {:.2f} m/s",
                          e.position_m.x(), e.position_m.y(), e.vertical_speed_mps);
    }
    (void)sim_->take_command_acks();  // answered in on_vehicle_command (no ack topic)
    if (depth_pub_) {
      for (DepthFrame& f : sim_->take_depth_frames()) publish_depth(f);
    }
    const Px4Status px4 = sim_->status().px4;
    const bool changed = px4.arming_state != last_px4_.arming_state ||
                         px4.nav_state != last_px4_.nav_state ||
                         px4.failsafe != last_px4_.failsafe || px4.landed != last_px4_.landed;
    if (px4.nav_state != last_px4_.nav_state || px4.arming_state != last_px4_.arming_state) {
      node_.logger().info("PX4: {} nav_state {} -> {}{}",
                          px4.arming_state == ArmingState::kArmed ? "armed" : "disarmed",
                          static_cast<int>(last_px4_.nav_state), static_cast<int>(px4.nav_state),
                          px4.failsafe ? " (failsafe)" : "");
    }
    if (changed || now >= next_status_ns_) publish_vehicle_status();
    if (now >= next_sim_status_ns_) {
      publish_sim_status();
      next_sim_status_ns_ += sim_status_period_ns_;
      if (next_sim_status_ns_ <= now) next_sim_status_ns_ = now + sim_status_period_ns_;
    }
  }

  void publish_odometry(const OdometrySample& s) {
    px4m::VehicleOdometry msg;
    msg.timestamp(px4::ns_to_us(s.timestamp_ns));
    msg.timestamp_sample(px4::ns_to_us(s.timestamp_sample_ns));
    msg.pose_frame(px4::kPoseFrameNed);
    msg.position(to_f3(px4::enu_to_ned(s.position_m)));
    msg.q(px4::quaternion_to_px4(px4::enu_flu_to_ned_frd(s.attitude)));
    msg.velocity_frame(px4::kVelocityFrameNed);
    msg.velocity(to_f3(px4::enu_to_ned(s.velocity_mps)));
    msg.angular_velocity(to_f3(px4::flu_to_frd(s.body_rates_radps)));
    msg.position_variance(to_f3(px4::enu_variance_to_ned(s.position_variance_m2)));
    msg.orientation_variance(to_f3(s.orientation_variance_rad2));  // roll, pitch, yaw
    msg.velocity_variance(to_f3(px4::enu_variance_to_ned(s.velocity_variance_m2ps2)));
    msg.reset_counter(0);
    msg.quality(0);
    odometry_pub_.publish(std::move(msg));
  }

  void publish_imu(const ImuSample& s) {
    px4m::SensorCombined msg;
    msg.timestamp(px4::ns_to_us(s.timestamp_ns));
    msg.gyro_rad(to_f3(px4::flu_to_frd(s.angular_velocity_radps)));
    const auto dt_us = static_cast<uint32_t>(1e6 / config_.imu.rate_hz);
    msg.gyro_integral_dt(dt_us);
    msg.accelerometer_timestamp_relative(0);
    msg.accelerometer_m_s2(to_f3(px4::flu_to_frd(s.specific_force_mps2)));
    msg.accelerometer_integral_dt(dt_us);
    imu_pub_.publish(std::move(msg));
  }

  void publish_vehicle_status() {
    const int64_t now = node_.now_ns();
    const Px4Status px4 = sim_->status().px4;
    px4m::VehicleStatus msg;
    msg.timestamp(px4::ns_to_us(now));
    msg.armed_time(px4::ns_to_us(px4.armed_time_ns));
    msg.takeoff_time(px4::ns_to_us(px4.takeoff_time_ns));
    msg.arming_state(static_cast<uint8_t>(px4.arming_state));
    msg.nav_state_timestamp(px4::ns_to_us(px4.nav_state_timestamp_ns));
    msg.nav_state_user_intention(static_cast<uint8_t>(px4.nav_state));
    msg.nav_state(static_cast<uint8_t>(px4.nav_state));
    msg.vehicle_type(kVehicleTypeRotaryWing);
    msg.failsafe(px4.failsafe);
    msg.system_type(kMavTypeQuadrotor);
    msg.system_id(kSystemId);
    msg.component_id(1);
    msg.power_input_valid(true);
    msg.safety_off(true);
    msg.pre_flight_checks_pass(true);
    status_pub_.publish(std::move(msg));
    last_px4_ = px4;
    next_status_ns_ = now + status_period_ns_;
  }

  void publish_sim_status() {
    const TruthState& truth = sim_->truth();
    const SimStatus status = sim_->status();
    m::SimStatus msg;
    msg.header(make_header(truth.timestamp_ns, sim_status_seq_++, "world"));
    msg.true_position_m(to_msg(truth.position_m));
    msg.true_orientation(to_msg(truth.attitude));
    msg.true_velocity_mps(to_msg(truth.velocity_mps));
    msg.morph_state(morph_state_code(status.morph.phase));
    msg.on_ground(truth.landed);
    msg.armed(status.px4.arming_state == ArmingState::kArmed);
    msg.offboard(status.px4.nav_state == NavState::kOffboard);
    msg.collision_count(status.collision_count);
    if (last_collision_) {
      msg.last_collision_m(to_msg(last_collision_->position_m));
      msg.last_collision_ns(last_collision_->timestamp_ns);
    }
    sim_status_pub_.publish(std::move(msg));
  }

  void publish_depth(DepthFrame& f) {
    m::PointCloud msg;
    msg.header(make_header(f.timestamp_ns, depth_seq_++, "world"));
    msg.sensor_pose_valid(true);
    msg.sensor_position_m(to_msg(f.sensor_position_m));
    msg.sensor_orientation(to_msg(f.sensor_attitude));
    msg.point_count(static_cast<uint32_t>(f.points_world_m.size()));
    std::vector<float>& xyz = msg.points_xyz_m();
    xyz.reserve(3 * f.points_world_m.size());
    for (const Eigen::Vector3f& p : f.points_world_m) {
      xyz.push_back(p.x());
      xyz.push_back(p.y());
      xyz.push_back(p.z());
    }
    depth_pub_.publish(std::move(msg));
  }

  static constexpr uint8_t kSystemId = 1;  ///< MAV_SYS_ID of the emulated PX4

  rt::Node& node_;
  std::string scenario_file_;
  ProfileSetup profile_;
  VehicleSimConfig config_;
  int64_t status_period_ns_;
  int64_t sim_status_period_ns_;
  double servo_crawl_angle_rad_;
  double servo_fly_angle_rad_;
  std::unique_ptr<VehicleSim> sim_;

  rt::Publisher<px4m::VehicleOdometry> odometry_pub_;
  rt::Publisher<px4m::VehicleStatus> status_pub_;
  rt::Publisher<px4m::SensorCombined> imu_pub_;
  rt::Publisher<m::SimStatus> sim_status_pub_;
  rt::Publisher<m::PointCloud> depth_pub_;
  rt::SubscriptionPtr<px4m::OffboardControlMode> ocm_sub_;
  rt::SubscriptionPtr<px4m::VehicleRatesSetpoint> rates_sub_;
  rt::SubscriptionPtr<px4m::VehicleCommand> command_sub_;
  rt::SubscriptionPtr<m::ServoCommand> servo_sub_;
  rt::TimerHandle timer_;

  Px4Status last_px4_{};
  int64_t next_status_ns_{0};
  int64_t next_sim_status_ns_{0};
  uint32_t sim_status_seq_{0};
  uint32_t depth_seq_{0};
  uint64_t collisions_{0};
  std::optional<CollisionEvent> last_collision_;
};

}  // namespace hyfcq::vehicle_sim

HYFCQ_REGISTER_COMPONENT(hyfcq::vehicle_sim::VehicleSimComponent, "vehicle_sim")
