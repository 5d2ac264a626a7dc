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
#include "hyfcq/common/tracker_bus_harness.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::aerial_tracker {
namespace {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;
using namespace hyfcq::tracker_bus;

constexpr double kG = 9.81;

// ---- scripted inputs

struct Script : TrackerScript<m::AerialSetpoint> {
  Script() { tracker = hyfcq_msgs::msg::TRACKER_AERIAL; }
  bool publish_imu{true};
  double true_hover_throttle{0.3};  ///< IMU a_z = g / true_hover_throttle * last throttle
  /// A vertical plant on the ground at z = 0 (odometry z, v_z follow the last throttle; the
  /// IMU reads +g while the ground carries the vehicle), and a setpoint that says
  /// liftoff_spool until z ≥ 0.05 m (as the mode manager does).
  bool vertical_plant{false};
  bool tethered{false};  ///< the ground never lets go
  double plant_z_m{0.0};
  double plant_vz_mps{0.0};
};
Script g_script;

/// The tracker's inputs and an IMU whose body-z specific force follows the last command.
class ScriptPublisher final : public ScriptPublisherBase<m::AerialSetpoint> {
 public:
  explicit ScriptPublisher(rt::Node& node)
      : ScriptPublisherBase(node, rt::topics::kAerialSetpoint, g_script),
        imu_pub_(node.create_publisher(rt::topics::kImu)) {}

  /// One 10 ms step of the vertical plant (explicit Euler in 1 ms steps).
  static void step_plant() {
    const double u = std::max(g_recorded.last_throttle, 0.0);
    const double acc = kG / g_script.true_hover_throttle * u - kG;
    for (int i = 0; i < 10; ++i) {
      if (g_script.plant_z_m <= 0.0 && (g_script.tethered || acc <= 0.0)) {
        g_script.plant_z_m = 0.0;
        g_script.plant_vz_mps = 0.0;
        continue;
      }
      g_script.plant_vz_mps += acc * 1e-3;
      g_script.plant_z_m += g_script.plant_vz_mps * 1e-3;
    }
  }

 private:
  void shape(m::AerialSetpoint& setpoint, int64_t /*now_ns*/) override {
    if (!g_script.vertical_plant) return;
    step_plant();
    g_script.odometry.position_m(to_msg(Eigen::Vector3d(0.0, 0.0, g_script.plant_z_m)));
    g_script.odometry.velocity_mps(to_msg(Eigen::Vector3d(0.0, 0.0, g_script.plant_vz_mps)));
    setpoint.liftoff_spool(g_script.plant_z_m < 0.05);
  }

  void publish_more(int64_t now_ns) override {
    if (!g_script.publish_imu) return;
    // A vehicle whose thrust map is g / true_hover_throttle per unit throttle.
    const double u = g_recorded.last_throttle >= 0.0 ? g_recorded.last_throttle
                                                     : g_script.true_hover_throttle;
    const bool carried = g_script.vertical_plant && g_script.plant_z_m <= 0.0;
    m::Imu imu;
    imu.header().stamp_ns(now_ns);
    imu.header().frame_id("body");
    imu.angular_velocity_radps(to_msg(Eigen::Vector3d::Zero()));
    imu.linear_acceleration_mps2(
        to_msg(Eigen::Vector3d(0.0, 0.0, carried ? kG : kG / g_script.true_hover_throttle * u)));
    imu_pub_.publish(imu);
  }

  rt::Publisher<m::Imu> imu_pub_;
};

const Bus kBus{"aerial_tracker", &rt::topics::kAerialCommand, script_factory<ScriptPublisher>()};

std::unique_ptr<rt::Container> make_container(const std::string& tracker_params = "{}") {
  return tracker_bus::make_container(kBus, tracker_params);
}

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

double max_abs_rate(const m::ActuatorCommand& c) {
  return to_eigen(c.body_rates_radps()).cwiseAbs().maxCoeff();
}

// ---- tests

TEST(AerialTrackerBus, HoverGivesTheHoverThrottleAndZeroRates) {
  script_hover({1.0, 2.0, 1.5}, 0.35);
  auto c = make_container("{hover_throttle_initial: 0.35}");
  run_until_s(*c, 2.0);
  ASSERT_EQ(g_recorded.commands.size(), 200u);  // 100 Hz
  for (const auto& [t, cmd] : g_recorded.commands) {
    EXPECT_EQ(cmd.source(), hyfcq_msgs::msg::TRACKER_AERIAL);
    EXPECT_NEAR(cmd.throttle(), 0.35, 1e-3);
    EXPECT_LT(max_abs_rate(cmd), 1e-6);
  }
  const auto counters = latest_counters();
  EXPECT_EQ(counters.at("commands_published"), 200u);
  EXPECT_GT(counters.at("rls_updates"), 100u) << "RLS runs on IMU data while flying";
  EXPECT_EQ(counters.at("rejected_non_finite"), 0u);
  EXPECT_EQ(counters.at("stale_setpoint"), 0u);
  EXPECT_EQ(counters.at("stale_odometry"), 0u);
  EXPECT_EQ(g_recorded.statuses.back().level(), hyfcq_msgs::msg::COMPONENT_LEVEL_OK);
}

TEST(AerialTrackerBus, ThrustEstimateConvergesAndIsKeptOnReactivation) {
  script_hover({0.0, 0.0, 1.0}, 0.40);  // the guess 0.30 is wrong
  auto c = make_container();
  run_until_s(*c, 0.1);
  EXPECT_NEAR(g_recorded.commands.front().second.throttle(), 0.30, 1e-9);
  run_until_s(*c, 5.0);
  EXPECT_NEAR(g_recorded.commands.back().second.throttle(), 0.40, 0.01);

  g_script.tracker = 0;  // a restarted mode manager: no tracker for a moment (issue 14,
  run_until_s(*c, 5.5);  // seed 4242 r038: the reset to the guess sank the vehicle 0.6 m)
  const size_t before = g_recorded.commands.size();
  EXPECT_TRUE(commands_between(5.02, 5.5).empty());
  g_script.tracker = 2;  // active again in the air: the learned estimate, not the guess
  run_until_s(*c, 5.6);
  ASSERT_GT(g_recorded.commands.size(), before);
  EXPECT_NEAR(g_recorded.commands[before].second.throttle(), 0.40, 0.01);
}

TEST(AerialTrackerBus, InactiveTrackerPublishesNoCommandsAndDoesNotEstimate) {
  script_hover({0.0, 0.0, 0.0}, 0.5);
  g_script.tracker = 1;  // ground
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
    EXPECT_EQ(cmd.source(), hyfcq_msgs::msg::TRACKER_AERIAL);
    EXPECT_DOUBLE_EQ(cmd.throttle(), 0.3);  // hover estimate (estimation off: the guess)
    EXPECT_EQ(max_abs_rate(cmd), 0.0);
  }
  const auto counters = latest_counters();  // status at 1.0 s
  EXPECT_EQ(counters.at("rejected_non_finite"), nan_odometries);
  EXPECT_GE(counters.at("stale_odometry"), 35u);
  EXPECT_EQ(g_recorded.statuses.back().level(), hyfcq_msgs::msg::COMPONENT_LEVEL_ERROR);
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
  EXPECT_EQ(g_recorded.statuses.back().level(), hyfcq_msgs::msg::COMPONENT_LEVEL_WARN);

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

/// The hover throttle in the tracker's status text ("... (hover throttle 0.451234)").
double status_hover_throttle() {
  const std::string& text = g_recorded.statuses.back().message();
  const size_t at = text.find("hover throttle ");
  if (at == std::string::npos) return kNaN;
  return std::strtod(text.c_str() + at + 15, nullptr);
}

// Issue 14 (seed 7 r037): a take-off from the ground with a hover throttle (0.45) far above
// the guess (0.30). The spool raises the throttle at 0.1/s from 0.7 x 0.30, the vehicle lifts
// near 0.45, and the thrust map restarts from the measured value.
TEST(AerialTrackerBus, LiftoffSpoolMeasuresTheHoverThrottleOnTheWayUp) {
  script_hover({0.0, 0.0, 0.0}, 0.45);
  g_script.vertical_plant = true;
  g_script.setpoint.position_m(to_msg(Eigen::Vector3d(0.0, 0.0, 0.1)));
  auto c = make_container();
  run_until_s(*c, 1.0);
  ASSERT_FALSE(g_recorded.commands.empty());
  EXPECT_NEAR(g_recorded.commands.front().second.throttle(), 0.21, 0.002);
  EXPECT_NEAR(g_recorded.commands.back().second.throttle(), 0.21 + 0.1 * 1.0, 0.01);
  EXPECT_NE(g_recorded.statuses.back().message().find("lift-off spool"), std::string::npos)
      << g_recorded.statuses.back().message();
  EXPECT_DOUBLE_EQ(g_script.plant_z_m, 0.0) << "still on the ground at 0.31";
  double previous = 0.0;
  for (const auto& [t, cmd] : g_recorded.commands) {
    EXPECT_GE(cmd.throttle(), previous - 1e-12) << "the spool only rises";
    previous = cmd.throttle();
  }
  run_until_s(*c, 6.0);
  EXPECT_GT(g_script.plant_z_m, 0.05) << "lifted";
  EXPECT_LT(std::abs(g_script.plant_vz_mps), 0.3) << "no overspeed";
  EXPECT_NEAR(status_hover_throttle(), 0.45, 0.02) << g_recorded.statuses.back().message();
  EXPECT_EQ(latest_counters().at("liftoff_spools"), 1u);
  EXPECT_EQ(latest_counters().at("liftoff_spool_failures"), 0u);
}

TEST(AerialTrackerBus, LiftoffSpoolWithoutLiftOffEndsAtZeroThrottle) {
  script_hover({0.0, 0.0, 0.0}, 0.45);
  g_script.vertical_plant = true;
  g_script.tethered = true;
  auto c = make_container();
  run_until_s(*c, 7.0);  // (0.8 - 0.21) / 0.1 = 5.9 s of ramp
  ASSERT_FALSE(g_recorded.commands.empty());
  for (const auto& cmd : commands_between(6.0, 7.0)) EXPECT_EQ(cmd.throttle(), 0.0);
  EXPECT_EQ(g_recorded.statuses.back().level(), hyfcq_msgs::msg::COMPONENT_LEVEL_ERROR);
  EXPECT_EQ(latest_counters().at("liftoff_spool_failures"), 1u);
}

TEST(AerialTrackerBus, LiftoffSpoolOffUsesTheGuess) {
  script_hover({0.0, 0.0, 0.0}, 0.45);
  g_script.vertical_plant = true;
  auto c = make_container("{liftoff_spool: false}");
  run_until_s(*c, 1.5);
  ASSERT_FALSE(g_recorded.commands.empty());
  EXPECT_NEAR(g_recorded.commands.front().second.throttle(), 0.30, 1e-3);
  ASSERT_FALSE(g_recorded.statuses.empty());
  EXPECT_EQ(latest_counters().at("liftoff_spools"), 0u);
}

TEST(AerialTrackerBus, ConfigFileHoldsEveryParameterWithItsDefault) {
  expect_config_file_holds_every_default(kBus, 34);
}

TEST(AerialTrackerBus, BadParametersFailStartWithTheKeyNamed) {
  expect_start_fails_naming(kBus, "{position_gain_kp: [1.0, 2.0]}", "position_gain_kp",
                            "a 2-element gain vector was accepted");
  // hover_throttle_initial above hover_throttle_max 0.8:
  expect_start_fails_naming(kBus, "{hover_throttle_initial: 0.9}", "hover_throttle_initial",
                            "inconsistent hover throttle bounds were accepted");
}

}  // namespace
}  // namespace hyfcq::aerial_tracker
