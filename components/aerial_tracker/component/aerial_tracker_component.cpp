// aerial_tracker: DDS glue around hyfcq::aerial_tracker::AerialController (paper Sect. V-B,
// px4ctrl-style cascade with an online RLS thrust map).
//
// Inputs:  aerial_setpoint (AerialSetpoint), odometry (Odometry), imu (Imu),
//          active_tracker (ActiveTracker)
// Outputs: aerial_command (ActuatorCommand, source 2), component_status (ComponentStatus)
//
// Behaviour at the boundary (every tick of the fixed-rate timer):
//  - active tracker != 2 (aerial): nothing is published, thrust estimation is off, the tick is
//    counted (inactive_ticks). On becoming active the thrust estimate is kept from the last
//    activation (hover_throttle_initial at process start; the lift-off spool restarts it from
//    the throttle measured at each take-off). px4ctrl resets it on every take-off/hover; here
//    a re-activation in the air (a restarted mode manager, issue 14 seed 4242 r038) used to
//    drop a learned 0.45 back to the guess 0.30 and the vehicle sank 0.6 m into the wall. If
//    thrust_estimation is on, the RLS runs on every IMU sample while active;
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
//  - setpoint.liftoff_spool (the mode manager: on the ground at the start of a take-off) →
//    the lift-off spool (aerial_tracker/liftoff_spool.hpp, parameter liftoff_spool, default
//    on): level attitude, throttle rising at spool_rate_per_s from spool_start_fraction of the
//    hover guess until the (unpredicted) odometry climbs; the thrust map then restarts from the
//    throttle measured at lift-off and the law takes over. The flag only starts a spool: the
//    tracker's own detection ends it (a rising throttle in the air climbs and is detected, so
//    this is safe even if the flag was wrong). No lift-off by spool_max_throttle → zero
//    throttle (idle on the ground), counted (liftoff_spool_failures) and an ERROR status. A
//    setpoint going stale mid-spool ends the spool without a lift-off (stale-setpoint hold);
//    a spool never starts again before the flag has dropped, so it cannot restart in the air;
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
#include "hyfcq/aerial_tracker/liftoff_spool.hpp"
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
  p.bind("gravity_mps2", c.gravity_mps2, {9.0, 10.0}, "m/s^2", "gravitational acceleration g");
  c.thrust.gravity_mps2 = c.gravity_mps2;
  c.position_gain_kp = declare_vector3(p, "position_gain_kp", c.position_gain_kp, {0.0, 50.0},
                                       "1/s", "K_p per world axis [x, y, z] (position -> velocity)");
  c.velocity_gain_kv = declare_vector3(p, "velocity_gain_kv", c.velocity_gain_kv, {0.0, 50.0},
                                       "1/s", "K_v per world axis [x, y, z] (velocity -> accel.)");
  p.bind("max_position_error_m", c.max_position_error_m, {1e-3, 100.0}, "m", "clamp on |e_p|");
  p.bind("max_velocity_error_mps", c.max_velocity_error_mps, {1e-3, 100.0}, "m/s",
         "clamp on |e_v|");
  p.bind("max_tilt_rad", c.max_tilt_rad, {0.01, 1.4}, "rad",
         "tilt limit of the desired thrust direction");
  p.bind("min_collective_acc_mps2", c.min_collective_acc_mps2, {0.1, 30.0}, "m/s^2",
         "lower bound of the desired vertical and collective acceleration");
  p.bind("attitude_gain_k_ang", c.attitude_gain_k_ang, {0.0, 100.0}, "1/s",
         "K_ang of the attitude P law");
  p.bind("max_feedback_rate_radps", c.max_feedback_rate_radps, {0.01, 20.0}, "rad/s",
         "clamp on each axis of the attitude feedback rate");
  p.bind("max_body_rate_radps", c.max_body_rate_radps, {0.01, 20.0}, "rad/s",
         "clamp on each axis of the output body rate");
  p.bind("throttle_min", c.throttle_min, {0.0, 1.0}, "-", "lower bound of the output throttle");
  p.bind("throttle_max", c.throttle_max, {0.0, 1.0}, "-", "upper bound of the output throttle");
  p.bind("thrust_delay_min_s", c.thrust_delay_min_s, {0.0, 0.99}, "s",
         "IMU sample pairs with a throttle at least this old");
  p.bind("thrust_delay_max_s", c.thrust_delay_max_s, {0.0, 0.99}, "s", "... and at most this old");
  p.bind("hover_throttle_initial", c.thrust.hover_throttle_initial, {0.0, 1.0}, "-",
         "initial guess of the hover throttle (RLS start at process start)");
  p.bind("hover_throttle_min", c.thrust.hover_throttle_min, {0.0, 1.0}, "-",
         "lower bound of g / k");
  p.bind("hover_throttle_max", c.thrust.hover_throttle_max, {0.0, 1.0}, "-",
         "upper bound of g / k");
  p.bind("rls_forgetting_factor", c.thrust.forgetting_factor, {0.5, 1.0}, "-",
         "RLS forgetting factor rho^2 (px4ctrl: 0.998)");
  p.bind("rls_initial_covariance", c.thrust.initial_covariance, {1e-6, 1e9}, "-",
         "RLS covariance P at (re)start");
  p.bind("rls_max_covariance", c.thrust.max_covariance, {1e-6, 1e9}, "-",
         "cap on the RLS covariance");
  p.bind("rls_min_throttle_for_update", c.thrust.min_throttle_for_update, {0.0, 1.0}, "-",
         "throttles below carry no information for the RLS");
  return c;
}

/// Reads the lift-off spool's config from the parameters.
ac::LiftoffSpoolConfig declare_spool_config(rt::Parameters& p, double gravity_mps2) {
  ac::LiftoffSpoolConfig c;
  c.gravity_mps2 = gravity_mps2;
  p.bind("spool_start_fraction", c.start_fraction, {0.05, 1.0}, "-",
         "the lift-off spool starts at this fraction of the guess");
  p.bind("spool_rate_per_s", c.rate_per_s, {0.01, 2.0}, "1/s",
         "throttle rise of the lift-off spool");
  p.bind("spool_max_throttle", c.max_throttle, {0.05, 1.0}, "-",
         "no lift-off by this throttle: the spool fails (zero throttle)");
  p.bind("spool_detect_speed_mps", c.climb.speed_threshold_mps, {0.005, 1.0}, "m/s",
         "lift-off when the filtered vertical speed reaches this");
  p.bind("spool_detect_samples", c.climb.samples, {1, 100}, "-",
         "... on this many odometry samples in a row");
  p.bind("spool_speed_filter_tau_s", c.climb.filter_tau_s, {0.0, 1.0}, "s",
         "vertical-speed filter time constant");
  p.bind("spool_latency_s", c.latency_s, {0.0, 1.0}, "s",
         "odometry latency + filter lag taken off the lift-off throttle");
  const std::string problem = c.validate();
  if (!problem.empty()) throw parameter_error(p, "inconsistent lift-off spool parameters: " + problem);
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
        predictor_(make_predictor(controller_.config())),
        liftoff_spool_enabled_(node.params().declare_bool(
            "liftoff_spool", true,
            "on a take-off from the ground (setpoint.liftoff_spool) raise the throttle until "
            "lift-off and measure the hover throttle there")),
        spool_(declare_spool_config(node.params(), controller_.config().gravity_mps2)) {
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
        predictor_.clear();
        stale_hold_.reset();
        spool_.reset();
        node_.logger().info("aerial tracker active; hover throttle estimate {} (kept)",
                            controller_.thrust_estimator().hover_throttle());
        break;
      case TrackerShell::Activation::kDeactivated:
        node_.logger().info("aerial tracker inactive; hover throttle estimate was {}",
                            controller_.thrust_estimator().hover_throttle());
        break;
      case TrackerShell::Activation::kUnchanged:
        break;
    }
    update_thrust_estimation();
  }

  /// The RLS runs while active, never during a spool (on the ground the IMU reads +g whatever
  /// the throttle).
  void update_thrust_estimation() {
    controller_.set_thrust_estimation_enabled(shell_.active() && thrust_estimation_ &&
                                              spool_.phase() != ac::SpoolPhase::kSpooling);
  }

  /// Follows the mode manager's liftoff_spool flag (see the file comment). Returns true while
  /// the spool owns the throttle (spooling or failed).
  bool update_spool(const msg::Odometry& odometry, int64_t now_ns) {
    ac::SpoolRequest request;
    request.setpoint_fresh = shell_.setpoint_fresh(setpoint_);
    request.requested = liftoff_spool_enabled_ && request.setpoint_fresh && setpoint_->liftoff_spool();
    request.hover_guess = controller_.config().thrust.hover_throttle_initial;
    request.vz_mps = odometry.velocity_mps().z();
    request.odometry_stamp_ns = odometry.header().stamp_ns();
    request.now_ns = now_ns;
    switch (spool_.follow(request)) {
      case ac::SpoolEvent::kStarted:
        ++spools_;
        node_.logger().info("lift-off spool from throttle {:.3f} at {:.3f}/s (z {:.2f} m)",
                            spool_.throttle(), spool_.config().rate_per_s, odometry.position_m().z());
        break;
      case ac::SpoolEvent::kEndedStale:
        node_.logger().warn("setpoint stale during the lift-off spool: spool ended");
        break;
      case ac::SpoolEvent::kLifted:
        lifted_off();
        break;
      case ac::SpoolEvent::kFailed:
        ++spool_failures_;
        node_.logger().error(
            "no lift-off by throttle {:.2f}: zero throttle (stuck, tethered or overweight?)",
            spool_.config().max_throttle);
        break;
      case ac::SpoolEvent::kNone:
        break;
    }
    update_thrust_estimation();
    return spool_.owns_throttle();
  }

  void lifted_off() {
    controller_.reset_thrust_estimate(spool_.measured_hover_throttle());
    predictor_.clear();
    node_.logger().info("lift-off at throttle {:.3f}: hover throttle measured {:.3f} (guess {:.3f})",
                        spool_.liftoff_throttle(), controller_.thrust_estimator().hover_throttle(),
                        controller_.config().thrust.hover_throttle_initial);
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

  /// The controller's state from an odometry sample (orientation normalised).
  static ac::State state_of(const msg::Odometry& odometry) {
    ac::State state;
    state.position_m = to_eigen(odometry.position_m());
    state.velocity_mps = to_eigen(odometry.velocity_mps());
    state.orientation = to_eigen(odometry.orientation()).normalized();
    return state;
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
    } else if (update_spool(*odometry, now_ns)) {
      // Level at the current position, the spool's throttle (zero once failed).
      set_output(TrackerOutput::kTracking);
      const ac::State state = state_of(*odometry);
      ac::Setpoint level;
      level.position_m = state.position_m;
      level.yaw_rad = setpoint_->yaw_rad();
      law = controller_.compute(level, state, now_ns);
      if (law.status != ac::Status::kOk) law = safe_command();
      law.throttle = spool_.phase() == ac::SpoolPhase::kFailed ? 0.0 : spool_.throttle();
      if (spool_.phase() == ac::SpoolPhase::kFailed) law.body_rates_radps.setZero();
    } else {
      ac::State state = state_of(*odometry);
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
    if (spool_.phase() == ac::SpoolPhase::kFailed) {
      return {msg::COMPONENT_LEVEL_ERROR,
              "lift-off spool failed: no lift-off by throttle " +
                  std::to_string(spool_.config().max_throttle) + ", zero throttle"};
    }
    if (spool_.phase() == ac::SpoolPhase::kSpooling) {
      return {msg::COMPONENT_LEVEL_OK, "lift-off spool: throttle " + std::to_string(spool_.throttle())};
    }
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
    return {{"rls_updates", static_cast<uint64_t>(controller_.thrust_estimator().update_count())},
            {"liftoff_spools", spools_},
            {"liftoff_spool_failures", spool_failures_}};
  }

  rt::Node& node_;
  TrackerShell shell_;
  bool thrust_estimation_;
  ac::AerialController controller_;
  bool latency_compensation_;
  ac::StatePredictor predictor_;
  bool liftoff_spool_enabled_;
  ac::LiftoffSpool spool_;
  uint64_t spools_{0};
  uint64_t spool_failures_{0};

  std::optional<msg::AerialSetpoint> setpoint_;  ///< last finite setpoint
  std::optional<ac::Setpoint> stale_hold_;       ///< position hold latched when the setpoint aged out

  rt::SubscriptionPtr<msg::AerialSetpoint> setpoint_sub_;
  rt::SubscriptionPtr<msg::Odometry> odometry_sub_;
  rt::SubscriptionPtr<msg::Imu> imu_sub_;
  rt::SubscriptionPtr<msg::ActiveTracker> active_sub_;
};

}  // namespace hyfcq::aerial_tracker

HYFCQ_REGISTER_COMPONENT(hyfcq::aerial_tracker::AerialTracker, "aerial_tracker")
