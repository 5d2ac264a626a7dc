// ground_tracker: DDS glue around hyfcq::ground_tracker::GroundController (paper Sect. V-A).
//
// Inputs:  ground_setpoint (GroundSetpoint), odometry (Odometry), active_tracker (ActiveTracker)
// Outputs: ground_command (ActuatorCommand, source 1), component_status (ComponentStatus)
//
// Behaviour at the boundary (every tick of the fixed-rate timer):
//  - active tracker != 1 (ground): nothing is published; the tick is counted (inactive_ticks);
//  - a setpoint or odometry message with a NaN/Inf field is rejected on arrival (the last good
//    message is kept, so it ages out) and counted (rejected_non_finite); odometry with a
//    non-unit quaternion is rejected the same way; odometry also passes hyfcq::OdometryGate
//    (out-of-order/duplicate stamps, stamps from the future, impossible speeds, position
//    jumps), counted per reason (odometry_rejected_<reason>);
//  - no setpoint yet, or |now - setpoint stamp| > setpoint_timeout_s → safe zero command
//    (throttle 0, rates 0), counted per tick (stale_setpoint); the same for odometry against
//    odometry_timeout_s (stale_odometry). Stamps from the future by more than the limit are
//    treated as stale too (inconsistent clocks);
//  - setpoint.hold → zero command (counted in hold_ticks);
//  - otherwise the pure law's command: throttle in [0, throttle_max ≤ 0.2], rates (0, 0, ψ̇).
//
// Two laws, parameter `mode`:
//  - paper: the paper's law as written (hyfcq::ground_tracker::GroundController, fixed crawl
//    map V = 6.838 F + 0.0016, no feed-forward);
//  - improved (default): the same law with the additions of
//    hyfcq::ground_tracker::AdaptiveGroundController (online crawl map, yaw-rate feed-forward
//    from successive setpoints, odometry latency prediction, reference speed lead); the estimate
//    is reported in the status message and its sample counts as counters speed_map_*.
//
// The shell (loop and timeout parameters, odometry gate, counted rejections, freshness, the
// active-tracker check, command and status publication) is hyfcq::TrackerShell
// (common/tracker_shell.hpp), shared with the aerial tracker.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hyfcq/common/attitude.hpp"
#include "hyfcq/common/component_params.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/common/tracker_shell.hpp"
#include "hyfcq/ground_tracker/adaptive_ground_controller.hpp"
#include "hyfcq/ground_tracker/ground_controller.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::ground_tracker {

namespace rt = hyfcq::runtime;
namespace msg = hyfcq_msgs::msg;
namespace gc = hyfcq::ground_tracker;

/// Reads the law's Config from the component's parameters (the paper's names in the docs).
gc::Config declare_config(rt::Parameters& p) {
  gc::Config c;
  p.bind("k_y", c.yaw_gain_k_y, {0.0, 50.0}, "1/s",
         "K_y: yaw-rate gain, psi_dot = K_y (l_d e_psi_d + l_p e_psi_p)");
  p.bind("k_p", c.position_gain_k_p, {0.0, 50.0}, "1/s",
         "K_p: position gain in V_t = |v_d + K_p p_e|");
  p.bind("k_thr", c.throttle_gain_k_thr, {0.0, 10.0}, "-", "K_thr: F_thr = K_thr (V_t - b) / a");
  p.bind("speed_per_throttle_mps", c.speed_per_throttle_mps, {1e-3, 100.0}, "m/s",
         "a of the crawl map V = a F_thr + b (paper: 6.838)");
  p.bind("speed_offset_mps", c.speed_offset_mps, {-1.0, 1.0}, "m/s",
         "b of the crawl map V = a F_thr + b (paper: 0.0016)");
  p.bind("throttle_max", c.throttle_max, {0.0, 0.2}, "-",
         "cap on the crawl throttle F_thr (paper: 0.2)");
  p.bind("yaw_rate_max_radps", c.yaw_rate_max_radps, {0.0, 10.0}, "rad/s", "limit on |psi_dot|");
  p.bind("position_deadband_m", c.position_deadband_m, {0.0, 10.0}, "m",
         "|p_e| below: lambda_p = 0");
  p.bind("position_error_threshold_m", c.position_error_threshold_m, {0.0, 10.0}, "m",
         "|p_e| above: lambda_p = lambda_p_large_error");
  p.bind("lambda_p_small_error", c.lambda_p_small_error, {0.0, 1.0}, "-",
         "lambda_p between deadband and threshold");
  p.bind("lambda_p_large_error", c.lambda_p_large_error, {0.0, 1.0}, "-",
         "lambda_p above the threshold");
  p.bind("weight_blend_width_m", c.weight_blend_width_m, {0.0, 10.0}, "m",
         "linear ramp width at each weight switch; 0 = hard");
  p.bind("ignore_small_error_behind", c.ignore_small_error_behind,
         "small position errors behind the robot do not turn it around (not in the paper)");
  p.bind("setpoint_rest_speed_mps", c.setpoint_rest_speed_mps, {0.0, 10.0}, "m/s",
         "|v_d| up to this: setpoint at rest");
  p.bind("behind_angle_moving_rad", c.behind_angle_moving_rad,
         {1.5707963267948966, 3.141592653589793}, "rad",
         "|e_psi_p| above this counts as behind while the setpoint moves");
  p.bind("turn_throttle_full_rad", c.turn_throttle_full_rad, {0.0, 4.0}, "rad",
         "heading error up to which the throttle is unscaled");
  p.bind("turn_throttle_zero_rad", c.turn_throttle_zero_rad, {0.0, 4.0}, "rad",
         "heading error from which the throttle is 0");
  p.bind("turn_min_speed_mps", c.turn_min_speed_mps, {0.0, 1.3}, "m/s",
         "creep speed while turning round a large error (the crawler cannot pivot)");
  return c;
}

/// The `mode` parameter: which law runs.
enum class Mode { kPaper, kImproved };

Mode declare_mode(rt::Parameters& p) {
  return p.declare_string("mode", "improved",
                          "paper: the paper's law as written; improved: + online crawl map, "
                          "yaw-rate feed-forward, latency prediction, speed lead",
                          {"paper", "improved"}) == "paper"
             ? Mode::kPaper
             : Mode::kImproved;
}

/// Reads the turn-capability governor (turn_governor.hpp) into `c`.
void declare_turn_governor(rt::Parameters& p, const gc::Config& law, gc::ImprovedConfig& c) {
  p.bind("turn_governor", c.turn_governor,
         "improved: identify the achievable yaw rate per direction online and slow the reference "
         "down where it needs more (catching up where it can)");
  gc::TurnCapabilityConfig& t = c.turn_capability;
  p.bind("turn_capability_prior_radps", t.prior_radps, {0.05, 10.0}, "rad/s",
         "improved: achievable yaw rate before any is identified");
  // Nothing above the law's own limit is ever commanded, so nothing above it can be shown.
  t.max_radps = std::max(law.yaw_rate_max_radps, t.prior_radps);
  p.bind("turn_capability_min_radps", t.min_radps, {0.01, 10.0}, "rad/s",
         "improved: lower bound on the identified achievable yaw rate");
  p.bind(
      "turn_capability_saturated_fraction", t.saturated_fraction, {0.05, 1.0}, "-",
      "improved: a lagged yaw-rate command from this fraction of yaw_rate_max_radps on counts as "
      "the largest the law can give (only then is the robot's turn rate its limit)");
  p.bind("turn_capability_min_speed_mps", t.min_speed_mps, {0.0, 5.0}, "m/s",
         "improved: learn the achievable yaw rate only above this speed");
  p.bind("turn_capability_time_constant_s", t.command_time_constant_s, {0.0, 5.0}, "s",
         "improved: first-order yaw-rate lag the command is compared through");
  p.bind("turn_capability_shortfall_radps", t.shortfall_radps, {0.0, 10.0}, "rad/s",
         "improved: the robot does not follow when |lagged command| - |measured| exceeds "
         "max(this, fraction x |lagged command|)");
  p.bind("turn_capability_shortfall_fraction", t.shortfall_fraction, {0.0, 0.99}, "-",
         "improved: relative part of that test");
  p.bind("turn_capability_window_s", t.saturation_window_s, {0.0, 5.0}, "s",
         "improved: the shortfall must last this long before the estimate moves");
  p.bind("turn_capability_filter_time_constant_s", t.filter_time_constant_s, {0.0, 10.0}, "s",
         "improved: low-pass of the estimate towards the measured yaw rate");
  p.bind("turn_capability_measurement_time_constant_s", t.measurement_time_constant_s, {0.0, 5.0},
         "s", "improved: low-pass of the measured yaw rate");
  gc::RetimerConfig& r = c.retimer;
  r.rest_speed_mps = law.setpoint_rest_speed_mps;
  p.bind("retime_turn_margin", r.turn_margin, {0.05, 1.0}, "-",
         "improved: fraction of the achievable yaw rate the retimed "
         "reference may ask for (the rest is left to the feedback)");
  p.bind("retime_speed_margin", r.speed_margin, {0.05, 1.0}, "-",
         "improved: fraction of the speed at the throttle cap the "
         "retimed reference may ask for");
  p.bind("retime_max_rate", r.max_rate, {1.0, 5.0}, "-",
         "improved: bound on d tau/dt while catching up");
  p.bind("retime_min_rate", r.min_rate, {0.01, 1.0}, "-",
         "improved: bound below on d tau/dt while the reference moves");
  p.bind("retime_catch_up_time_s", r.catch_up_time_s, {0.05, 60.0}, "s",
         "improved: the time lag closes with this time constant");
  p.bind("retime_preview_s", r.preview_s, {0.0, 10.0}, "s",
         "improved: look-ahead over the known setpoints while lagging");
  p.bind("retime_history_s", r.history_s, {0.1, 600.0}, "s",
         "improved: setpoints kept (the largest possible time lag)");
  p.bind("retime_max_lag_s", r.max_lag_s, {0.0, 600.0}, "s",
         "improved: bound on the time lag of the retimed reference "
         "(0: never retime, only limit the speed on curves)");
  p.bind("retime_max_gap_s", r.max_gap_s, {0.001, 10.0}, "s",
         "improved: a setpoint gap above this restarts the retiming");
  p.bind("retime_jump_m", r.jump_m, {0.0, 100.0}, "m",
         "improved: a setpoint position step beyond |v| dt + this (a new "
         "plan) restarts the retiming");
  p.bind("retime_follow_gain", r.follow_gain, {0.0, 50.0}, "1/s",
         "improved: pull of the retimed reference point to the robot "
         "while it lags");
  p.bind("retime_follow_lead_m", r.follow_lead_m, {0.0, 10.0}, "m",
         "improved: the retimed reference point may lead the robot "
         "by this along the path");
  p.bind("retime_snap_lag_s", r.snap_lag_s, {0.0, 1.0}, "s",
         "improved: a lag below this closes at once when not limited");
}

/// Reads the improved law's additions; the estimator's prior is the law's crawl map.
gc::ImprovedConfig declare_improved_config(rt::Parameters& p, const gc::Config& law) {
  gc::ImprovedConfig c;
  gc::SpeedMapEstimatorConfig& m = c.speed_map;
  m.prior_speed_per_throttle_mps = law.speed_per_throttle_mps;
  m.speed_offset_mps = law.speed_offset_mps;
  p.bind("estimate_speed_map", c.estimate_speed_map,
         "improved: identify the slope a of V = a F + b online (prior: speed_per_throttle_mps)");
  p.bind("speed_map_min_mps", m.speed_per_throttle_min_mps, {1e-3, 100.0}, "m/s",
         "improved: lower bound on the identified a");
  p.bind("speed_map_max_mps", m.speed_per_throttle_max_mps, {1e-3, 100.0}, "m/s",
         "improved: upper bound on the identified a");
  p.bind("speed_map_forgetting_factor", m.forgetting_factor, {0.5, 1.0}, "-",
         "improved: RLS forgetting factor per accepted sample");
  p.bind("speed_map_initial_covariance", m.initial_covariance, {1e-6, 1e6}, "1/throttle^2",
         "improved: RLS covariance at start and on reset");
  p.bind("speed_map_max_covariance", m.max_covariance, {1e-6, 1e6}, "1/throttle^2",
         "improved: cap on the RLS covariance");
  p.bind("speed_map_min_throttle", m.min_throttle_for_update, {1e-3, 0.2}, "-",
         "improved: lagged throttle below this carries no information (no update)");
  p.bind("speed_map_time_constant_s", m.speed_time_constant_s, {1e-3, 5.0}, "s",
         "improved: crawler speed lag used to pair throttle and measured speed");
  p.bind("speed_map_steady_window_s", m.steady_window_s, {0.0, 5.0}, "s",
         "improved: throttle must have been steady this long");
  p.bind("speed_map_steady_tolerance", m.steady_throttle_tolerance, {0.0, 10.0}, "-",
         "improved: allowed (max - min) / lagged throttle within the steady window");
  p.bind("speed_map_max_age_s", m.max_measurement_age_s, {0.01, 5.0}, "s",
         "improved: odometry older than this (vs the newest command) is not paired");
  p.bind("speed_map_outlier_mps", m.outlier_speed_mps, {1e-3, 10.0}, "m/s",
         "improved: |speed residual| above this is refused");
  p.bind("speed_map_outlier_reset_count", m.outlier_reset_count, {1, 100000}, "-",
         "improved: refused outliers in a row that reset the RLS covariance");
  gc::YawGainEstimatorConfig& k = c.yaw_gain;
  p.bind("yaw_gain_estimation", c.estimate_yaw_gain,
         "improved: identify the yaw-rate effectiveness k (measured = k x commanded) online and "
         "divide the commanded yaw rate by it (prior 1)");
  p.bind("yaw_gain_min", k.gain_min, {0.05, 1.0}, "-", "improved: lower bound on the identified k");
  p.bind("yaw_gain_max", k.gain_max, {1.0, 5.0}, "-", "improved: upper bound on the identified k");
  p.bind("yaw_gain_forgetting_factor", k.forgetting_factor, {0.5, 1.0}, "-",
         "improved: k RLS forgetting factor per accepted sample");
  p.bind("yaw_gain_initial_covariance", k.initial_covariance, {1e-6, 1e6}, "s^2/rad^2",
         "improved: k RLS covariance at start and on reset");
  p.bind("yaw_gain_max_covariance", k.max_covariance, {1e-6, 1e6}, "s^2/rad^2",
         "improved: cap on the k RLS covariance");
  p.bind("yaw_gain_min_rate_radps", k.min_yaw_rate_radps, {1e-3, 10.0}, "rad/s",
         "improved: |lagged commanded yaw rate| below this carries no information (no update)");
  p.bind("yaw_gain_time_constant_s", k.yaw_rate_time_constant_s, {1e-3, 5.0}, "s",
         "improved: yaw-rate lag used to pair commanded and measured yaw rate");
  p.bind("yaw_gain_steady_window_s", k.steady_window_s, {0.0, 5.0}, "s",
         "improved: yaw-rate command must have been steady this long");
  p.bind("yaw_gain_steady_tolerance", k.steady_tolerance, {0.0, 10.0}, "-",
         "improved: allowed (max - min) / |lagged yaw-rate command| within the steady window");
  p.bind("yaw_gain_max_age_s", k.max_measurement_age_s, {0.01, 5.0}, "s",
         "improved: odometry older than this (vs the newest command) is not paired for k");
  p.bind("yaw_gain_outlier_radps", k.outlier_radps, {1e-3, 10.0}, "rad/s",
         "improved: |yaw-rate residual| above this is refused");
  p.bind("yaw_gain_outlier_reset_count", k.outlier_reset_count, {1, 100000}, "-",
         "improved: refused k outliers in a row that reset its RLS covariance");
  p.bind("yaw_rate_feedforward", c.yaw_rate_feedforward,
         "improved: add the reference yaw rate (differenced from successive setpoints)");
  p.bind("feedforward_time_constant_s", c.feedforward_time_constant_s, {0.0, 5.0}, "s",
         "improved: low-pass time constant on the differenced reference yaw rate and acceleration");
  p.bind("feedforward_max_gap_s", c.feedforward_max_gap_s, {0.001, 10.0}, "s",
         "improved: setpoint gap above this restarts the differencing");
  p.bind("predict_latency", c.predict_latency,
         "improved: predict the odometry pose over its age with its velocity and yaw rate");
  p.bind("extra_prediction_s", c.extra_prediction_s, {0.0, 1.0}, "s",
         "improved: added to the odometry age in the prediction");
  p.bind("max_prediction_s", c.max_prediction_s, {0.0, 1.0}, "s",
         "improved: limit on the prediction horizon");
  p.bind("speed_lead_time_s", c.speed_lead_time_s, {0.0, 2.0}, "s",
         "improved: V_t uses the reference speed this far ahead, v_d + T (d|v_d|/dt) v_d/|v_d|");
  p.bind("acceleration_limit_mps2", c.acceleration_limit_mps2, {0.01, 100.0}, "m/s^2",
         "improved: bound on the differenced reference acceleration a_d");
  declare_turn_governor(p, law, c);
  return c;
}

/// The ground tracker component (see the file comment).
class GroundTracker final : public rt::Component {
 public:
  explicit GroundTracker(rt::Node& node)
      : node_(node),
        shell_(node, {msg::TRACKER_GROUND, &rt::topics::kGroundCommand, "zero command", "zero command"}),
        mode_(declare_mode(node.params())),
        controller_(make_controller(node.params())),
        improved_(make_improved(node.params(), controller_.config())) {
    shell_.declare_odometry_gate();
    setpoint_sub_ = node.create_subscription(
        rt::topics::kGroundSetpoint, [this](const msg::GroundSetpoint& m) { on_setpoint(m); });
    odometry_sub_ = node.create_subscription(
        rt::topics::kOdometry, [this](const msg::Odometry& m) { shell_.on_odometry(m); });
    active_sub_ = node.create_subscription(
        rt::topics::kActiveTracker, [this](const msg::ActiveTracker& m) { on_active(m); });
    shell_.start({[this] { tick(); }, [this] { return status(); }, [this] { return counters(); }});
    node.logger().info("ground tracker ({} law) at {} Hz, K_y {}, K_p {}, K_thr {}, throttle cap {}",
                       mode_ == Mode::kPaper ? "paper" : "improved", shell_.rate_hz(),
                       controller_.config().yaw_gain_k_y,
                       controller_.config().position_gain_k_p,
                       controller_.config().throttle_gain_k_thr, controller_.config().throttle_max);
  }

 private:
  static gc::GroundController make_controller(rt::Parameters& params) {
    const gc::Config config = declare_config(params);
    const std::string problem = config.validate();
    if (!problem.empty()) {
      throw parameter_error(params, "inconsistent control parameters: " + problem);
    }
    return gc::GroundController(config);
  }

  static gc::AdaptiveGroundController make_improved(rt::Parameters& params,
                                                    const gc::Config& law) {
    const gc::ImprovedConfig config = declare_improved_config(params, law);
    const gc::SpeedMapEstimatorConfig& m = config.speed_map;
    if (!(m.speed_per_throttle_min_mps <= law.speed_per_throttle_mps &&
          law.speed_per_throttle_mps <= m.speed_per_throttle_max_mps)) {
      throw parameter_error(params,
                            "need speed_map_min_mps <= speed_per_throttle_mps <= speed_map_max_mps "
                            "(the prior of the online map)");
    }
    if (m.max_covariance < m.initial_covariance) {
      throw parameter_error(params, "need speed_map_initial_covariance <= speed_map_max_covariance");
    }
    if (config.yaw_gain.max_covariance < config.yaw_gain.initial_covariance) {
      throw parameter_error(params, "need yaw_gain_initial_covariance <= yaw_gain_max_covariance");
    }
    const std::string problem = config.validate();
    if (!problem.empty()) {
      throw parameter_error(params, "inconsistent improved-law parameters: " + problem);
    }
    return gc::AdaptiveGroundController(law, config);
  }

  void on_setpoint(const msg::GroundSetpoint& m) {
    if (!is_finite(m.position_m()) || !is_finite(m.velocity_mps()) || !std::isfinite(m.yaw_rad())) {
      shell_.reject("ground setpoint has a non-finite field");
      return;
    }
    setpoint_ = m;
  }

  void on_active(const msg::ActiveTracker& m) {
    if (shell_.on_active(m) != TrackerShell::Activation::kUnchanged) {
      node_.logger().info("ground tracker {}", shell_.active() ? "active" : "inactive");
    }
  }

  void tick() {
    if (!shell_.active()) {
      set_output(TrackerOutput::kNone);
      improved_.record_idle(node_.now_ns());
      return;
    }
    double throttle = 0.0;
    double yaw_rate_radps = 0.0;
    const std::optional<msg::Odometry>& odometry = shell_.odometry();
    if (!shell_.setpoint_fresh(setpoint_)) {
      set_output(TrackerOutput::kStaleSetpoint);
    } else if (!shell_.odometry_fresh()) {
      set_output(TrackerOutput::kStaleOdometry);
    } else if (setpoint_->hold()) {
      set_output(TrackerOutput::kHold);
    } else {
      gc::Setpoint sp;
      sp.position_m = to_eigen(setpoint_->position_m());
      sp.velocity_mps = to_eigen(setpoint_->velocity_mps());
      sp.yaw_rad = setpoint_->yaw_rad();
      gc::State state;
      state.position_m = to_eigen(odometry->position_m());
      state.velocity_mps = to_eigen(odometry->velocity_mps());
      state.yaw_rad = yaw_of(to_eigen(odometry->orientation()).normalized());
      // Body z rate (FLU) = yaw rate on level ground; only the improved law uses it.
      state.yaw_rate_radps = odometry->angular_velocity_radps().z();
      const gc::Command law =
          mode_ == Mode::kPaper
              ? controller_.compute(sp, state)
              : improved_.compute(node_.now_ns(), sp, setpoint_->header().stamp_ns(), state,
                                  odometry->header().stamp_ns());
      if (law.status == gc::Status::kOk) {
        throttle = law.throttle;
        yaw_rate_radps = law.body_rates_radps.z();
      }  // else: the law returns zero output; inputs were checked above, so this is defensive
      set_output(TrackerOutput::kTracking);
    }
    if (shell_.output() != TrackerOutput::kTracking) improved_.record_idle(node_.now_ns());
    shell_.publish_command(node_.now_ns(), throttle, Eigen::Vector3d(0.0, 0.0, yaw_rate_radps));
  }

  /// Records the output kind and logs transitions into and out of safe outputs.
  void set_output(TrackerOutput output) {
    if (!shell_.record(output)) return;
    switch (output) {
      case TrackerOutput::kStaleSetpoint:
        node_.logger().warn(setpoint_ ? "ground setpoint stale (> {} ms): zero command"
                                      : "no ground setpoint yet (limit {} ms): zero command",
                            shell_.setpoint_timeout_ns() / rt::kNsPerMs);
        break;
      case TrackerOutput::kStaleOdometry:
        node_.logger().warn(shell_.odometry() ? "odometry stale (> {} ms): zero command"
                                              : "no odometry yet (limit {} ms): zero command",
                            shell_.odometry_timeout_ns() / rt::kNsPerMs);
        break;
      case TrackerOutput::kTracking:
        node_.logger().info("tracking");
        break;
      case TrackerOutput::kHold:
        node_.logger().info("setpoint says hold: zero command");
        break;
      case TrackerOutput::kNone:
        break;
    }
  }

  /// The status line while active.
  TrackerShell::Status status() const {
    switch (shell_.output()) {
      case TrackerOutput::kTracking:
        return {msg::COMPONENT_LEVEL_OK, tracking_message()};
      case TrackerOutput::kHold:
        return {msg::COMPONENT_LEVEL_OK, "hold: zero command"};
      case TrackerOutput::kStaleSetpoint:
        return {msg::COMPONENT_LEVEL_WARN, setpoint_ ? "stale setpoint: zero command" : "no setpoint: zero command"};
      case TrackerOutput::kStaleOdometry:
        return {msg::COMPONENT_LEVEL_WARN, shell_.odometry() ? "stale odometry: zero command" : "no odometry: zero command"};
      case TrackerOutput::kNone:
        break;
    }
    return {msg::COMPONENT_LEVEL_OK, "inactive"};
  }

  /// The improved law's counters (after the shell's).
  TrackerShell::Counters counters() const {
    const gc::SpeedMapEstimator& map = improved_.speed_map();
    const gc::SpeedMapEstimator& yaw_gain = improved_.yaw_gain();
    const gc::TurnCapabilityEstimator& turn = improved_.turn_capability();
    return {{"speed_map_used", map.used_count()},
            {"speed_map_refused", map.refused_count()},
            {"speed_map_covariance_resets", map.covariance_resets()},
            {"yaw_gain_used", yaw_gain.used_count()},
            {"yaw_gain_refused", yaw_gain.refused_count()},
            {"yaw_gain_covariance_resets", yaw_gain.covariance_resets()},
            {"turn_capability_saturated", turn.saturated_count()},
            {"turn_capability_refused", turn.refused_count()}};
  }

  /// "tracking", with the improved law's current crawl map slope.
  std::string tracking_message() const {
    if (mode_ == Mode::kPaper) return "tracking (paper law)";
    char text[224];
    const gc::TurnCapabilityEstimator& turn = improved_.turn_capability();
    std::snprintf(text, sizeof text,
                  "tracking (improved law, crawl map a %.3f m/s, %s, yaw gain %.3f, %s, "
                  "turn cap L/R %.2f/%.2f rad/s, lag %.2f s)",
                  improved_.adaptation().speed_per_throttle_mps,
                  improved_.config().estimate_speed_map ? "online" : "fixed",
                  improved_.adaptation().yaw_rate_effectiveness,
                  improved_.config().estimate_yaw_gain ? "online" : "fixed",
                  turn.capability_radps(1.0), turn.capability_radps(-1.0),
                  improved_.retimer().lag_s());
    return text;
  }

  rt::Node& node_;
  TrackerShell shell_;
  Mode mode_;
  gc::GroundController controller_;
  gc::AdaptiveGroundController improved_;  ///< used in Mode::kImproved only

  std::optional<msg::GroundSetpoint> setpoint_;  ///< last finite setpoint

  rt::SubscriptionPtr<msg::GroundSetpoint> setpoint_sub_;
  rt::SubscriptionPtr<msg::Odometry> odometry_sub_;
  rt::SubscriptionPtr<msg::ActiveTracker> active_sub_;
};

}  // namespace hyfcq::ground_tracker

HYFCQ_REGISTER_COMPONENT(hyfcq::ground_tracker::GroundTracker, "ground_tracker")
