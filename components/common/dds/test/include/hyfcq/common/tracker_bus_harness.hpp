#pragma once
/// @file Set-up shared by the trackers' bus tests: a lockstep Container of scripted inputs, the
/// real tracker plugin and a recorder of the tracker's commands and status, and the helpers the
/// tests read them with. One tracker per test binary (script and record are globals: the
/// lockstep executor runs on the test thread, no locks needed). A test defines its Script
/// (a TrackerScript), its ScriptPublisher (a ScriptPublisherBase) and a Bus naming both.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hyfcq/runtime/component.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/runtime/params.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::tracker_bus {

constexpr int64_t kMs = runtime::kNsPerMs;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// What the recorder saw.
struct Recorded {
  std::vector<std::pair<int64_t, hyfcq_msgs::msg::ActuatorCommand>> commands;  ///< (receive time, command)
  std::vector<hyfcq_msgs::msg::ComponentStatus> statuses;  ///< of the tracker only
  double last_throttle{-1.0};                              ///< < 0: none yet
  void clear() {
    commands.clear();
    statuses.clear();
    last_throttle = -1.0;
  }
};
inline Recorded g_recorded;

/// Records the commands on `command_topic` and the component_status of `tracker`.
class CommandRecorder : public runtime::Component {
 public:
  using CommandTopic = runtime::Topic<hyfcq_msgs::msg::ActuatorCommand,
                                      hyfcq_msgs::msg::ActuatorCommandPubSubType>;
  CommandRecorder(runtime::Node& node, const CommandTopic& command_topic, std::string tracker)
      : node_(node), tracker_(std::move(tracker)) {
    command_sub_ = node.create_subscription(
        command_topic, [this](const hyfcq_msgs::msg::ActuatorCommand& c) {
          g_recorded.commands.emplace_back(node_.now_ns(), c);
          g_recorded.last_throttle = c.throttle();
        });
    status_sub_ = node.create_subscription(
        runtime::topics::kComponentStatus, [this](const hyfcq_msgs::msg::ComponentStatus& s) {
          if (s.component_name() == tracker_) g_recorded.statuses.push_back(s);
        });
  }

 private:
  runtime::Node& node_;
  std::string tracker_;
  runtime::SubscriptionPtr<hyfcq_msgs::msg::ActuatorCommand> command_sub_;
  runtime::SubscriptionPtr<hyfcq_msgs::msg::ComponentStatus> status_sub_;
};

/// What the script publishes; a test derives its Script from it.
template <typename Setpoint>
struct TrackerScript {
  uint8_t tracker{hyfcq_msgs::msg::TRACKER_NONE};  ///< ActiveTracker.tracker, published when it changes
  bool publish_setpoint{true};
  bool publish_odometry{true};
  Setpoint setpoint;
  hyfcq_msgs::msg::Odometry odometry;
  uint64_t setpoints_published{0};
  uint64_t odometries_published{0};
};

/// Publishes `script` every 10 ms (stamped with now): the active tracker when it changes, then
/// the setpoint and the odometry; a test adds its own inputs in publish_more().
template <typename Setpoint>
class ScriptPublisherBase : public runtime::Component {
 public:
  template <typename P>
  ScriptPublisherBase(runtime::Node& node, const runtime::Topic<Setpoint, P>& setpoint_topic,
                      TrackerScript<Setpoint>& script)
      : node_(node),
        script_(script),
        setpoint_pub_(node.create_publisher(setpoint_topic)),
        odometry_pub_(node.create_publisher(runtime::topics::kOdometry)),
        active_pub_(node.create_publisher(runtime::topics::kActiveTracker)) {
    timer_ = node.create_timer(10 * kMs, [this] { tick(); });
  }

 protected:
  /// The setpoint as published at `now_ns` (default: as scripted).
  virtual void shape(Setpoint& /*setpoint*/, int64_t /*now_ns*/) {}
  /// Further inputs, after setpoint and odometry.
  virtual void publish_more(int64_t /*now_ns*/) {}
  runtime::Node& node_;

 private:
  void tick() {
    const int64_t now = node_.now_ns();
    if (script_.tracker != last_tracker_) {
      hyfcq_msgs::msg::ActiveTracker a;
      a.header().stamp_ns(now);
      a.tracker(script_.tracker);
      active_pub_.publish(a);
      last_tracker_ = script_.tracker;
    }
    if (script_.publish_setpoint) {
      Setpoint sp = script_.setpoint;
      sp.header().stamp_ns(now);
      shape(sp, now);
      setpoint_pub_.publish(sp);
      ++script_.setpoints_published;
    }
    if (script_.publish_odometry) {
      hyfcq_msgs::msg::Odometry odom = script_.odometry;
      odom.header().stamp_ns(now);
      odometry_pub_.publish(odom);
      ++script_.odometries_published;
    }
    publish_more(now);
  }

  TrackerScript<Setpoint>& script_;
  int last_tracker_{-1};
  runtime::Publisher<Setpoint> setpoint_pub_;
  runtime::Publisher<hyfcq_msgs::msg::Odometry> odometry_pub_;
  runtime::Publisher<hyfcq_msgs::msg::ActiveTracker> active_pub_;
  runtime::TimerHandle timer_;
};

/// The components of one tracker's bus test.
struct Bus {
  std::string tracker;                           ///< instance and plugin name ("ground_tracker")
  const CommandRecorder::CommandTopic* command;  ///< the tracker's command topic
  runtime::ComponentFactory script;              ///< the test's ScriptPublisher
};

/// The factory of a test's script component.
template <typename ScriptPublisher>
runtime::ComponentFactory script_factory() {
  return [](runtime::Node& node) -> std::unique_ptr<runtime::Component> {
    return std::make_unique<ScriptPublisher>(node);
  };
}

/// Script (plugin test_<tracker>_script), tracker (inline parameters or a quoted file path)
/// and recorder (test_<tracker>_recorder) in a lockstep Container; clears the record.
inline std::unique_ptr<runtime::Container> make_container(const Bus& bus,
                                                          const std::string& tracker_params) {
  const std::string script = "test_" + bus.tracker + "_script";
  const std::string recorder = "test_" + bus.tracker + "_recorder";
  runtime::ComponentRegistry::instance().add(script, bus.script);
  runtime::ComponentRegistry::instance().add(
      recorder, [bus](runtime::Node& node) -> std::unique_ptr<runtime::Component> {
        return std::make_unique<CommandRecorder>(node, *bus.command, bus.tracker);
      });
  g_recorded.clear();
  return std::make_unique<runtime::Container>(
      runtime::parse_system(YAML::Load("executor: lockstep\ncomponents:\n"
                                       "  - {name: script, plugin: " + script + "}\n"
                                       "  - {name: " + bus.tracker + ", plugin: " + bus.tracker +
                                       ", params: " + tracker_params + "}\n"
                                       "  - {name: recorder, plugin: " + recorder + "}\n"),
                            bus.tracker + "_bus_test", "."));
}

/// Starting the tracker with `tracker_params` fails with a ParameterError that names `key`
/// (`accepted` is the failure message should it start).
inline void expect_start_fails_naming(const Bus& bus, const std::string& tracker_params,
                                      const std::string& key, const std::string& accepted) {
  try {
    make_container(bus, tracker_params);
    FAIL() << accepted;
  } catch (const runtime::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

inline void run_until_s(runtime::Container& c, double t_s) {
  ASSERT_TRUE(c.lockstep()->run_until(static_cast<int64_t>(std::llround(t_s * 1e9))));
}

/// Counters of the latest status of the tracker.
inline std::map<std::string, uint64_t> latest_counters() {
  std::map<std::string, uint64_t> out;
  if (g_recorded.statuses.empty()) return out;
  const hyfcq_msgs::msg::ComponentStatus& s = g_recorded.statuses.back();
  for (size_t i = 0; i < s.counter_names().size() && i < s.counter_values().size(); ++i) {
    out[s.counter_names()[i]] = s.counter_values()[i];
  }
  return out;
}

/// Commands received in (from_s, to_s].
inline std::vector<hyfcq_msgs::msg::ActuatorCommand> commands_between(double from_s, double to_s) {
  std::vector<hyfcq_msgs::msg::ActuatorCommand> out;
  for (const auto& [t, c] : g_recorded.commands) {
    if (t > from_s * 1e9 && t <= to_s * 1e9) out.push_back(c);
  }
  return out;
}

/// config/<tracker>.yaml writes out every declared parameter (at least `min_declared`) with
/// its default.
inline void expect_config_file_holds_every_default(const Bus& bus, size_t min_declared) {
  const char* source_dir = std::getenv("HYFCQ_SOURCE_DIR");
  ASSERT_NE(source_dir, nullptr) << "CTest sets HYFCQ_SOURCE_DIR";
  const std::string file = std::string(source_dir) + "/config/" + bus.tracker + ".yaml";
  auto c = make_container(bus, "\"" + file + "\"");
  const YAML::Node yaml = YAML::LoadFile(file);
  const auto& declared = c->node(bus.tracker)->params().declared();
  ASSERT_GE(declared.size(), min_declared);
  for (const auto& d : declared) {
    EXPECT_TRUE(yaml[d.name]) << d.name << " is not written out in " << file;
    EXPECT_EQ(d.value_text, d.default_text) << d.name << " in " << file << " is not the default";
  }
}

}  // namespace hyfcq::tracker_bus
