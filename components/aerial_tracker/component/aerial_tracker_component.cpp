// aerial_tracker: DDS glue around hyfcq::aerial_tracker::AerialController (paper Sect. V-B,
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
// The shell (loop and timeout parameters, odometry gate, counted rejections, freshness, the
// active-tracker check, command and status publication) is hyfcq::TrackerShell
// (common/tracker_shell.hpp), shared with the ground tracker.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hyfcq/aerial_tracker/aerial_controller.hpp"
#include "hyfcq/aerial_tracker/latency_compensation.hpp"
#include "hyfcq/common/component_params.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/common/tracker_shell.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::aerial_tracker {

namespace rt = hyfcq::runtime;
namespace msg = hyfcq_msgs::msg;
namespace ac = hyfcq::aerial_tracker;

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
        shell_(node, {msg::TRACKER_AERIAL, &rt::topics::kAerialCommand, "hold position",
                      "zero rates, hover throttle"}),
        thrust_estimation_(node.params().declare_bool(
            "thrust_estimation", true,
            "run the RLS thrust-map estimator on IMU data while this tracker is active")),
        controller_(make_controller(node.params())),
        latency_compensation_(node.params().declare_bool(
            "latency_compensation", true,
            "predict the odometry from its stamp to now (commanded rates and thrust) and sample "
            "the setpoint at now")),
        predictor_(make_predictor(controller_.config())) {
    shell_.declare_odometry_gate();
    setpoint_sub_ = node.create_subscription(
        rt::topics::kAerialSetpoint, [this](const msg::AerialSetpoint& m) { on_setpoint(m); });
    odometry_sub_ = node.create_subscription(
        rt::topics::kOdometry, [this](const msg::Odometry& m) { shell_.on_odometry(m); });
    imu_sub_ = node.create_subscription(rt::topics::kImu, [this](const msg::Imu& m) { on_imu(m); });
    active_sub_ = node.create_subscription(
        rt::topics::kActiveTracker, [this](const msg::ActiveTracker& m) { on_active(m); });
    shell_.start({[this] { tick(); }, [this] { return status(); }, [this] { return counters(); }});
    node.logger().info("aerial tracker at {} Hz, hover throttle guess {}, thrust estimation {}",
                       shell_.rate_hz(), controller_.config().thrust.hover_throttle_initial,
                       thrust_estimation_ ? "on" : "off");
  }

 private:
  static ac::StatePredictor make_predictor(const ac::Config& c) {
    ac::PredictorConfig pc;
    pc.gravity_mps2 = c.gravity_mps2;
    return ac::StatePredictor(pc);
  }

  static ac::AerialController make_controller(rt::Parameters& params) {
    const ac::Config config = declare_config(params);
    const std::string problem = config.validate();
    if (!problem.empty()) {
      throw parameter_error(params, "inconsistent control parameters: " + problem);
    }
    return ac::AerialController(config);
  }

  void on_setpoint(const msg::AerialSetpoint& m) {
    if (!is_finite(m.position_m()) || !is_finite(m.velocity_mps()) ||
        !is_finite(m.acceleration_mps2()) || !is_finite(m.jerk_mps3()) ||
        !std::isfinite(m.yaw_rad()) || !std::isfinite(m.yaw_rate_radps())) {
      shell_.reject("aerial setpoint has a non-finite field");
      return;
    }
    setpoint_ = m;
    stale_hold_.reset();  // a fresh setpoint ends a stale-setpoint position hold
  }

  void on_imu(const msg::Imu& m) {
    if (!is_finite(m.linear_acceleration_mps2()) || !is_finite(m.angular_velocity_radps())) {
      shell_.reject("IMU sample has a non-finite field");
      return;
    }
    if (shell_.active()) {
      controller_.add_imu_sample(to_eigen(m.linear_acceleration_mps2()), m.header().stamp_ns());
    }
  }

  void on_active(const msg::ActiveTracker& m) {
    switch (shell_.on_active(m)) {
      case TrackerShell::Activation::kActivated:
        controller_.reset_thrust_estimate();
        predictor_.clear();
        stale_hold_.reset();
        node_.logger().info("aerial tracker active; thrust estimate reset to hover throttle {}",
                            controller_.thrust_estimator().hover_throttle());
        break;
      case TrackerShell::Activation::kDeactivated:
        node_.logger().info("aerial tracker inactive; hover throttle estimate was {}",
                            controller_.thrust_estimator().hover_throttle());
        break;
      case TrackerShell::Activation::kUnchanged:
        break;
    }
    controller_.set_thrust_estimation_enabled(shell_.active() && thrust_estimation_);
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
    if (!shell_.active()) {
      set_output(TrackerOutput::kNone);
      return;
    }
    const int64_t now_ns = node_.now_ns();
    ac::Command law;
    const std::optional<msg::Odometry>& odometry = shell_.odometry();
    if (!shell_.odometry_fresh()) {
      set_output(TrackerOutput::kStaleOdometry);
      law = safe_command();
    } else {
      ac::State state;
      state.position_m = to_eigen(odometry->position_m());
      state.velocity_mps = to_eigen(odometry->velocity_mps());
      state.orientation = to_eigen(odometry->orientation()).normalized();
      if (latency_compensation_) {
        state = predictor_.predict(state, to_eigen(odometry->angular_velocity_radps()),
                                   odometry->header().stamp_ns(), now_ns);
      }
      ac::Setpoint sp;
      if (!shell_.setpoint_fresh(setpoint_)) {
        set_output(TrackerOutput::kStaleSetpoint);
        if (!stale_hold_) {
          ac::Setpoint hold;
          hold.position_m = state.position_m;
          hold.yaw_rad = ac::yaw_of(state.orientation);
          stale_hold_ = hold;
        }
        sp = *stale_hold_;
      } else if (setpoint_->hold()) {
        set_output(TrackerOutput::kHold);
        sp.position_m = to_eigen(setpoint_->position_m());
        sp.yaw_rad = setpoint_->yaw_rad();
      } else {
        set_output(TrackerOutput::kTracking);
        sp.position_m = to_eigen(setpoint_->position_m());
        sp.velocity_mps = to_eigen(setpoint_->velocity_mps());
        sp.acceleration_mps2 = to_eigen(setpoint_->acceleration_mps2());
        sp.jerk_mps3 = to_eigen(setpoint_->jerk_mps3());
        sp.yaw_rad = setpoint_->yaw_rad();
        sp.yaw_rate_radps = setpoint_->yaw_rate_radps();
        if (latency_compensation_) {
          sp = ac::extrapolate_setpoint(sp, setpoint_->header().stamp_ns(), now_ns,
                                        static_cast<double>(shell_.setpoint_timeout_ns()) / 1e9);
        }
      }
      law = controller_.compute(sp, state, now_ns);
      if (law.status != ac::Status::kOk) law = safe_command();  // defensive: inputs were checked
    }
    predictor_.record_command(now_ns, law.body_rates_radps,
                              law.throttle * controller_.thrust_estimator().thrust_to_acc_mps2());
    shell_.publish_command(now_ns, law.throttle, law.body_rates_radps);
  }

  /// Records the output kind and logs transitions into and out of safe outputs.
  void set_output(TrackerOutput output) {
    if (!shell_.record(output)) return;
    switch (output) {
      case TrackerOutput::kStaleSetpoint:
        node_.logger().warn("aerial setpoint missing or stale (limit {} ms): holding position",
                            shell_.setpoint_timeout_ns() / rt::kNsPerMs);
        break;
      case TrackerOutput::kStaleOdometry:
        node_.logger().warn(
            "odometry missing or stale (limit {} ms): zero rates, hover throttle {:.3f}",
            shell_.odometry_timeout_ns() / rt::kNsPerMs,
            controller_.thrust_estimator().hover_throttle());
        break;
      case TrackerOutput::kTracking:
        node_.logger().info("tracking");
        break;
      case TrackerOutput::kHold:
        node_.logger().info("setpoint says hold: hovering at the setpoint position");
        break;
      case TrackerOutput::kNone:
        break;
    }
  }

  /// The status line while active.
  TrackerShell::Status status() const {
    const std::string hover =
        " (hover throttle " + std::to_string(controller_.thrust_estimator().hover_throttle()) + ")";
    switch (shell_.output()) {
      case TrackerOutput::kTracking:
        return {msg::COMPONENT_LEVEL_OK, "tracking" + hover};
      case TrackerOutput::kHold:
        return {msg::COMPONENT_LEVEL_OK, "hold: hovering at setpoint" + hover};
      case TrackerOutput::kStaleSetpoint:
        return {msg::COMPONENT_LEVEL_WARN, "stale or no setpoint: holding position" + hover};
      case TrackerOutput::kStaleOdometry:
        return {msg::COMPONENT_LEVEL_ERROR, "stale or no odometry: zero rates, hover throttle" + hover};
      case TrackerOutput::kNone:
        break;
    }
    return {msg::COMPONENT_LEVEL_OK, "inactive"};
  }

  /// The thrust estimator's counter (after the shell's).
  TrackerShell::Counters counters() const {
    return {{"rls_updates", static_cast<uint64_t>(controller_.thrust_estimator().update_count())}};
  }

  rt::Node& node_;
  TrackerShell shell_;
  bool thrust_estimation_;
  ac::AerialController controller_;
  bool latency_compensation_;
  ac::StatePredictor predictor_;

  std::optional<msg::AerialSetpoint> setpoint_;  ///< last finite setpoint
  std::optional<ac::Setpoint> stale_hold_;       ///< position hold latched when the setpoint aged out

  rt::SubscriptionPtr<msg::AerialSetpoint> setpoint_sub_;
  rt::SubscriptionPtr<msg::Odometry> odometry_sub_;
  rt::SubscriptionPtr<msg::Imu> imu_sub_;
  rt::SubscriptionPtr<msg::ActiveTracker> active_sub_;
};

}  // namespace hyfcq::aerial_tracker

HYFCQ_REGISTER_COMPONENT(hyfcq::aerial_tracker::AerialTracker, "aerial_tracker")
