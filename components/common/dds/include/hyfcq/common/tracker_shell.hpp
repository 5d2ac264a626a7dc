#pragma once
/// @file The component shell shared by the ground and the aerial tracker (components only).
///
/// A tracker is a fixed-rate control loop between the mode manager's setpoints and the actuator
/// bridge. What is the same for both lives here:
///  - the parameters rate_hz, status_period_s, setpoint_timeout_s, odometry_timeout_s and the
///    odometry gate's (odometry_gate_*, stamps from the future limited to odometry_timeout_s);
///  - odometry through hyfcq::OdometryGate: the last accepted message is kept (and ages out);
///    non-finite fields and non-unit quaternions count as rejected_non_finite, the gate's other
///    verdicts as odometry_rejected_<reason>, re-anchoring as odometry_reanchored;
///  - rejecting bad input with a counted, rate-limited warning (rejected_non_finite);
///  - the active-tracker check (ActiveTracker.tracker == this tracker's id);
///  - freshness: |now - stamp| within the limit, either direction (a stamp too far in the future
///    is stale too: inconsistent clocks);
///  - per-tick counters of the outputs (inactive_ticks, stale_setpoint, stale_odometry,
///    hold_ticks), the command (stamp, seq, frame "body", source = tracker id) and
///    component_status (these counters, the tracker's own, then the gate's).
/// The control law, the safe outputs and the log and status texts stay with each tracker.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hyfcq/common/odometry_gate_msg.hpp"
#include "hyfcq/runtime/clock.hpp"
#include "hyfcq/runtime/node.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq {

/// What a tracker's last tick produced.
enum class TrackerOutput { kNone, kTracking, kHold, kStaleSetpoint, kStaleOdometry };
constexpr size_t kTrackerOutputs = 5;  ///< how many TrackerOutput values there are

/// What differs between the trackers in their shell.
struct TrackerShellSpec {
  using CommandTopic = runtime::Topic<hyfcq_msgs::msg::ActuatorCommand,
                                      hyfcq_msgs::msg::ActuatorCommandPubSubType>;
  uint8_t tracker_id{0};  ///< ActiveTracker.tracker and ActuatorCommand.source of this tracker
  const CommandTopic* command_topic{nullptr};  ///< where the commands go
  std::string on_stale_setpoint;  ///< the output for a too old setpoint (parameter description)
  std::string on_stale_odometry;  ///< the output for too old odometry (parameter description)
};

/// The shell (see the file comment). One per tracker; all calls from its callback group.
class TrackerShell {
 public:
  /// A component_status line.
  struct Status {
    uint8_t level{hyfcq_msgs::msg::COMPONENT_LEVEL_OK};  ///< COMPONENT_LEVEL_OK, _WARN or _ERROR
    std::string message;
  };
  /// Counters in component_status order.
  using Counters = std::vector<std::pair<std::string, uint64_t>>;
  /// What the tracker adds: its control tick, its status line while active (inactive is
  /// level 0 "inactive") and its own counters (after the shell's, before the gate's).
  struct Callbacks {
    std::function<void()> tick;
    std::function<Status()> status;
    std::function<Counters()> counters;
  };
  /// How an ActiveTracker message changed this tracker's activity.
  enum class Activation { kUnchanged, kActivated, kDeactivated };

  /// Declares rate_hz, status_period_s, setpoint_timeout_s and odometry_timeout_s; creates the
  /// command and component_status publishers.
  TrackerShell(runtime::Node& node, TrackerShellSpec spec);

  /// Declares the odometry gate's parameters. Call it after the tracker's own parameters (they
  /// are described in declaration order) and before subscribing to odometry.
  void declare_odometry_gate();
  /// Starts the control timer (rate_hz) and then the status timer (status_period_s).
  void start(Callbacks callbacks);

  double rate_hz() const { return rate_hz_; }
  int64_t setpoint_timeout_ns() const { return setpoint_timeout_ns_; }
  int64_t odometry_timeout_ns() const { return odometry_timeout_ns_; }

  // ---- inputs
  /// Counts a rejected input (rejected_non_finite); warns on the 1st and every 100th.
  void reject(const char* what);
  /// Odometry through the gate (see the file comment); accepted samples become odometry().
  void on_odometry(const hyfcq_msgs::msg::Odometry& m);
  /// The last accepted odometry.
  const std::optional<hyfcq_msgs::msg::Odometry>& odometry() const { return odometry_; }
  /// Takes the mode manager's choice of tracker.
  Activation on_active(const hyfcq_msgs::msg::ActiveTracker& m);
  bool active() const { return active_; }

  // ---- freshness
  /// True if `m` is there and stamped within `limit_ns` of now (either direction).
  template <typename M>
  bool fresh(const std::optional<M>& m, int64_t limit_ns) const {
    return m && runtime::is_fresh(m->header().stamp_ns(), node_.now_ns(), limit_ns);
  }
  template <typename M>
  bool setpoint_fresh(const std::optional<M>& setpoint) const {
    return fresh(setpoint, setpoint_timeout_ns_);
  }
  bool odometry_fresh() const { return fresh(odometry_, odometry_timeout_ns_); }

  // ---- ticks and outputs
  /// Records and counts this tick's output (kNone: inactive_ticks, kStaleSetpoint:
  /// stale_setpoint, kStaleOdometry: stale_odometry, kHold: hold_ticks). True if it differs
  /// from the previous tick's (the tracker logs the transition).
  bool record(TrackerOutput output);
  TrackerOutput output() const { return output_; }
  /// Publishes a command stamped `stamp_ns` (seq: commands so far, frame "body").
  void publish_command(int64_t stamp_ns, double throttle, const Eigen::Vector3d& body_rates_radps);

 private:
  void report();
  uint64_t ticks(TrackerOutput output) const { return ticks_[static_cast<size_t>(output)]; }

  runtime::Node& node_;
  TrackerShellSpec spec_;
  double rate_hz_;
  double status_period_s_;
  int64_t setpoint_timeout_ns_;
  int64_t odometry_timeout_ns_;
  OdometryGate gate_;
  Callbacks callbacks_;

  std::optional<hyfcq_msgs::msg::Odometry> odometry_;  ///< last accepted odometry
  bool active_{false};
  TrackerOutput output_{TrackerOutput::kNone};

  uint64_t rejected_non_finite_{0};
  /// Ticks per output: inactive_ticks (kNone), stale_setpoint, stale_odometry, hold_ticks.
  std::array<uint64_t, kTrackerOutputs> ticks_{};

  runtime::Publisher<hyfcq_msgs::msg::ActuatorCommand> command_pub_;
  runtime::Publisher<hyfcq_msgs::msg::ComponentStatus> status_pub_;
  runtime::TimerHandle control_timer_;
  runtime::TimerHandle status_timer_;
};

}  // namespace hyfcq
