#include "hyfcq/common/tracker_shell.hpp"

#include <stdexcept>

#include "hyfcq/common/component_params.hpp"
#include "hyfcq/common/msg_conversions.hpp"

namespace hyfcq {

namespace msg = hyfcq_msgs::msg;

TrackerShell::TrackerShell(runtime::Node& node, TrackerShellSpec spec)
    : node_(node),
      spec_(std::move(spec)),
      rate_hz_(node.params().declare_double("rate_hz", 100.0, {1.0, 1000.0}, "Hz",
                                            "control loop rate")),
      status_period_s_(node.params().declare_double("status_period_s", 0.5, {0.01, 60.0}, "s",
                                                    "component_status publish period")),
      setpoint_timeout_ns_(declare_duration_ns(
          node.params(), "setpoint_timeout_s", 0.2, {0.001, 10.0},
          "setpoint older than this (stamp vs now) -> " + spec_.on_stale_setpoint)),
      odometry_timeout_ns_(declare_duration_ns(
          node.params(), "odometry_timeout_s", 0.1, {0.001, 10.0},
          "odometry older than this (stamp vs now) -> " + spec_.on_stale_odometry)) {
  if (spec_.command_topic == nullptr) throw std::invalid_argument("TrackerShell: no command topic");
  command_pub_ = node.create_publisher(*spec_.command_topic);
  status_pub_ = node.create_publisher(runtime::topics::kComponentStatus);
}

void TrackerShell::declare_odometry_gate() {
  gate_ = OdometryGate(
      ::hyfcq::declare_odometry_gate(node_.params(), static_cast<double>(odometry_timeout_ns_) / 1e9));
}

void TrackerShell::start(Callbacks callbacks) {
  callbacks_ = std::move(callbacks);
  control_timer_ = node_.create_timer(runtime::seconds_to_ns(1.0 / rate_hz_), [this] {
    callbacks_.tick();
  });
  status_timer_ = node_.create_timer(runtime::seconds_to_ns(status_period_s_), [this] { report(); });
}

void TrackerShell::reject(const char* what) {
  ++rejected_non_finite_;
  if (rejected_non_finite_ == 1 || rejected_non_finite_ % 100 == 0) {
    node_.logger().warn("{}: rejected ({} so far)", what, rejected_non_finite_);
  }
}

void TrackerShell::on_odometry(const msg::Odometry& m) {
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

TrackerShell::Activation TrackerShell::on_active(const msg::ActiveTracker& m) {
  const bool active = m.tracker() == spec_.tracker_id;
  const Activation change = active == active_ ? Activation::kUnchanged
                            : active          ? Activation::kActivated
                                              : Activation::kDeactivated;
  active_ = active;
  return change;
}

bool TrackerShell::record(TrackerOutput output) {
  ++ticks_[static_cast<size_t>(output)];
  if (output == output_) return false;
  output_ = output;
  return true;
}

void TrackerShell::publish_command(int64_t stamp_ns, double throttle,
                                   const Eigen::Vector3d& body_rates_radps) {
  msg::ActuatorCommand command;
  command.header(make_header(stamp_ns, static_cast<uint32_t>(command_pub_.published()), "body"));
  command.source(spec_.tracker_id);
  command.throttle(throttle);
  command.body_rates_radps(to_msg(body_rates_radps));
  command_pub_.publish(std::move(command));
}

void TrackerShell::report() {
  msg::ComponentStatus status;
  status.header(make_header(node_.now_ns(), static_cast<uint32_t>(status_pub_.published())));
  status.component_name(node_.name());
  const Status line = output_ == TrackerOutput::kNone ? Status{msg::COMPONENT_LEVEL_OK, "inactive"}
                                                      : callbacks_.status();
  status.level(line.level);
  status.message(line.message);
  std::vector<std::string> names{"commands_published", "rejected_non_finite", "stale_setpoint",
                                 "stale_odometry", "inactive_ticks", "hold_ticks"};
  std::vector<uint64_t> values{command_pub_.published(), rejected_non_finite_,
                               ticks(TrackerOutput::kStaleSetpoint),
                               ticks(TrackerOutput::kStaleOdometry), ticks(TrackerOutput::kNone),
                               ticks(TrackerOutput::kHold)};
  for (const auto& [name, value] : callbacks_.counters()) {
    names.push_back(name);
    values.push_back(value);
  }
  append_gate_counters(gate_, names, values);
  status.counter_names(names);
  status.counter_values(values);
  status_pub_.publish(std::move(status));
}

}  // namespace hyfcq
