// actuator_bridge: the only component that knows PX4 (NED/FRD frames, px4_msgs fields, offboard
// rules) and the morph servo.
//
// DDS glue around hyfcq_actuator_bridge:
//  - PX4 -> hyfcq: fmu/out/vehicle_odometry -> odometry (ENU/FLU; invalid/NaN samples rejected
//    and counted), fmu/out/vehicle_status -> autopilot_state, fmu/out/sensor_combined -> imu;
//  - hyfcq -> PX4: only the active tracker's command (active_tracker) passes the CommandGate
//    (crawl clamp 0.2, flight [0, 1], stale watchdog: zero on the ground / hold in the air,
//    non-finite rejected) and goes out as fmu/in/vehicle_rates_setpoint; OffboardControlMode
//    (body_rate) is streamed and the DO_SET_MODE + ARM handshake sent per OffboardSequencer
//    (parameter auto_arm);
//  - morph_command -> servo: backend `sim` publishes servo_command to vehicle_sim, backend
//    `pca9685` drives the servo through Linux i2c-dev;
//  - morph_state: with the `sim` backend the configuration comes from vehicle_sim's sim_status
//    (ground truth of the simulated servo; progress from the travel-time estimate); without a
//    fresh sim_status, and always with `pca9685`, from MorphServo's travel-time estimate;
//  - bridge_status: counters, watchdog state, last fault.
//
// Vehicle condition for the gate: "in the air" = PX4 armed, the arms in FLY and the
// AirborneDetector (odometry height / vertical speed / throttle; PX4 v1.14 exposes no
// vehicle_land_detected over DDS and keeps takeoff_time until disarm, so neither is used); the
// flight throttle range applies only in the air or when the arms are in FLY and the aerial
// tracker is active; otherwise (crawl, morphing, unknown) the crawl clamp applies.
//
// Every vehicle_command (handshake, hold, land) passes one CommandLimiter (at most
// `max_vehicle_commands_per_s` in any 1 s). `px4_namespace` prefixes PX4's topics ("NS" ->
// rt/NS/fmu/...). With `forward_visual_odometry`, vio_odometry (ENU/FLU) goes to PX4's external
// vision input fmu/in/vehicle_visual_odometry (NED/FRD) for EKF2.
#include <cctype>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "hyfcq/actuator_bridge/airborne_detector.hpp"
#include "hyfcq/actuator_bridge/command_gate.hpp"
#include "hyfcq/actuator_bridge/command_limiter.hpp"
#include "hyfcq/actuator_bridge/i2c_bus.hpp"
#include "hyfcq/actuator_bridge/morph_servo.hpp"
#include "hyfcq/actuator_bridge/offboard_sequencer.hpp"
#include "hyfcq/actuator_bridge/pca9685.hpp"
#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/component_params.hpp"
#include "hyfcq/common/enum_names.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/px4/frames.hpp"
#include "hyfcq/px4/px4_types.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/runtime/topic_namespace.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::actuator_bridge {
namespace {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;
namespace px4m = px4_msgs::msg;


const char* tracker_name(uint8_t tracker) {
  switch (tracker) {
    case m::TRACKER_NONE: return "none";
    case m::TRACKER_GROUND: return "ground";
    case m::TRACKER_AERIAL: return "aerial";
  }
  return "invalid";
}

/// True for the 1st, 2nd, ..., 10th, then every 100th occurrence (log rate limiting).
bool worth_logging(uint64_t count) { return count <= 10 || count % 100 == 0; }

std::array<float, 3> f3(const std::array<float, 3>& a) { return a; }
Eigen::Vector3d to_vec(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }
std::array<double, 3> to_d3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
std::array<float, 3> to_f3(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

px4m::VehicleCommand to_dds(const px4::VehicleCommand& c) {
  px4m::VehicleCommand msg;
  msg.timestamp(c.timestamp_us);
  msg.param1(c.param1);
  msg.param2(c.param2);
  msg.param3(c.param3);
  msg.param4(c.param4);
  msg.param5(c.param5);
  msg.param6(c.param6);
  msg.param7(c.param7);
  msg.command(c.command);
  msg.target_system(c.target_system);
  msg.target_component(c.target_component);
  msg.source_system(c.source_system);
  msg.source_component(c.source_component);
  msg.confirmation(c.confirmation);
  msg.from_external(c.from_external);
  return msg;
}

px4m::OffboardControlMode to_dds(const px4::OffboardControlMode& c) {
  px4m::OffboardControlMode msg;
  msg.timestamp(c.timestamp_us);
  msg.position(c.position);
  msg.velocity(c.velocity);
  msg.acceleration(c.acceleration);
  msg.attitude(c.attitude);
  msg.body_rate(c.body_rate);
  msg.actuator(c.actuator);
  return msg;
}

px4m::VehicleRatesSetpoint to_dds(const px4::VehicleRatesSetpoint& c) {
  px4m::VehicleRatesSetpoint msg;
  msg.timestamp(c.timestamp_us);
  msg.roll(c.roll);
  msg.pitch(c.pitch);
  msg.yaw(c.yaw);
  msg.thrust_body(c.thrust_body);
  msg.reset_integral(c.reset_integral);
  return msg;
}

/// PX4 namespace: empty, or ROS-name tokens [A-Za-z0-9_] separated by single '/'.
bool valid_namespace(const std::string& ns) {
  if (ns.empty()) return true;
  if (ns.front() == '/' || ns.back() == '/' || ns.find("//") != std::string::npos) return false;
  for (char c : ns) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/')) return false;
  }
  return true;
}

px4::VehicleOdometry from_dds(const px4m::VehicleOdometry& msg) {
  px4::VehicleOdometry o;
  o.timestamp_us = msg.timestamp();
  o.timestamp_sample_us = msg.timestamp_sample();
  o.pose_frame = msg.pose_frame();
  o.position = msg.position();
  o.q = msg.q();
  o.velocity_frame = msg.velocity_frame();
  o.velocity = msg.velocity();
  o.angular_velocity = msg.angular_velocity();
  o.position_variance = msg.position_variance();
  o.orientation_variance = msg.orientation_variance();
  o.velocity_variance = msg.velocity_variance();
  o.reset_counter = msg.reset_counter();
  o.quality = msg.quality();
  return o;
}

const char* to_string(px4::OdometryStatus s) {
  static constexpr std::array kNames{"ok", "invalid pose (NaN or zero quaternion)",
                                     "invalid velocity (NaN)", "unsupported frame"};
  return enum_name<px4::OdometryStatus::kUnsupportedFrame>(s, kNames, "unknown");
}

}  // namespace

/// The actuator bridge component (see the file comment).
class ActuatorBridge final : public rt::Component {
 public:
  explicit ActuatorBridge(rt::Node& node)
      : node_(node),
        px4_topic_(declare_namespace(node)),
        gate_(declare_gate_config(node.params())),
        sequencer_(declare_sequencer_config(node.params())),
        px4_status_timeout_ns_(declare_duration_ns(
            node.params(), "px4_status_timeout_s", 2.0, {0.1, 30},
            "PX4 vehicle_status older than this = autopilot disconnected (PX4 v1.14 sends "
            "2 Hz + on change: 2 s = three lost samples)")),
        limiter_(declare_limiter_config(node.params())),
        airborne_(declare_airborne_config(node.params())),
        forward_vio_(node.params().declare_bool(
            "forward_visual_odometry", false,
            "forward vio_odometry to PX4's fmu/in/vehicle_visual_odometry (EKF2 external "
            "vision; robot: true, sim: false)")),
        control_period_ns_(rt::rate_to_period_ns(node.params().declare_double(
            "control_rate_hz", 100.0, {10, 1000}, "Hz",
            "gate/watchdog step and rates-setpoint rate (also sent on every command)"))),
        status_period_ns_(rt::rate_to_period_ns(node.params().declare_double(
            "status_rate_hz", 10.0, {0.1, 100}, "Hz", "bridge_status rate"))),
        sim_status_timeout_ns_(declare_duration_ns(
            node.params(), "sim_status_timeout_s", 0.5, {0.05, 10},
            "sim backend: sim_status older than this falls back to the travel-time estimate")),
        servo_backend_(node.params().declare_string("servo_backend", "sim",
                                                    "morph servo backend", {"sim", "pca9685"})),
        assumed_fly_(node.params().declare_string(
                         "initial_morph", "crawl",
                         "configuration assumed until the first morph command / sim report",
                         {"crawl", "fly"}) == "fly"),
        odometry_pub_(node.create_publisher(rt::topics::kOdometry)),
        imu_pub_(node.create_publisher(rt::topics::kImu)),
        autopilot_pub_(node.create_publisher(rt::topics::kAutopilotState)),
        rates_pub_(node.create_publisher(px4_topic_(rt::topics::kPx4RatesSetpoint))),
        ocm_pub_(node.create_publisher(px4_topic_(rt::topics::kPx4OffboardControlMode))),
        command_pub_(node.create_publisher(px4_topic_(rt::topics::kPx4VehicleCommand))),
        morph_pub_(node.create_publisher(rt::topics::kMorphState)),
        status_pub_(node.create_publisher(rt::topics::kBridgeStatus)) {
    setup_servo(node.params());
    odometry_sub_ = node.create_subscription(
        px4_topic_(rt::topics::kPx4Odometry),
        [this](const px4m::VehicleOdometry& m) { on_px4_odometry(m); });
    px4_status_sub_ = node.create_subscription(
        px4_topic_(rt::topics::kPx4Status),
        [this](const px4m::VehicleStatus& m) { on_px4_status(m); });
    if (forward_vio_) {
      vio_pub_ = node.create_publisher(px4_topic_(rt::topics::kPx4VisualOdometry));
      vio_sub_ = node.create_subscription(
          rt::topics::kVioOdometry, [this](const m::Odometry& m) { on_vio_odometry(m); });
    }
    imu_sub_ = node.create_subscription(
        px4_topic_(rt::topics::kPx4SensorCombined),
        [this](const px4m::SensorCombined& m) { on_sensor_combined(m); });
    ground_sub_ = node.create_subscription(
        rt::topics::kGroundCommand,
        [this](const m::ActuatorCommand& c) { on_command(m::TRACKER_GROUND, c); });
    aerial_sub_ = node.create_subscription(
        rt::topics::kAerialCommand,
        [this](const m::ActuatorCommand& c) { on_command(m::TRACKER_AERIAL, c); });
    active_sub_ = node.create_subscription(
        rt::topics::kActiveTracker, [this](const m::ActiveTracker& m) { on_active_tracker(m); });
    morph_sub_ = node.create_subscription(
        rt::topics::kMorphCommand, [this](const m::MorphCommand& m) { on_morph_command(m); });
    if (servo_backend_ == "sim") {
      servo_pub_ = node.create_publisher(rt::topics::kServoCommand);
      sim_status_sub_ = node.create_subscription(
          rt::topics::kSimStatus, [this](const m::SimStatus& m) { on_sim_status(m); });
    }
    control_timer_ = node.create_timer(control_period_ns_, [this] { control_step(); });
    status_timer_ = node.create_timer(status_period_ns_, [this] {
      publish_bridge_status();
      publish_morph_state(/*force=*/false);
      check_autopilot_connection();
    });
    node.logger().info(
        "auto_arm {}, servo backend {}, watchdog {} ms, crawl clamp {}, flight max {}, PX4 "
        "topics rt/{}fmu/..., visual odometry to PX4 {}",
        auto_arm_ ? "on" : "off", servo_backend_, gate_.config().stale_timeout_ns / 1'000'000,
        gate_.config().crawl_throttle_max, gate_.config().flight_throttle_max,
        px4_topic_.ns().empty() ? "" : px4_topic_.ns() + "/", forward_vio_ ? "on" : "off");
  }

 private:
  // ------------------------------------------------------------------------- configuration

  static std::string declare_namespace(rt::Node& node) {
    const std::string ns = node.params().declare_string(
        "px4_namespace", "",
        "PX4 uXRCE-DDS namespace (PX4 started with -n NS): '' -> fmu/..., 'NS' -> NS/fmu/...");
    if (!valid_namespace(ns)) {
      throw rt::ParameterError(node.name() + ": px4_namespace '" + ns +
                               "' invalid: use [A-Za-z0-9_] tokens separated by '/', no "
                               "leading or trailing '/'");
    }
    return ns;
  }

  static CommandLimiterConfig declare_limiter_config(rt::Parameters& p) {
    CommandLimiterConfig c;
    c.max_commands = static_cast<int>(p.declare_int(
        "max_vehicle_commands_per_s", 4, {1, 20}, "1/s",
        "at most this many vehicle_commands to PX4 in any 1 s (campaign limit 5)"));
    return c;
  }

  static AirborneDetectorConfig declare_airborne_config(rt::Parameters& p) {
    AirborneDetectorConfig c;
    p.bind("airborne_takeoff_height_m", c.takeoff_height_m, {0.02, 2}, "m",
           "odometry height above the ground reference = airborne");
    p.bind("airborne_landed_height_m", c.landed_height_m, {0.01, 1}, "m",
           "within this of the ground reference = down");
    p.bind("airborne_landed_speed_mps", c.landed_speed_mps, {0.01, 2}, "m/s",
           "|vz| below this = still");
    p.bind("airborne_landed_throttle", c.landed_throttle, {0, 1}, "",
           "forwarded throttle below this = low thrust");
    c.landed_time_ns = declare_duration_ns(p, "airborne_landed_time_s", 0.5, {0, 10},
                                           "down and still this long = landed");
    return c;
  }

  static CommandGateConfig declare_gate_config(rt::Parameters& p) {
    CommandGateConfig c;
    c.stale_timeout_ns =
        declare_duration_ns(p, "command_timeout_s", 0.1, {0.005, 5},
                            "watchdog: active command older than this -> ground zero / air hold");
    c.crawl_throttle_max = p.declare_double("crawl_throttle_max", 0.2, {0, 1}, "",
                                            "throttle clamp in crawl mode (paper: 0.2)");
    c.flight_throttle_max = p.declare_double("flight_throttle_max", 1.0, {0, 1}, "",
                                             "throttle clamp in flight");
    c.max_body_rate_radps = p.declare_double("max_body_rate_radps", 12.0, {0.1, 50}, "rad/s",
                                             "commands with a larger |rate| are rejected");
    c.max_future_ns = declare_duration_ns(p, "max_command_lead_s", 0.05, {0, 10},
                                          "tolerated command stamp lead over now");
    c.hold_retry_interval_ns =
        declare_duration_ns(p, "hold_retry_interval_s", 0.3, {0.01, 10},
                            "hold request repetition while PX4 stays in OFFBOARD");
    c.hold_fallback_timeout_ns = declare_duration_ns(
        p, "hold_fallback_timeout_s", 0.6, {0.05, 10},
        "PX4 still in OFFBOARD this long after the hold request -> AUTO_LAND (NAV_LAND)");
    c.land_retry_interval_ns =
        declare_duration_ns(p, "land_retry_interval_s", 0.5, {0.05, 10},
                            "AUTO_LAND request repetition while PX4 stays in OFFBOARD");
    c.reengage_settle_ns = declare_duration_ns(
        p, "reengage_settle_s", 1.0, {0, 30},
        "after an in-air hold: command stream fresh this long before re-engaging offboard");
    c.reengage_min_interval_ns = declare_duration_ns(p, "reengage_min_interval_s", 5.0, {0, 300},
                                                     "at most one in-air re-engage per this");
    return c;
  }

  OffboardSequencerConfig declare_sequencer_config(rt::Parameters& p) {
    OffboardSequencerConfig c;
    auto_arm_ = p.declare_bool("auto_arm", false,
                               "send DO_SET_MODE(OFFBOARD) + ARM ourselves (sim: true; robot: "
                               "false, the pilot switches and arms)");
    c.auto_arm = auto_arm_;
    c.stream_period_ns = rt::rate_to_period_ns(p.declare_double(
        "offboard_rate_hz", 10.0, {2.5, 100}, "Hz",
        "OffboardControlMode stream rate (PX4 needs > 2 Hz)"));
    c.setpoints_before_request = static_cast<int>(
        p.declare_int("offboard_setpoints_before_request", 12, {1, 1000}, "",
                      "stream length before the mode/arm request (PX4 wants ~1 s)"));
    c.retry_interval_ns = declare_duration_ns(p, "offboard_retry_interval_s", 1.0, {0.1, 30},
                                              "re-send unconfirmed mode/arm");
    c.max_attempts = static_cast<int>(p.declare_int("offboard_max_attempts", 5, {0, 1000}, "",
                                                    "request rounds before giving up; 0 = no limit"));
    c.status_timeout_ns =
        declare_duration_ns(p, "sequencer_status_timeout_s", 2.0, {0.1, 30},
                            "handshake restarts after PX4 status was lost this long");
    c.target_system = static_cast<uint8_t>(
        p.declare_int("px4_target_system", 1, {0, 255}, "", "MAV_SYS_ID of PX4"));
    c.target_component = static_cast<uint8_t>(
        p.declare_int("px4_target_component", 1, {0, 255}, "", "PX4 component id"));
    c.source_system = static_cast<uint8_t>(
        p.declare_int("source_system", 1, {0, 255}, "", "our system id in vehicle commands"));
    c.source_component = static_cast<uint8_t>(p.declare_int(
        "source_component", 1, {0, 255}, "", "our component id in vehicle commands"));
    target_system_ = c.target_system;
    target_component_ = c.target_component;
    source_system_ = c.source_system;
    source_component_ = c.source_component;
    return c;
  }

  void setup_servo(rt::Parameters& p) {
    MorphServoConfig sc;
    sc.channel = static_cast<int>(
        p.declare_int("servo_channel", 0, {0, pca9685::kChannelCount - 1}, "", "PCA9685 channel"));
    sc.crawl_angle_rad = p.declare_double("servo_crawl_angle_rad", 0.0, {-2 * kPi, 2 * kPi},
                                          "rad", "servo angle of the CRAWL configuration");
    sc.fly_angle_rad = p.declare_double("servo_fly_angle_rad", kPi / 2, {-2 * kPi, 2 * kPi}, "rad",
                                        "servo angle of the FLY configuration");
    sc.travel_time_s = p.declare_double("morph_travel_time_s", 1.5, {0.01, 30}, "s",
                                        "full crawl <-> fly servo travel (DS3230, est.)");
    sc.calibration.min_pulse_us = p.declare_double("servo_min_pulse_us", 500.0, {100, 3000}, "us",
                                                   "pulse at servo_min_angle_rad");
    sc.calibration.max_pulse_us = p.declare_double("servo_max_pulse_us", 2500.0, {100, 3000},
                                                   "us", "pulse at servo_max_angle_rad");
    sc.calibration.min_angle_rad = p.declare_double("servo_min_angle_rad", 0.0,
                                                    {-2 * kPi, 2 * kPi}, "rad",
                                                    "calibrated angle at the minimum pulse");
    sc.calibration.max_angle_rad = p.declare_double("servo_max_angle_rad", 1.5 * kPi,
                                                    {-2 * kPi, 2 * kPi}, "rad",
                                                    "calibrated angle at the maximum pulse");
    Pca9685Config pc;
    const std::string device = p.declare_string("i2c_device", "/dev/i2c-1",
                                                "pca9685 backend: Linux i2c-dev device");
    pc.address = static_cast<uint8_t>(p.declare_int("pca9685_address", pca9685::kDefaultAddress,
                                                    {0x03, 0x77}, "", "7-bit I2C address"));
    pc.pwm_hz = p.declare_double("pca9685_pwm_hz", 50.0, {24, 1526}, "Hz", "servo frame rate");
    pc.oscillator_hz = p.declare_double("pca9685_oscillator_hz", 25e6, {1e6, 50e6}, "Hz",
                                        "PCA9685 oscillator (internal 25 MHz)");
    if (!(sc.calibration.max_pulse_us > sc.calibration.min_pulse_us) ||
        !(sc.calibration.max_angle_rad > sc.calibration.min_angle_rad)) {
      throw rt::ParameterError(node_.name() +
                               ": servo calibration needs max_pulse > min_pulse and "
                               "max_angle > min_angle");
    }
    servo_travel_time_s_ = sc.travel_time_s;
    if (servo_backend_ == "pca9685") {
      bus_ = std::make_unique<LinuxI2cBus>(device);  // throws naming the device
    } else {
      bus_ = std::make_unique<FakeI2cBus>();  // the estimate only; the sim gets servo_command
    }
    pwm_ = std::make_unique<Pca9685>(*bus_, pc);
    if (servo_backend_ == "pca9685") {
      pwm_->initialize();
      node_.logger().info("PCA9685 at 0x{:02x} on {} initialized (prescale {})", pc.address,
                          device, pwm_->prescale());
    }
    servo_ = std::make_unique<MorphServo>(*pwm_, sc);
  }

  // ------------------------------------------------------------------------- PX4 -> hyfcq

  void on_px4_odometry(const px4m::VehicleOdometry& msg) {
    px4::OdometryEnu odom;
    const px4::OdometryStatus s = px4::convert_odometry(from_dds(msg), &odom);
    if (s != px4::OdometryStatus::kOk) {
      ++odometry_rejected_;
      set_fault(std::string("odometry rejected: ") + to_string(s));
      if (worth_logging(odometry_rejected_)) {
        node_.logger().warn("PX4 odometry rejected ({} so far): {}", odometry_rejected_,
                            to_string(s));
      }
      return;
    }
    m::Odometry out;
    out.header(make_header(odom.stamp_ns, odometry_seq_++, "world"));
    out.position_m(to_msg(odom.position_m));
    out.orientation(to_msg(odom.q_enu_flu));
    out.velocity_mps(to_msg(odom.velocity_mps));
    out.angular_velocity_radps(to_msg(odom.angular_velocity_radps));
    out.position_variance_m2(to_d3(odom.position_variance_m2));
    out.orientation_variance_rad2(to_d3(odom.orientation_variance_rad2));
    out.velocity_variance_m2ps2(to_d3(odom.velocity_variance_m2ps2));
    out.reset_counter(odom.reset_counter);
    odometry_pub_.publish(std::move(out));
    airborne_.on_odometry(odom.position_m.z(), odom.velocity_mps.z(), last_throttle_,
                          node_.now_ns());
    // The mode manager's touchdown waits for "landed": say it when it changes, not only with
    // PX4's 2 Hz status.
    if (published_landed_ != !in_air()) publish_autopilot_state();
  }

  /// vio_odometry (world ENU / body FLU) -> fmu/in/vehicle_visual_odometry (NED / FRD).
  /// timestamp_sample carries the VIO stamp; PX4's uXRCE-DDS client maps the companion's clock
  /// to PX4's with its timesync (check `hyfcq-px4_check` reports the offset).
  void on_vio_odometry(const m::Odometry& msg) {
    const Eigen::Vector3d p = to_eigen(msg.position_m());
    const Eigen::Vector3d v = to_eigen(msg.velocity_mps());
    const Eigen::Quaterniond q = to_eigen(msg.orientation());
    if (!p.allFinite() || !v.allFinite() || !q.coeffs().allFinite() || q.norm() < 0.5 ||
        msg.header().stamp_ns() <= 0) {
      ++vio_rejected_;
      set_fault("vio_odometry rejected: non-finite pose/velocity or bad stamp");
      if (worth_logging(vio_rejected_)) {
        node_.logger().warn("vio_odometry rejected ({} so far): non-finite or bad stamp",
                            vio_rejected_);
      }
      return;
    }
    px4m::VehicleOdometry out;
    out.timestamp(px4::ns_to_us(node_.now_ns()));
    out.timestamp_sample(px4::ns_to_us(msg.header().stamp_ns()));
    out.pose_frame(px4::kPoseFrameNed);
    out.position(to_f3(px4::enu_to_ned(p)));
    out.q(px4::quaternion_to_px4(px4::enu_flu_to_ned_frd(q.normalized())));
    out.velocity_frame(px4::kVelocityFrameNed);
    out.velocity(to_f3(px4::enu_to_ned(v)));
    out.angular_velocity(to_f3(px4::flu_to_frd(to_eigen(msg.angular_velocity_radps()))));
    const auto& pv = msg.position_variance_m2();
    const auto& ov = msg.orientation_variance_rad2();
    const auto& vv = msg.velocity_variance_m2ps2();
    out.position_variance(to_f3(px4::enu_variance_to_ned({pv[0], pv[1], pv[2]})));
    out.orientation_variance(to_f3(Eigen::Vector3d(ov[0], ov[1], ov[2])));
    out.velocity_variance(to_f3(px4::enu_variance_to_ned({vv[0], vv[1], vv[2]})));
    out.reset_counter(static_cast<uint8_t>(msg.reset_counter()));
    out.quality(0);  // unknown
    vio_pub_.publish(std::move(out));
  }

  void on_sensor_combined(const px4m::SensorCombined& msg) {
    const Eigen::Vector3d gyro = to_vec(f3(msg.gyro_rad()));
    const Eigen::Vector3d accel = to_vec(f3(msg.accelerometer_m_s2()));
    if (!gyro.allFinite() || !accel.allFinite()) {
      ++imu_rejected_;
      set_fault("sensor_combined rejected: non-finite");
      if (worth_logging(imu_rejected_)) {
        node_.logger().warn("PX4 sensor_combined rejected ({} so far): non-finite", imu_rejected_);
      }
      return;
    }
    m::Imu out;
    out.header(make_header(static_cast<int64_t>(msg.timestamp()) * 1000, imu_seq_++, "body"));
    out.angular_velocity_radps(to_msg(px4::frd_to_flu(gyro)));
    out.linear_acceleration_mps2(to_msg(px4::frd_to_flu(accel)));
    imu_pub_.publish(std::move(out));
  }

  void on_px4_status(const px4m::VehicleStatus& msg) {
    const int64_t now = node_.now_ns();
    px4_status_ = msg;
    last_px4_status_ns_ = now;
    px4::VehicleStatus plain;
    plain.timestamp_us = msg.timestamp();
    plain.arming_state = msg.arming_state();
    plain.nav_state = msg.nav_state();
    plain.failsafe = msg.failsafe();
    sequencer_.on_status(plain, now);
    airborne_.on_armed(msg.arming_state() == px4::kArmingStateArmed);
    if (msg.failsafe() && !last_failsafe_) {
      set_fault("PX4 failsafe (nav_state " + std::to_string(msg.nav_state()) + ")");
      node_.logger().warn("PX4 reports failsafe, nav_state {}", msg.nav_state());
    }
    last_failsafe_ = msg.failsafe();
    publish_autopilot_state();
  }

  bool px4_connected(int64_t now) const {
    return last_px4_status_ns_ && now - *last_px4_status_ns_ <= px4_status_timeout_ns_;
  }

  void check_autopilot_connection() {
    const bool connected = px4_connected(node_.now_ns());
    if (connected != published_connected_) {
      if (!connected) {
        set_fault("PX4 vehicle_status lost");
        node_.logger().warn("PX4 vehicle_status lost");
      }
      publish_autopilot_state();
    }
  }

  void publish_autopilot_state() {
    const int64_t now = node_.now_ns();
    m::AutopilotState out;
    out.header(make_header(now, autopilot_seq_++));
    const bool connected = px4_connected(now);
    out.connected(connected);
    if (px4_status_) {
      out.armed(px4_status_->arming_state() == px4::kArmingStateArmed);
      out.offboard(px4_status_->nav_state() == px4::kNavStateOffboard);
      out.failsafe(px4_status_->failsafe());
      out.px4_arming_state(px4_status_->arming_state());
      out.px4_nav_state(px4_status_->nav_state());
    }
    out.landed(!in_air());
    published_landed_ = out.landed();
    published_connected_ = connected;
    autopilot_pub_.publish(std::move(out));
  }

  // ------------------------------------------------------------------------- hyfcq -> PX4

  /// Current morph configuration as MorphState.state (m::MORPH_STATE_*).
  uint8_t morph_state() const { return current_morph().state(); }

  bool in_air() const {
    return px4_status_ && px4_status_->arming_state() == px4::kArmingStateArmed &&
           airborne_.airborne() && morph_state() == m::MORPH_STATE_FLY;
  }

  VehicleCondition vehicle_condition() const {
    VehicleCondition v;
    v.in_air = in_air();
    const bool fly = v.in_air || (morph_state() == m::MORPH_STATE_FLY &&
                                  active_tracker_ == m::TRACKER_AERIAL);
    v.mode = fly ? LocomotionMode::kFly : LocomotionMode::kCrawl;
    const bool known = px4_connected(node_.now_ns()) && px4_status_;
    v.px4_offboard = !known || px4_status_->nav_state() == px4::kNavStateOffboard;
    v.px4_armed = !known || px4_status_->arming_state() == px4::kArmingStateArmed;
    return v;
  }

  void on_active_tracker(const m::ActiveTracker& msg) {
    if (msg.tracker() > m::TRACKER_AERIAL) {
      set_fault("active_tracker " + std::to_string(msg.tracker()) + " invalid: using none");
      node_.logger().error("active_tracker {} is not 0/1/2: no tracker forwarded", msg.tracker());
      active_tracker_ = m::TRACKER_NONE;
      return;
    }
    if (msg.tracker() != active_tracker_) {
      node_.logger().info("active tracker: {} -> {}", tracker_name(active_tracker_),
                          tracker_name(msg.tracker()));
    }
    active_tracker_ = msg.tracker();
  }

  void on_command(uint8_t source, const m::ActuatorCommand& msg) {
    const int64_t now = node_.now_ns();
    if (source != active_tracker_) {
      ++rejected_inactive_;
      if (worth_logging(rejected_inactive_)) {
        node_.logger().debug("{} command ignored: active tracker is {}", tracker_name(source),
                             tracker_name(active_tracker_));
      }
      return;
    }
    TrackerCommand cmd;
    cmd.throttle = msg.throttle();
    cmd.body_rates_flu_radps = to_eigen(msg.body_rates_radps());
    cmd.stamp_ns = msg.header().stamp_ns();
    const std::optional<RejectReason> reason = gate_.submit(cmd, now);
    if (reason) {
      const uint64_t total = gate_.stats().rejected_total();
      set_fault(std::string(tracker_name(source)) + " command rejected: " + to_string(*reason));
      if (worth_logging(total)) {
        node_.logger().warn("{} command rejected ({} rejected so far): {}", tracker_name(source),
                            total, to_string(*reason));
      }
      return;
    }
    send_gate_output(gate_.step(vehicle_condition(), now), now);  // forward without delay
  }

  void control_step() {
    const int64_t now = node_.now_ns();
    const GateOutput gate = gate_.step(vehicle_condition(), now);
    send_gate_output(gate, now);
    resend_servo_if_not_followed(now);
    const OffboardState before = sequencer_.state();
    const OffboardStep step = sequencer_.step(now, /*offboard_wanted=*/!gate_.hold_latched(),
                                              /*stream_wanted=*/!gate.stop_offboard_stream);
    if (step.control_mode) ocm_pub_.publish(to_dds(*step.control_mode));
    for (const px4::VehicleCommand& c : step.commands) send_vehicle_command(c, "handshake");
    // This bridge's own heartbeat gap (a stall of the process, or the stream stopped for a
    // hold) makes PX4 leave OFFBOARD by its offboard-loss failsafe. That preemption is ours,
    // not a pilot's: latch the hold so that the gate's release rules re-engage offboard once
    // the commands are fresh again (ground: at once; air: settle time, at most once per
    // interval). Without this a stall on the ground would leave the mission stuck.
    if (last_control_ns_ >= 0 && now - last_control_ns_ > kHeartbeatGapNs) last_gap_ns_ = now;
    if (gate.stop_offboard_stream) last_gap_ns_ = now;
    last_control_ns_ = now;
    if (step.state == OffboardState::kPreempted && before != OffboardState::kPreempted &&
        auto_arm_ && last_gap_ns_ >= 0 && now - last_gap_ns_ <= kGapMemoryNs) {
      gate_.latch_hold(now);
      set_fault("PX4 left OFFBOARD after this bridge's heartbeat gap: re-engage when fresh");
      node_.logger().warn("PX4 left OFFBOARD after a heartbeat gap {:.2f} s ago: re-engaging "
                          "when the commands are fresh",
                          (now - last_gap_ns_) * 1e-9);
    }
    if (step.state != before) {
      node_.logger().info("offboard: {} -> {}", to_string(before), to_string(step.state));
      if (step.state == OffboardState::kFailed || step.state == OffboardState::kPreempted) {
        set_fault(std::string("offboard ") + to_string(step.state));
      }
    }
  }

  /// Publishes a vehicle_command if the limiter allows it (dropped ones are counted; every
  /// sender repeats unconfirmed requests).
  void send_vehicle_command(const px4::VehicleCommand& c, const char* why) {
    if (!limiter_.try_send(node_.now_ns())) {
      set_fault("vehicle_command rate limit: dropped command " + std::to_string(c.command));
      if (worth_logging(limiter_.dropped())) {
        node_.logger().warn("vehicle_command {} ({}) dropped by the rate limit ({} so far)",
                            c.command, why, limiter_.dropped());
      }
      return;
    }
    node_.logger().info("-> PX4 vehicle_command {} ({}, {}, {}) [{}]", c.command, c.param1,
                        c.param2, c.param3, why);
    command_pub_.publish(to_dds(c));
  }

  void send_gate_output(const GateOutput& out, int64_t now) {
    if (out.released) {
      // The command stream is back after a hold this bridge latched (in the air: fresh for
      // the settle time, and not more often than the minimum interval): re-run the offboard
      // handshake (with auto_arm off it waits for the pilot again).
      sequencer_.restart();
      set_fault("command stream back after a hold: re-engaging offboard");
      node_.logger().warn("command stream back after a hold (release {}): re-engaging offboard",
                          gate_.stats().releases);
    }
    const bool stale = out.status == GateStatus::kNoCommand ||
                       out.status == GateStatus::kStaleOnGround ||
                       out.status == GateStatus::kStaleInAir;
    if (stale && !watchdog_active_ && had_fresh_command_) {
      ++watchdog_trips_;
      set_fault(out.status == GateStatus::kStaleInAir
                    ? "watchdog: command stale in the air -> PX4 hold"
                    : "watchdog: command stale on the ground -> zero throttle");
      node_.logger().warn("watchdog tripped ({}): {}", watchdog_trips_, to_string(out.status));
    }
    if (!stale) had_fresh_command_ = true;
    watchdog_active_ = stale;
    switch (out.action) {
      case GateAction::kSendRates:
        last_throttle_ = -static_cast<double>(out.rates.thrust_body[2]);
        rates_pub_.publish(to_dds(out.rates));
        break;
      case GateAction::kRequestHold:
      case GateAction::kRequestLand: {
        px4::VehicleCommand hold = out.hold_command;
        hold.target_system = target_system_;
        hold.target_component = target_component_;
        hold.source_system = source_system_;
        hold.source_component = source_component_;
        if (hold.timestamp_us == 0) hold.timestamp_us = px4::ns_to_us(now);
        const bool land = out.action == GateAction::kRequestLand;
        if (land) set_fault("PX4 did not leave OFFBOARD after the hold request: AUTO_LAND");
        send_vehicle_command(hold, land ? "AUTO_LAND fallback" : "hold request");
        break;
      }
      case GateAction::kNone:
        break;
    }
  }

  // ------------------------------------------------------------------------- morph servo

  void on_morph_command(const m::MorphCommand& msg) {
    const int64_t now = node_.now_ns();
    if (msg.target() > m::MORPH_TARGET_FLY) {
      ++rejected_morph_;
      set_fault("morph_command target " + std::to_string(msg.target()) + " invalid");
      node_.logger().error("morph_command target {} is not 0 (crawl) / 1 (fly): ignored",
                           msg.target());
      return;
    }
    if (in_air()) {
      ++rejected_morph_;
      set_fault("morph_command refused in the air");
      node_.logger().error("morph_command refused: airborne");
      return;
    }
    const MorphTarget target =
        msg.target() == m::MORPH_TARGET_FLY ? MorphTarget::kFly : MorphTarget::kCrawl;
    try {
      servo_->command(target, now);
    } catch (const std::exception& e) {
      set_fault(std::string("servo write failed: ") + e.what());
      node_.logger().error("servo write failed: {}", e.what());
      return;
    }
    commanded_target_ = msg.target();
    publish_servo_command(now);
    node_.logger().info("morph -> {} (servo {} backend)",
                        msg.target() == m::MORPH_TARGET_FLY ? "fly" : "crawl", servo_backend_);
    publish_morph_state(/*force=*/true);
  }

  /// The `sim` backend's servo command for the commanded target (a PWM level on the robot).
  void publish_servo_command(int64_t now) {
    if (!servo_pub_ || !commanded_target_) return;
    m::ServoCommand sc;
    sc.header(make_header(now, servo_seq_++));
    sc.angle_rad(*commanded_target_ == m::MORPH_TARGET_FLY ? servo_->config().fly_angle_rad
                                                           : servo_->config().crawl_angle_rad);
    sc.travel_time_s(servo_travel_time_s_);
    servo_pub_.publish(std::move(sc));
    last_servo_publish_ns_ = now;
  }

  /// Repeats the `sim` backend's command while vehicle_sim has not followed it (see
  /// should_repeat_sim_servo_command).
  void resend_servo_if_not_followed(int64_t now) {
    if (!servo_pub_ || !commanded_target_ || !sim_morph_state_) return;
    const MorphTarget commanded =
        *commanded_target_ == m::MORPH_TARGET_FLY ? MorphTarget::kFly : MorphTarget::kCrawl;
    const uint8_t sim = *sim_morph_state_;
    const MorphState simulated = sim == m::MORPH_STATE_CRAWL      ? MorphState::kCrawl
                                 : sim == m::MORPH_STATE_MORPHING ? MorphState::kMorphing
                                 : sim == m::MORPH_STATE_FLY      ? MorphState::kFly
                                                                  : MorphState::kUnknown;
    if (!should_repeat_sim_servo_command(commanded, simulated, in_air(), now - last_servo_publish_ns_))
      return;
    node_.logger().info("servo command repeated: vehicle_sim has not followed it");
    publish_servo_command(now);
  }

  void on_sim_status(const m::SimStatus& msg) {
    sim_morph_state_ = msg.morph_state();
    last_sim_status_ns_ = node_.now_ns();
  }

  /// The morph state to report (see the file comment for the sources).
  m::MorphState current_morph() const {
    const int64_t now = node_.now_ns();
    const MorphEstimate est = servo_->estimate(now);
    m::MorphState out;
    out.header().stamp_ns(now);
    const bool sim_fresh = sim_morph_state_ && last_sim_status_ns_ &&
                           now - *last_sim_status_ns_ <= sim_status_timeout_ns_ &&
                           *sim_morph_state_ <= m::MORPH_STATE_FLY;
    if (sim_fresh) {
      out.state(*sim_morph_state_);
      out.target(commanded_target_ ? *commanded_target_
                     : *sim_morph_state_ == m::MORPH_STATE_FLY ? m::MORPH_TARGET_FLY
                                                               : m::MORPH_TARGET_CRAWL);
      out.progress(*sim_morph_state_ == m::MORPH_STATE_MORPHING ? std::min(est.progress, 0.99)
                                                                : 1.0);
      return out;
    }
    switch (est.state) {
      case MorphState::kUnknown:
        out.state(assumed_fly_ ? m::MORPH_STATE_FLY : m::MORPH_STATE_CRAWL);
        out.target(assumed_fly_ ? m::MORPH_TARGET_FLY : m::MORPH_TARGET_CRAWL);
        out.progress(1.0);
        break;
      case MorphState::kCrawl:
      case MorphState::kFly:
        out.state(est.state == MorphState::kFly ? m::MORPH_STATE_FLY : m::MORPH_STATE_CRAWL);
        out.target(est.target == MorphTarget::kFly ? m::MORPH_TARGET_FLY
                                                   : m::MORPH_TARGET_CRAWL);
        out.progress(1.0);
        break;
      case MorphState::kMorphing:
        out.state(m::MORPH_STATE_MORPHING);
        out.target(est.target == MorphTarget::kFly ? m::MORPH_TARGET_FLY
                                                   : m::MORPH_TARGET_CRAWL);
        out.progress(est.progress);
        break;
    }
    return out;
  }

  /// Publishes morph_state when it changed (or while morphing, or when forced); at least once.
  void publish_morph_state(bool force) {
    m::MorphState s = current_morph();
    const bool changed = !last_morph_ || last_morph_->state() != s.state() ||
                         last_morph_->target() != s.target() ||
                         s.state() == m::MORPH_STATE_MORPHING;
    if (!force && !changed) return;
    s.header().seq(morph_seq_++);
    last_morph_ = s;
    morph_pub_.publish(std::move(s));
  }

  // ------------------------------------------------------------------------- status

  void set_fault(std::string fault) { last_fault_ = std::move(fault); }

  void publish_bridge_status() {
    const CommandGateStats& g = gate_.stats();
    m::BridgeStatus out;
    out.header(make_header(node_.now_ns(), status_seq_++));
    out.forwarded_commands(g.accepted);
    out.rejected_non_finite(g.rejected[static_cast<int>(RejectReason::kNonFinite)]);
    out.rejected_out_of_range(g.rejected_total() -
                              g.rejected[static_cast<int>(RejectReason::kNonFinite)]);
    out.rejected_inactive_source(rejected_inactive_);
    out.watchdog_trips(watchdog_trips_);
    out.watchdog_active(watchdog_active_);
    out.hold_requested(gate_.hold_latched());
    out.last_fault(last_fault_);
    status_pub_.publish(std::move(out));
  }

  rt::Node& node_;
  rt::NamespacedTopics px4_topic_;  ///< PX4 topics with the px4_namespace prefix
  bool auto_arm_{false};
  uint8_t target_system_{1};
  uint8_t target_component_{1};
  uint8_t source_system_{1};
  uint8_t source_component_{1};
  CommandGate gate_;
  OffboardSequencer sequencer_;
  int64_t px4_status_timeout_ns_;
  CommandLimiter limiter_;
  AirborneDetector airborne_;
  bool forward_vio_;
  int64_t control_period_ns_;
  int64_t status_period_ns_;
  int64_t sim_status_timeout_ns_;
  std::string servo_backend_;
  bool assumed_fly_;
  double servo_travel_time_s_{1.5};

  std::unique_ptr<I2cBus> bus_;
  std::unique_ptr<Pca9685> pwm_;
  std::unique_ptr<MorphServo> servo_;

  rt::Publisher<m::Odometry> odometry_pub_;
  rt::Publisher<m::Imu> imu_pub_;
  rt::Publisher<m::AutopilotState> autopilot_pub_;
  rt::Publisher<px4m::VehicleRatesSetpoint> rates_pub_;
  rt::Publisher<px4m::OffboardControlMode> ocm_pub_;
  rt::Publisher<px4m::VehicleCommand> command_pub_;
  rt::Publisher<m::MorphState> morph_pub_;
  rt::Publisher<m::BridgeStatus> status_pub_;
  rt::Publisher<m::ServoCommand> servo_pub_;
  std::optional<bool> published_landed_;  ///< "landed" of the last autopilot_state
  int64_t last_servo_publish_ns_{0};
  rt::Publisher<px4m::VehicleOdometry> vio_pub_;
  rt::SubscriptionPtr<m::Odometry> vio_sub_;

  rt::SubscriptionPtr<px4m::VehicleOdometry> odometry_sub_;
  rt::SubscriptionPtr<px4m::VehicleStatus> px4_status_sub_;
  rt::SubscriptionPtr<px4m::SensorCombined> imu_sub_;
  rt::SubscriptionPtr<m::ActuatorCommand> ground_sub_;
  rt::SubscriptionPtr<m::ActuatorCommand> aerial_sub_;
  rt::SubscriptionPtr<m::ActiveTracker> active_sub_;
  rt::SubscriptionPtr<m::MorphCommand> morph_sub_;
  rt::SubscriptionPtr<m::SimStatus> sim_status_sub_;
  rt::TimerHandle control_timer_;
  rt::TimerHandle status_timer_;

  uint8_t active_tracker_{m::TRACKER_NONE};
  std::optional<px4m::VehicleStatus> px4_status_;
  std::optional<int64_t> last_px4_status_ns_;
  bool published_connected_{false};
  bool last_failsafe_{false};
  std::optional<uint8_t> sim_morph_state_;
  std::optional<int64_t> last_sim_status_ns_;
  std::optional<uint8_t> commanded_target_;
  std::optional<m::MorphState> last_morph_;

  double last_throttle_{0.0};  ///< last forwarded throttle (airborne detector input)
  /// A control step later than this after the previous one = our heartbeat had a gap.
  static constexpr int64_t kHeartbeatGapNs = 150'000'000;
  /// A preemption this soon after our own gap is blamed on the gap (status 2 Hz + latency).
  static constexpr int64_t kGapMemoryNs = 3'000'000'000;
  int64_t last_control_ns_{-1};
  int64_t last_gap_ns_{-1};
  bool watchdog_active_{true};
  bool had_fresh_command_{false};
  uint64_t watchdog_trips_{0};
  uint64_t rejected_inactive_{0};
  uint64_t rejected_morph_{0};
  uint64_t odometry_rejected_{0};
  uint64_t imu_rejected_{0};
  uint64_t vio_rejected_{0};
  std::string last_fault_;
  uint32_t odometry_seq_{0};
  uint32_t imu_seq_{0};
  uint32_t autopilot_seq_{0};
  uint32_t morph_seq_{0};
  uint32_t servo_seq_{0};
  uint32_t status_seq_{0};
};

}  // namespace hyfcq::actuator_bridge

HYFCQ_REGISTER_COMPONENT(hyfcq::actuator_bridge::ActuatorBridge, "actuator_bridge")
