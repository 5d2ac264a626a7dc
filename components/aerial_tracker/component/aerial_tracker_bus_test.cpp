// Bus tests of the aerial_tracker component: a scripted publisher (setpoint, odometry, IMU whose
// body-z specific force follows the last commanded throttle through a "true" thrust map) and a
// recorder around the real plugin, in a lockstep Container (run by CTest in a private netns).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::aerial_tracker {
namespace {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;

constexpr int64_t kMs = rt::kNsPerMs;
constexpr double kG = 9.81;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- scripted inputs (the lockstep executor runs on the test thread: no locks needed)

struct Script {
  uint8_t tracker{m::TRACKER_AERIAL};
  bool publish_setpoint{true};
  bool publish_odometry{true};
  bool publish_imu{true};
  double true_hover_throttle{0.3};  ///< IMU a_z = g / true_hover_throttle * last throttle
  m::AerialSetpoint setpoint;
  m::Odometry odometry;
  uint64_t odometries_published{0};
};
Script g_script;

struct Recorded {
  std::vector<std::pair<int64_t, m::ActuatorCommand>> commands;  // (receive time, command)
  std::vector<m::ComponentStatus> statuses;                      // of "aerial_tracker" only
  double last_throttle{-1.0};                                    // < 0: none yet
  void clear() {
    commands.clear();
    statuses.clear();
    last_throttle = -1.0;
  }
};
Recorded g_recorded;

/// Publishes g_script every 10 ms (stamped with now), the active tracker when it changes.
class ScriptPublisher final : public rt::Component {
 public:
  explicit ScriptPublisher(rt::Node& node)
      : node_(node),
        setpoint_pub_(node.create_publisher(rt::topics::kAerialSetpoint)),
        odometry_pub_(node.create_publisher(rt::topics::kOdometry)),
        imu_pub_(node.create_publisher(rt::topics::kImu)),
        active_pub_(node.create_publisher(rt::topics::kActiveTracker)) {
    timer_ = node.create_timer(10 * kMs, [this] { tick(); });
  }

 private:
  void tick() {
    const int64_t now = node_.now_ns();
    if (g_script.tracker != last_tracker_) {
      m::ActiveTracker a;
      a.header().stamp_ns(now);
      a.tracker(g_script.tracker);
      active_pub_.publish(a);
      last_tracker_ = g_script.tracker;
    }
    if (g_script.publish_setpoint) {
      m::AerialSetpoint sp = g_script.setpoint;
      sp.header().stamp_ns(now);
      setpoint_pub_.publish(sp);
    }
    if (g_script.publish_odometry) {
      m::Odometry odom = g_script.odometry;
      odom.header().stamp_ns(now);
      odometry_pub_.publish(odom);
      ++g_script.odometries_published;
    }
    if (g_script.publish_imu) {
      // A vehicle whose thrust map is g / true_hover_throttle per unit throttle.
      const double u = g_recorded.last_throttle >= 0.0 ? g_recorded.last_throttle
                                                       : g_script.true_hover_throttle;
      m::Imu imu;
      imu.header().stamp_ns(now);
      imu.header().frame_id("body");
      imu.angular_velocity_radps(to_msg(Eigen::Vector3d::Zero()));
      imu.linear_acceleration_mps2(
          to_msg(Eigen::Vector3d(0.0, 0.0, kG / g_script.true_hover_throttle * u)));
      imu_pub_.publish(imu);
    }
  }

  rt::Node& node_;
  int last_tracker_{-1};
  rt::Publisher<m::AerialSetpoint> setpoint_pub_;
  rt::Publisher<m::Odometry> odometry_pub_;
  rt::Publisher<m::Imu> imu_pub_;
  rt::Publisher<m::ActiveTracker> active_pub_;
  rt::TimerHandle timer_;
};
HYFCQ_REGISTER_COMPONENT(ScriptPublisher, "test_aerial_script")

/// Records aerial commands and the tracker's status.
class Recorder final : public rt::Component {
 public:
  explicit Recorder(rt::Node& node)
      : node_(node),
        command_sub_(node.create_subscription(rt::topics::kAerialCommand,
                                              [this](const m::ActuatorCommand& c) {
                                                g_recorded.commands.emplace_back(node_.now_ns(), c);
                                                g_recorded.last_throttle = c.throttle();
                                              })),
        status_sub_(node.create_subscription(rt::topics::kComponentStatus,
                                             [](const m::ComponentStatus& s) {
                                               if (s.component_name() == "aerial_tracker") {
                                                 g_recorded.statuses.push_back(s);
                                               }
                                             })) {}

 private:
  rt::Node& node_;
  rt::SubscriptionPtr<m::ActuatorCommand> command_sub_;
  rt::SubscriptionPtr<m::ComponentStatus> status_sub_;
};
HYFCQ_REGISTER_COMPONENT(Recorder, "test_aerial_recorder")

// ---- helpers

/// Hovering at `position` with level attitude and yaw 0; setpoint = the same position.
void script_hover(const Eigen::Vector3d& position, double true_hover_throttle) {
  g_script = Script{};
  g_script.true_hover_throttle = true_hover_throttle;
  g_script.setpoint.position_m(to_msg(position));
  g_script.setpoint.velocity_mps(to_msg(Eigen::Vector3d::Zero()));
  g_script.setpoint.acceleration_mps2(to_msg(Eigen::Vector3d::Zero()));
  g_script.setpoint.jerk_mps3(to_msg(Eigen::Vector3d::Zero()));
  g_script.setpoint.yaw_rad(0.0);
  g_script.setpoint.yaw_rate_radps(0.0);
  g_script.setpoint.hold(false);
  g_script.odometry.position_m(to_msg(position));
  g_script.odometry.orientation(to_msg(Eigen::Quaterniond::Identity()));
  g_script.odometry.velocity_mps(to_msg(Eigen::Vector3d::Zero()));
  g_script.odometry.angular_velocity_radps(to_msg(Eigen::Vector3d::Zero()));
  g_script.odometry.position_variance_m2({kNaN, kNaN, kNaN});  // NaN = unknown: allowed
}

std::unique_ptr<rt::Container> make_container(const std::string& tracker_params = "{}") {
  g_recorded.clear();
  return std::make_unique<rt::Container>(rt::parse_system(YAML::Load(R"(
executor: lockstep
components:
  - {name: script, plugin: test_aerial_script}
  - {name: aerial_tracker, plugin: aerial_tracker, params: )" + tracker_params + R"(}
  - {name: recorder, plugin: test_aerial_recorder}
)"),
                                                          "aerial_tracker_bus_test", "."));
}

void run_until_s(rt::Container& c, double t_s) {
  ASSERT_TRUE(c.lockstep()->run_until(static_cast<int64_t>(std::llround(t_s * 1e9))));
}

/// Counters of the latest status of the tracker.
std::map<std::string, uint64_t> latest_counters() {
  std::map<std::string, uint64_t> out;
  if (g_recorded.statuses.empty()) return out;
  const m::ComponentStatus& s = g_recorded.statuses.back();
  for (size_t i = 0; i < s.counter_names().size() && i < s.counter_values().size(); ++i) {
    out[s.counter_names()[i]] = s.counter_values()[i];
  }
  return out;
}

double max_abs_rate(const m::ActuatorCommand& c) {
  return to_eigen(c.body_rates_radps()).cwiseAbs().maxCoeff();
}

/// Commands received in (from_s, to_s].
std::vector<m::ActuatorCommand> commands_between(double from_s, double to_s) {
  std::vector<m::ActuatorCommand> out;
  for (const auto& [t, c] : g_recorded.commands) {
    if (t > from_s * 1e9 && t <= to_s * 1e9) out.push_back(c);
  }
  return out;
}

// ---- tests

TEST(AerialTrackerBus, HoverGivesTheHoverThrottleAndZeroRates) {
  script_hover({1.0, 2.0, 1.5}, 0.35);
  auto c = make_container("{hover_throttle_initial: 0.35}");
  run_until_s(*c, 2.0);
  ASSERT_EQ(g_recorded.commands.size(), 200u);  // 100 Hz
  for (const auto& [t, cmd] : g_recorded.commands) {
    EXPECT_EQ(cmd.source(), m::TRACKER_AERIAL);
    EXPECT_NEAR(cmd.throttle(), 0.35, 1e-3);
    EXPECT_LT(max_abs_rate(cmd), 1e-6);
  }
  const auto counters = latest_counters();
  EXPECT_EQ(counters.at("commands_published"), 200u);
  EXPECT_GT(counters.at("rls_updates"), 100u) << "RLS runs on IMU data while flying";
  EXPECT_EQ(counters.at("rejected_non_finite"), 0u);
  EXPECT_EQ(counters.at("stale_setpoint"), 0u);
  EXPECT_EQ(counters.at("stale_odometry"), 0u);
  EXPECT_EQ(g_recorded.statuses.back().level(), m::COMPONENT_LEVEL_OK);
}

TEST(AerialTrackerBus, ThrustEstimateConvergesAndResetsOnActivation) {
  script_hover({0.0, 0.0, 1.0}, 0.40);  // the guess 0.30 is wrong
  auto c = make_container();
  run_until_s(*c, 0.1);
  EXPECT_NEAR(g_recorded.commands.front().second.throttle(), 0.30, 1e-9);
  run_until_s(*c, 5.0);
  EXPECT_NEAR(g_recorded.commands.back().second.throttle(), 0.40, 0.01);

  g_script.tracker = m::TRACKER_GROUND;  // landed, crawling
  run_until_s(*c, 5.5);
  const size_t before = g_recorded.commands.size();
  EXPECT_TRUE(commands_between(5.02, 5.5).empty());
  g_script.tracker = m::TRACKER_AERIAL;  // take off again: estimate back to the guess
  run_until_s(*c, 5.6);
  ASSERT_GT(g_recorded.commands.size(), before);
  EXPECT_NEAR(g_recorded.commands[before].second.throttle(), 0.30, 1e-9);
}

TEST(AerialTrackerBus, InactiveTrackerPublishesNoCommandsAndDoesNotEstimate) {
  script_hover({0.0, 0.0, 0.0}, 0.5);
  g_script.tracker = m::TRACKER_GROUND;
  auto c = make_container();
  run_until_s(*c, 1.0);
  EXPECT_TRUE(g_recorded.commands.empty());
  const auto counters = latest_counters();
  EXPECT_EQ(counters.at("commands_published"), 0u);
  EXPECT_GE(counters.at("inactive_ticks"), 90u);
  EXPECT_EQ(counters.at("rls_updates"), 0u);
  EXPECT_EQ(g_recorded.statuses.back().message(), "inactive");
}

TEST(AerialTrackerBus, NonFiniteOdometryIsRejectedAndGivesTheSafeCommand) {
  script_hover({0.0, 0.0, 1.0}, 0.3);
  g_script.setpoint.position_m(to_msg(Eigen::Vector3d(0.5, 0.0, 1.0)));  // tracking: tilted
  auto c = make_container("{thrust_estimation: false}");
  run_until_s(*c, 0.5);
  ASSERT_GT(max_abs_rate(g_recorded.commands.back().second), 0.1);

  g_script.odometry.orientation().w(kNaN);
  const uint64_t before = g_script.odometries_published;
  run_until_s(*c, 1.0);
  const uint64_t nan_odometries = g_script.odometries_published - before;
  ASSERT_EQ(nan_odometries, 50u);
  for (const auto& [t, cmd] : g_recorded.commands) {
    EXPECT_TRUE(std::isfinite(cmd.throttle()) && is_finite(cmd.body_rates_radps()));
  }
  const auto blind = commands_between(0.61, 1.0);  // last good odometry at 0.5 s, limit 0.1 s
  ASSERT_GE(blind.size(), 35u);
  for (const auto& cmd : blind) {
    EXPECT_EQ(cmd.source(), m::TRACKER_AERIAL);
    EXPECT_DOUBLE_EQ(cmd.throttle(), 0.3);  // hover estimate (estimation off: the guess)
    EXPECT_EQ(max_abs_rate(cmd), 0.0);
  }
  const auto counters = latest_counters();  // status at 1.0 s
  EXPECT_EQ(counters.at("rejected_non_finite"), nan_odometries);
  EXPECT_GE(counters.at("stale_odometry"), 35u);
  EXPECT_EQ(g_recorded.statuses.back().level(), m::COMPONENT_LEVEL_ERROR);
}

TEST(AerialTrackerBus, StaleSetpointHoldsThePosition) {
  script_hover({0.0, 0.0, 1.0}, 0.3);
  g_script.setpoint.position_m(to_msg(Eigen::Vector3d(0.5, 0.3, 1.2)));
  auto c = make_container("{thrust_estimation: false}");
  run_until_s(*c, 0.5);
  ASSERT_GT(max_abs_rate(g_recorded.commands.back().second), 0.1);  // tracking away

  g_script.publish_setpoint = false;  // last setpoint stamped 0.5 s; vehicle (static) at origin
  run_until_s(*c, 1.0);
  const auto held = commands_between(0.71, 1.0);
  ASSERT_GE(held.size(), 25u);
  for (const auto& cmd : held) {  // hover where it is: level, hover throttle
    EXPECT_NEAR(cmd.throttle(), 0.3, 1e-9);
    EXPECT_LT(max_abs_rate(cmd), 1e-9);
  }
  EXPECT_GE(latest_counters().at("stale_setpoint"), 25u);
  EXPECT_EQ(g_recorded.statuses.back().level(), m::COMPONENT_LEVEL_WARN);

  // NaN setpoints are rejected (counted) and do not end the hold.
  g_script.publish_setpoint = true;
  g_script.setpoint.jerk_mps3().y(kNaN);
  run_until_s(*c, 1.5);
  EXPECT_EQ(latest_counters().at("rejected_non_finite"), 50u);
  for (const auto& cmd : commands_between(1.0, 1.5)) EXPECT_LT(max_abs_rate(cmd), 1e-9);
}

TEST(AerialTrackerBus, HoldFlagHoversAtTheSetpointPosition) {
  script_hover({0.0, 0.0, 1.0}, 0.3);
  g_script.setpoint.velocity_mps(to_msg(Eigen::Vector3d(3.0, 0.0, 0.0)));  // ignored on hold
  g_script.setpoint.acceleration_mps2(to_msg(Eigen::Vector3d(2.0, 0.0, 0.0)));
  g_script.setpoint.hold(true);
  auto c = make_container("{thrust_estimation: false}");
  run_until_s(*c, 0.5);
  ASSERT_GE(g_recorded.commands.size(), 45u);
  for (const auto& [t, cmd] : g_recorded.commands) {
    EXPECT_NEAR(cmd.throttle(), 0.3, 1e-9);
    EXPECT_LT(max_abs_rate(cmd), 1e-9);
  }
  EXPECT_GE(latest_counters().at("hold_ticks"), 45u);
}

TEST(AerialTrackerBus, ConfigFileHoldsEveryParameterWithItsDefault) {
  const char* source_dir = std::getenv("HYFCQ_SOURCE_DIR");
  ASSERT_NE(source_dir, nullptr) << "CTest sets HYFCQ_SOURCE_DIR";
  const std::string file = std::string(source_dir) + "/config/aerial_tracker.yaml";
  auto c = make_container("\"" + file + "\"");
  const YAML::Node yaml = YAML::LoadFile(file);
  const auto& declared = c->node("aerial_tracker")->params().declared();
  ASSERT_GE(declared.size(), 26u);
  for (const auto& d : declared) {
    EXPECT_TRUE(yaml[d.name]) << d.name << " is not written out in " << file;
    EXPECT_EQ(d.value_text, d.default_text) << d.name << " in " << file << " is not the default";
  }
}

TEST(AerialTrackerBus, BadParametersFailStartWithTheKeyNamed) {
  try {
    make_container("{position_gain_kp: [1.0, 2.0]}");
    FAIL() << "a 2-element gain vector was accepted";
  } catch (const rt::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("position_gain_kp"), std::string::npos) << e.what();
  }
  try {
    make_container("{hover_throttle_initial: 0.9}");  // above hover_throttle_max 0.8
    FAIL() << "inconsistent hover throttle bounds were accepted";
  } catch (const rt::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("hover_throttle_initial"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hyfcq::aerial_tracker
