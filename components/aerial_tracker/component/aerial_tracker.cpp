// aerial_tracker: DDS glue around hyfcq::aerial_control::AerialController (paper Sect. V-B,
// px4ctrl-style cascade with an online RLS thrust map).
//
// Inputs:  aerial_setpoint (AerialSetpoint), odometry (Odometry), imu (Imu),
//          active_tracker (ActiveTracker)
// Outputs: aerial_command (ActuatorCommand, source 2), component_status (ComponentStatus)
//
// Behaviour at the boundary (every tick of the fixed-rate timer):
//  - active tracker != 2 (aerial): nothing is published, thrust estimation is off, the tick is
//    counted (inactive_ticks). On becoming active the thrust estimate is reset to
//    hover_throttle_initial (px4ctrl resets on takeoff/hover) and, if thrust_estimation is on,
//    the RLS runs on every IMU sample while active;
//  - setpoint, odometry or IMU messages with a NaN/Inf field (odometry also: a non-unit
//    quaternion) are rejected on arrival and counted (rejected_non_finite); the last good message
//    is kept and ages out;
//  - odometry also passes hyfcq::OdometryGate (common/odometry_gate.hpp): out-of-order and
//    duplicate stamps (a delayed, reordered stream), stamps from the future, speeds above
//    odometry_gate_max_speed_mps and position jumps are rejected and counted per reason
//    (odometry_rejected_<reason>); only accepted samples reach the law;
//  - latency compensation (latency_compensation, default on): the accepted odometry is
//    predicted from its stamp to now with the commanded body rates and collective thrust
//    (aerial_control/latency_compensation.hpp), and the setpoint is extrapolated from its stamp
//    to now along its own derivatives, so a delayed stream is used as the state *now*;
//  - odometry missing or |now - stamp| > odometry_timeout_s → the library's safe command
//    (Status::kInvalidState: zero body rates, i.e. hold the current attitude, and the hover
//    throttle estimate), counted per tick (stale_odometry). Without a fresh attitude a
//    level-attitude command cannot be computed, so zero rates is the safest rate output;
//  - setpoint missing or |now - stamp| > setpoint_timeout_s, with fresh odometry → position
//    hold: hover (level, current yaw) at the position where the setpoint went stale, counted
//    per tick (stale_setpoint);
//  - setpoint.hold → hover at setpoint.position_m with setpoint.yaw_rad (no feed-forward);
//  - otherwise the law's command for the full setpoint.
// Stamps from the future by more than the limit are treated as stale too (inconsistent clocks).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hyfcq/aerial_control/aerial_controller.hpp"
#include "hyfcq/aerial_control/latency_compensation.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/common/odometry_gate_msg.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::aerial_tracker {

namespace rt = hyfcq::runtime;
namespace msg = hyfcq_msgs::msg;
namespace ac = hyfcq::aerial_control;

/// Declares a 3-vector parameter (per-axis gain) and checks its length.
Eigen::Vector3d declare_vector3(rt::Parameters& p, const std::string& name,
                                const Eigen::Vector3d& default_value, rt::Range range,
                                const std::string& unit, const std::string& description) {
  const std::vector<double> v =
      p.declare_doubles(name, {default_value.x(), default_value.y(), default_value.z()}, range,
                        unit, description);
  if (v.size() != 3) {
    throw rt::ParameterError("component '" + p.owner() + "': parameter '" + name +
                             "' must have 3 elements [x, y, z], got " + std::to_string(v.size()) +
                             " (" + p.source() + ")");
  }
  return {v[0], v[1], v[2]};
}

/// Reads the law's Config (including the RLS thrust estimator's) from the parameters.
ac::Config declare_config(rt::Parameters& p) {
  ac::Config c;
  c.gravity_mps2 = p.declare_double("gravity_mps2", c.gravity_mps2, {9.0, 10.0}, "m/s^2",
                                    "gravitational acceleration g");
  c.thrust.gravity_mps2 = c.gravity_mps2;
  c.position_gain_kp = declare_vector3(p, "position_gain_kp", c.position_gain_kp, {0.0, 50.0},
                                       "1/s", "K_p per world axis [x, y, z] (position -> velocity)");
  c.velocity_gain_kv = declare_vector3(p, "velocity_gain_kv", c.velocity_gain_kv, {0.0, 50.0},
                                       "1/s", "K_v per world axis [x, y, z] (velocity -> accel.)");
  c.max_position_error_m = p.declare_double("max_position_error_m", c.max_position_error_m,
                                            {1e-3, 100.0}, "m", "clamp on |e_p|");
  c.max_velocity_error_mps = p.declare_double("max_velocity_error_mps", c.max_velocity_error_mps,
                                              {1e-3, 100.0}, "m/s", "clamp on |e_v|");
  c.max_tilt_rad = p.declare_double("max_tilt_rad", c.max_tilt_rad, {0.01, 1.4}, "rad",
                                    "tilt limit of the desired thrust direction");
  c.min_collective_acc_mps2 =
      p.declare_double("min_collective_acc_mps2", c.min_collective_acc_mps2, {0.1, 30.0},
                       "m/s^2", "lower bound of the desired vertical and collective acceleration");
  c.attitude_gain_k_ang = p.declare_double("attitude_gain_k_ang", c.attitude_gain_k_ang,
                                           {0.0, 100.0}, "1/s", "K_ang of the attitude P law");
  c.max_feedback_rate_radps =
      p.declare_double("max_feedback_rate_radps", c.max_feedback_rate_radps, {0.01, 20.0},
                       "rad/s", "clamp on each axis of the attitude feedback rate");
  c.max_body_rate_radps = p.declare_double("max_body_rate_radps", c.max_body_rate_radps,
                                           {0.01, 20.0}, "rad/s",
                                           "clamp on each axis of the output body rate");
  c.throttle_min = p.declare_double("throttle_min", c.throttle_min, {0.0, 1.0}, "-",
                                    "lower bound of the output throttle");
  c.throttle_max = p.declare_double("throttle_max", c.throttle_max, {0.0, 1.0}, "-",
                                    "upper bound of the output throttle");
  c.thrust_delay_min_s = p.declare_double("thrust_delay_min_s", c.thrust_delay_min_s, {0.0, 0.99},
                                          "s", "IMU sample pairs with a throttle at least this old");
  c.thrust_delay_max_s = p.declare_double("thrust_delay_max_s", c.thrust_delay_max_s, {0.0, 0.99},
                                          "s", "... and at most this old");
  c.thrust.hover_throttle_initial =
      p.declare_double("hover_throttle_initial", c.thrust.hover_throttle_initial, {0.0, 1.0}, "-",
                       "initial guess of the hover throttle (RLS start, reset on activation)");
  c.thrust.hover_throttle_min = p.declare_double("hover_throttle_min", c.thrust.hover_throttle_min,
                                                 {0.0, 1.0}, "-", "lower bound of g / k");
  c.thrust.hover_throttle_max = p.declare_double("hover_throttle_max", c.thrust.hover_throttle_max,
                                                 {0.0, 1.0}, "-", "upper bound of g / k");
  c.thrust.forgetting_factor =
      p.declare_double("rls_forgetting_factor", c.thrust.forgetting_factor, {0.5, 1.0}, "-",
                       "RLS forgetting factor rho^2 (px4ctrl: 0.998)");
  c.thrust.initial_covariance =
      p.declare_double("rls_initial_covariance", c.thrust.initial_covariance, {1e-6, 1e9}, "-",
                       "RLS covariance P at (re)start");
  c.thrust.max_covariance = p.declare_double("rls_max_covariance", c.thrust.max_covariance,
                                             {1e-6, 1e9}, "-", "cap on the RLS covariance");
  c.thrust.min_throttle_for_update =
      p.declare_double("rls_min_throttle_for_update", c.thrust.min_throttle_for_update,
                       {0.0, 1.0}, "-", "throttles below carry no information for the RLS");
  return c;
}

/// The aerial tracker component (see the file comment).
class AerialTracker final : public rt::Component {
 public:
  explicit AerialTracker(rt::Node& node)
      : node_(node),
        rate_hz_(node.params().declare_double("rate_hz", 100.0, {1.0, 1000.0}, "Hz",
                                              "control loop rate")),
        status_period_s_(node.params().declare_double("status_period_s", 0.5, {0.01, 60.0}, "s",
                                                      "component_status publish period")),
        setpoint_timeout_ns_(rt::seconds_to_ns(node.params().declare_double(
            "setpoint_timeout_s", 0.2, {0.001, 10.0}, "s",
            "setpoint older than this (stamp vs now) -> hold position"))),
        odometry_timeout_ns_(rt::seconds_to_ns(node.params().declare_double(
            "odometry_timeout_s", 0.1, {0.001, 10.0}, "s",
            "odometry older than this (stamp vs now) -> zero rates, hover throttle"))),
        thrust_estimation_(node.params().declare_bool(
            "thrust_estimation", true,
            "run the RLS thrust-map estimator on IMU data while this tracker is active")),
        controller_(make_controller(node.params())),
        latency_compensation_(node.params().declare_bool(
            "latency_compensation", true,
            "predict the odometry from its stamp to now (commanded rates and thrust) and sample "
            "the setpoint at now")),
        gate_(declare_odometry_gate(node.params(), static_cast<double>(odometry_timeout_ns_) / 1e9)),
        predictor_(make_predictor(controller_.config())),
        command_pub_(node.create_publisher(rt::topics::kAerialCommand)),
        status_pub_(node.create_publisher(rt::topics::kComponentStatus)),
        setpoint_sub_(node.create_subscription(
            rt::topics::kAerialSetpoint,
            [this](const msg::AerialSetpoint& m) { on_setpoint(m); })),
        odometry_sub_(node.create_subscription(
            rt::topics::kOdometry, [this](const msg::Odometry& m) { on_odometry(m); })),
        imu_sub_(node.create_subscription(rt::topics::kImu,
                                          [this](const msg::Imu& m) { on_imu(m); })),
        active_sub_(node.create_subscription(
            rt::topics::kActiveTracker, [this](const msg::ActiveTracker& m) { on_active(m); })) {
    control_timer_ = node.create_timer(rt::seconds_to_ns(1.0 / rate_hz_), [this] { tick(); });
    status_timer_ = node.create_timer(rt::seconds_to_ns(status_period_s_), [this] { report(); });
    node.logger().info("aerial tracker at {} Hz, hover throttle guess {}, thrust estimation {}",
                       rate_hz_, controller_.config().thrust.hover_throttle_initial,
                       thrust_estimation_ ? "on" : "off");
  }

 private:
  /// Why the last tick produced what it did (for the status message).
  enum class Output { kNone, kTracking, kHold, kStaleSetpoint, kStaleOdometry };


  static ac::StatePredictor make_predictor(const ac::Config& c) {
    ac::PredictorConfig pc;
    pc.gravity_mps2 = c.gravity_mps2;
    return ac::StatePredictor(pc);
  }

  static ac::AerialController make_controller(rt::Parameters& params) {
    const ac::Config config = declare_config(params);
    const std::string problem = config.validate();
    if (!problem.empty()) {
      throw rt::ParameterError("component '" + params.owner() +
                               "': inconsistent control parameters: " + problem + " (" +
                               params.source() + ")");
    }
    return ac::AerialController(config);
  }

  void on_setpoint(const msg::AerialSetpoint& m) {
    if (!is_finite(m.position_m()) || !is_finite(m.velocity_mps()) ||
        !is_finite(m.acceleration_mps2()) || !is_finite(m.jerk_mps3()) ||
        !std::isfinite(m.yaw_rad()) || !std::isfinite(m.yaw_rate_radps())) {
      reject("aerial setpoint has a non-finite field");
      return;
    }
    setpoint_ = m;
    stale_hold_.reset();  // a fresh setpoint ends a stale-setpoint position hold
  }

  void on_odometry(const msg::Odometry& m) {
    const OdometryVerdict v = gate_.check(to_sample(m), node_.now_ns());
    if (is_accepted(v)) {
      if (v == OdometryVerdict::kAcceptedReanchored) {
        node_.logger().warn("odometry gate re-anchored on a relocated estimate");
      }
      odometry_ = m;
      return;
    }
    if (v == OdometryVerdict::kNonFinite || v == OdometryVerdict::kBadQuaternion) {
      reject(v == OdometryVerdict::kNonFinite ? "odometry has a non-finite field"
                                              : "odometry has a non-unit orientation quaternion");
      return;
    }
    const uint64_t n = gate_.rejected() - gate_.count(OdometryVerdict::kNonFinite) -
                       gate_.count(OdometryVerdict::kBadQuaternion);
    if (n == 1 || n % 100 == 0) {
      node_.logger().warn("odometry rejected: {} ({} implausible so far)", gate_.last_reason(), n);
    }
  }

  void on_imu(const msg::Imu& m) {
    if (!is_finite(m.linear_acceleration_mps2()) || !is_finite(m.angular_velocity_radps())) {
      reject("IMU sample has a non-finite field");
      return;
    }
    if (active_) controller_.add_imu_sample(to_eigen(m.linear_acceleration_mps2()), m.header().stamp_ns());
  }

  void on_active(const msg::ActiveTracker& m) {
    const bool active = m.tracker() == msg::TRACKER_AERIAL;
    if (active && !active_) {
      controller_.reset_thrust_estimate();
      predictor_.clear();
      stale_hold_.reset();
      node_.logger().info("aerial tracker active; thrust estimate reset to hover throttle {}",
                          controller_.thrust_estimator().hover_throttle());
    } else if (!active && active_) {
      node_.logger().info("aerial tracker inactive; hover throttle estimate was {}",
                          controller_.thrust_estimator().hover_throttle());
    }
    active_ = active;
    controller_.set_thrust_estimation_enabled(active_ && thrust_estimation_);
  }

  void reject(const char* what) {
    ++rejected_non_finite_;
    if (rejected_non_finite_ == 1 || rejected_non_finite_ % 100 == 0) {
      node_.logger().warn("{}: rejected ({} so far)", what, rejected_non_finite_);
    }
  }

  /// True if `stamp_ns` is within `limit_ns` of now (either direction).
  bool fresh(int64_t stamp_ns, int64_t limit_ns) const {
    return rt::is_fresh(stamp_ns, node_.now_ns(), limit_ns);
  }

  /// The library's safe output without a usable state: zero rates, hover throttle estimate.
  ac::Command safe_command() const {
    ac::Command cmd;
    cmd.status = ac::Status::kInvalidState;
    cmd.thrust_to_acc_mps2 = controller_.thrust_estimator().thrust_to_acc_mps2();
    cmd.throttle = std::clamp(controller_.thrust_estimator().hover_throttle(),
                              controller_.config().throttle_min, controller_.config().throttle_max);
    return cmd;
  }

  void tick() {
    if (!active_) {
      ++inactive_ticks_;
      set_output(Output::kNone);
      return;
    }
    const int64_t now_ns = node_.now_ns();
    ac::Command law;
    if (!odometry_ || !fresh(odometry_->header().stamp_ns(), odometry_timeout_ns_)) {
      ++stale_odometry_;
      set_output(Output::kStaleOdometry);
      law = safe_command();
    } else {
      ac::State state;
      state.position_m = to_eigen(odometry_->position_m());
      state.velocity_mps = to_eigen(odometry_->velocity_mps());
      state.orientation = to_eigen(odometry_->orientation()).normalized();
      if (latency_compensation_) {
        state = predictor_.predict(state, to_eigen(odometry_->angular_velocity_radps()),
                                   odometry_->header().stamp_ns(), now_ns);
      }
      ac::Setpoint sp;
      if (!setpoint_ || !fresh(setpoint_->header().stamp_ns(), setpoint_timeout_ns_)) {
        ++stale_setpoint_;
        set_output(Output::kStaleSetpoint);
        if (!stale_hold_) {
          ac::Setpoint hold;
          hold.position_m = state.position_m;
          hold.yaw_rad = ac::yaw_of(state.orientation);
          stale_hold_ = hold;
        }
        sp = *stale_hold_;
      } else if (setpoint_->hold()) {
        ++hold_ticks_;
        set_output(Output::kHold);
        sp.position_m = to_eigen(setpoint_->position_m());
        sp.yaw_rad = setpoint_->yaw_rad();
      } else {
        set_output(Output::kTracking);
        sp.position_m = to_eigen(setpoint_->position_m());
        sp.velocity_mps = to_eigen(setpoint_->velocity_mps());
        sp.acceleration_mps2 = to_eigen(setpoint_->acceleration_mps2());
        sp.jerk_mps3 = to_eigen(setpoint_->jerk_mps3());
        sp.yaw_rad = setpoint_->yaw_rad();
        sp.yaw_rate_radps = setpoint_->yaw_rate_radps();
        if (latency_compensation_) {
          sp = ac::extrapolate_setpoint(sp, setpoint_->header().stamp_ns(), now_ns,
                                        static_cast<double>(setpoint_timeout_ns_) / 1e9);
        }
      }
      law = controller_.compute(sp, state, now_ns);
      if (law.status != ac::Status::kOk) law = safe_command();  // defensive: inputs were checked
    }
    predictor_.record_command(now_ns, law.body_rates_radps,
                              law.throttle * controller_.thrust_estimator().thrust_to_acc_mps2());
    msg::ActuatorCommand command;
    command.header().stamp_ns(now_ns);
    command.header().seq(static_cast<uint32_t>(command_pub_.published()));
    command.header().frame_id("body");
    command.source(msg::TRACKER_AERIAL);
    command.throttle(law.throttle);
    command.body_rates_radps(to_msg(law.body_rates_radps));
    command_pub_.publish(std::move(command));
  }

  /// Records the output kind and logs transitions into and out of safe outputs.
  void set_output(Output output) {
    if (output == output_) return;
    switch (output) {
      case Output::kStaleSetpoint:
        node_.logger().warn("aerial setpoint missing or stale (limit {} ms): holding position",
                            setpoint_timeout_ns_ / rt::kNsPerMs);
        break;
      case Output::kStaleOdometry:
        node_.logger().warn(
            "odometry missing or stale (limit {} ms): zero rates, hover throttle {:.3f}",
            odometry_timeout_ns_ / rt::kNsPerMs, controller_.thrust_estimator().hover_throttle());
        break;
      case Output::kTracking:
        node_.logger().info("tracking");
        break;
      case Output::kHold:
        node_.logger().info("setpoint says hold: hovering at the setpoint position");
        break;
      case Output::kNone:
        break;
    }
    output_ = output;
  }

  void report() {
    msg::ComponentStatus status;
    status.header().stamp_ns(node_.now_ns());
    status.header().seq(static_cast<uint32_t>(status_pub_.published()));
    status.component_name(node_.name());
    const std::string hover =
        " (hover throttle " + std::to_string(controller_.thrust_estimator().hover_throttle()) + ")";
    switch (output_) {
      case Output::kNone:
        status.level(msg::COMPONENT_LEVEL_OK);
        status.message("inactive");
        break;
      case Output::kTracking:
        status.level(msg::COMPONENT_LEVEL_OK);
        status.message("tracking" + hover);
        break;
      case Output::kHold:
        status.level(msg::COMPONENT_LEVEL_OK);
        status.message("hold: hovering at setpoint" + hover);
        break;
      case Output::kStaleSetpoint:
        status.level(msg::COMPONENT_LEVEL_WARN);
        status.message("stale or no setpoint: holding position" + hover);
        break;
      case Output::kStaleOdometry:
        status.level(msg::COMPONENT_LEVEL_ERROR);
        status.message("stale or no odometry: zero rates, hover throttle" + hover);
        break;
    }
    std::vector<std::string> names{"commands_published", "rejected_non_finite", "stale_setpoint",
                                   "stale_odometry", "inactive_ticks", "hold_ticks", "rls_updates"};
    std::vector<uint64_t> values{command_pub_.published(), rejected_non_finite_, stale_setpoint_,
                                 stale_odometry_, inactive_ticks_, hold_ticks_,
                                 static_cast<uint64_t>(controller_.thrust_estimator().update_count())};
    append_gate_counters(gate_, names, values);
    status.counter_names(names);
    status.counter_values(values);
    status_pub_.publish(std::move(status));
  }

  rt::Node& node_;
  double rate_hz_;
  double status_period_s_;
  int64_t setpoint_timeout_ns_;
  int64_t odometry_timeout_ns_;
  bool thrust_estimation_;
  ac::AerialController controller_;
  bool latency_compensation_;
  OdometryGate gate_;
  ac::StatePredictor predictor_;

  std::optional<msg::AerialSetpoint> setpoint_;  ///< last finite setpoint
  std::optional<msg::Odometry> odometry_;        ///< last finite odometry
  std::optional<ac::Setpoint> stale_hold_;       ///< position hold latched when the setpoint aged out
  bool active_{false};
  Output output_{Output::kNone};

  uint64_t rejected_non_finite_{0};
  uint64_t stale_setpoint_{0};  ///< ticks with a missing/stale setpoint (and fresh odometry)
  uint64_t stale_odometry_{0};  ///< ticks with missing/stale odometry
  uint64_t inactive_ticks_{0};
  uint64_t hold_ticks_{0};

  rt::Publisher<msg::ActuatorCommand> command_pub_;
  rt::Publisher<msg::ComponentStatus> status_pub_;
  rt::SubscriptionPtr<msg::AerialSetpoint> setpoint_sub_;
  rt::SubscriptionPtr<msg::Odometry> odometry_sub_;
  rt::SubscriptionPtr<msg::Imu> imu_sub_;
  rt::SubscriptionPtr<msg::ActiveTracker> active_sub_;
  rt::TimerHandle control_timer_;
  rt::TimerHandle status_timer_;
};

}  // namespace hyfcq::aerial_tracker

HYFCQ_REGISTER_COMPONENT(hyfcq::aerial_tracker::AerialTracker, "aerial_tracker")
