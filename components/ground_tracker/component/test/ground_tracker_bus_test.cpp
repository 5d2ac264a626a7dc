// Bus tests of the ground_tracker component: a scripted publisher and a recorder component
// around the real plugin, composed in a lockstep Container (simulated time; run by CTest inside
// a private network namespace).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/common/tracker_bus_harness.hpp"
#include "hyfcq/ground_tracker/ground_controller.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::ground_tracker {
namespace {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;
namespace gc = hyfcq::ground_tracker;
using namespace hyfcq::tracker_bus;

// ---- scripted inputs

struct Script : TrackerScript<m::GroundSetpoint> {
  Script() { tracker = hyfcq_msgs::msg::TRACKER_GROUND; }
  double setpoint_yaw_rate_radps{0.0};  ///< the published yaw advances at this rate
};
Script g_script;

class ScriptPublisher final : public ScriptPublisherBase<m::GroundSetpoint> {
 public:
  explicit ScriptPublisher(rt::Node& node)
      : ScriptPublisherBase(node, rt::topics::kGroundSetpoint, g_script) {}

 private:
  void shape(m::GroundSetpoint& sp, int64_t now_ns) override {
    sp.yaw_rad(sp.yaw_rad() + g_script.setpoint_yaw_rate_radps * now_ns * 1e-9);
  }
};

const Bus kBus{"ground_tracker", &rt::topics::kGroundCommand, script_factory<ScriptPublisher>()};

std::unique_ptr<rt::Container> make_container(const std::string& tracker_params = "{}") {
  return tracker_bus::make_container(kBus, tracker_params);
}

// ---- helpers

m::Quaternion yaw_quaternion(double yaw_rad) {
  return to_msg(Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ())));
}

/// A setpoint ahead and to the left of an odometry at the origin (nothing saturates).
void script_known_error() {
  g_script = Script{};
  g_script.setpoint.position_m(to_msg(Eigen::Vector3d(0.30, 0.10, 0.0)));
  g_script.setpoint.velocity_mps(to_msg(Eigen::Vector3d(0.40, 0.0, 0.0)));
  g_script.setpoint.yaw_rad(0.2);
  g_script.setpoint.hold(false);
  g_script.odometry.position_m(to_msg(Eigen::Vector3d(0.0, 0.0, 0.0)));
  g_script.odometry.orientation(yaw_quaternion(0.1));
  g_script.odometry.velocity_mps(to_msg(Eigen::Vector3d(0.2, 0.0, 0.0)));
  g_script.odometry.angular_velocity_radps(to_msg(Eigen::Vector3d::Zero()));
  g_script.odometry.position_variance_m2({kNaN, kNaN, kNaN});  // NaN = unknown: allowed
}

/// The law's command for g_script with `config`.
gc::Command expected_command(const gc::Config& config) {
  gc::Setpoint sp;
  sp.position_m = to_eigen(g_script.setpoint.position_m());
  sp.velocity_mps = to_eigen(g_script.setpoint.velocity_mps());
  sp.yaw_rad = g_script.setpoint.yaw_rad();
  gc::State state;
  state.position_m = to_eigen(g_script.odometry.position_m());
  state.velocity_mps = to_eigen(g_script.odometry.velocity_mps());
  state.yaw_rad = 0.1;
  return gc::GroundController(config).compute(sp, state);
}

bool is_zero(const m::ActuatorCommand& c) {
  return c.throttle() == 0.0 && c.body_rates_radps().x() == 0.0 &&
         c.body_rates_radps().y() == 0.0 && c.body_rates_radps().z() == 0.0;
}

// ---- tests

TEST(GroundTrackerBus, KnownErrorGivesThePureLawCommand) {
  script_known_error();
  auto c = make_container("{mode: paper, k_y: 1.5, k_thr: 1.2, rate_hz: 50}");
  run_until_s(*c, 1.0);

  gc::Config config;
  config.yaw_gain_k_y = 1.5;
  config.throttle_gain_k_thr = 1.2;
  const gc::Command expected = expected_command(config);
  ASSERT_EQ(expected.status, gc::Status::kOk);
  // The case is not trivial: both outputs are non-zero and unsaturated.
  ASSERT_GT(expected.throttle, 0.05);
  ASSERT_LT(expected.throttle, 0.2);
  ASSERT_GT(std::abs(expected.body_rates_radps.z()), 0.1);
  ASSERT_FALSE(expected.yaw_rate_saturated);

  // 50 Hz for 1 s; inputs published at 10 ms arrive before the first tick at 20 ms.
  ASSERT_EQ(g_recorded.commands.size(), 50u);
  const auto tracking = commands_between(0.0, 1.0);
  ASSERT_FALSE(tracking.empty());
  for (const auto& cmd : tracking) {
    EXPECT_EQ(cmd.source(), hyfcq_msgs::msg::TRACKER_GROUND);
    EXPECT_NEAR(cmd.throttle(), expected.throttle, 1e-12);
    EXPECT_LE(cmd.throttle(), 0.2);
    EXPECT_EQ(cmd.body_rates_radps().x(), 0.0);
    EXPECT_EQ(cmd.body_rates_radps().y(), 0.0);
    EXPECT_NEAR(cmd.body_rates_radps().z(), expected.body_rates_radps.z(), 1e-12);
  }
  const auto counters = latest_counters();
  // Lockstep order at 1.0 s: script tick, its deliveries, control tick, then status.
  EXPECT_EQ(counters.at("commands_published"), g_recorded.commands.size());
  EXPECT_EQ(counters.at("stale_setpoint"), 0u);
  EXPECT_EQ(counters.at("rejected_non_finite"), 0u);
  EXPECT_EQ(counters.at("stale_odometry"), 0u);
  EXPECT_EQ(g_recorded.statuses.back().level(), hyfcq_msgs::msg::COMPONENT_LEVEL_OK);
}

TEST(GroundTrackerBus, ThrottleNeverExceedsTheCap) {
  script_known_error();
  g_script.setpoint.position_m(to_msg(Eigen::Vector3d(5.0, 0.0, 0.0)));  // far ahead
  g_script.setpoint.velocity_mps(to_msg(Eigen::Vector3d(1.5, 0.0, 0.0)));
  g_script.setpoint.yaw_rad(0.1);
  auto c = make_container("{throttle_max: 0.15}");
  run_until_s(*c, 0.5);
  const auto tracking = commands_between(0.05, 0.5);
  ASSERT_FALSE(tracking.empty());
  for (const auto& cmd : tracking) EXPECT_DOUBLE_EQ(cmd.throttle(), 0.15);
}

TEST(GroundTrackerBus, InactiveTrackerPublishesNoCommands) {
  script_known_error();
  g_script.tracker = 0;  // none
  auto c = make_container();
  run_until_s(*c, 0.5);
  g_script.tracker = 2;  // aerial
  run_until_s(*c, 1.0);
  EXPECT_TRUE(g_recorded.commands.empty());
  auto counters = latest_counters();
  EXPECT_EQ(counters.at("commands_published"), 0u);
  EXPECT_GE(counters.at("inactive_ticks"), 90u);  // 100 Hz for ~1 s
  EXPECT_EQ(g_recorded.statuses.back().message(), "inactive");

  g_script.tracker = 1;  // ground: commands start
  run_until_s(*c, 1.5);
  EXPECT_GE(g_recorded.commands.size(), 45u);
  for (const auto& [t, cmd] : g_recorded.commands) EXPECT_GT(t, 1'000 * kMs);
}

TEST(GroundTrackerBus, StaleSetpointGivesZeroCommand) {
  script_known_error();
  auto c = make_container();
  run_until_s(*c, 0.5);
  ASSERT_FALSE(g_recorded.commands.empty());
  EXPECT_GT(g_recorded.commands.back().second.throttle(), 0.0);
  EXPECT_EQ(latest_counters().at("stale_setpoint"), 0u);

  g_script.publish_setpoint = false;  // last setpoint stamped 0.5 s
  run_until_s(*c, 1.0);
  for (const auto& cmd : commands_between(0.5, 0.7)) EXPECT_FALSE(is_zero(cmd));  // still fresh
  const auto stale = commands_between(0.71, 1.0);
  ASSERT_GE(stale.size(), 25u);
  for (const auto& cmd : stale) {
    EXPECT_TRUE(is_zero(cmd)) << cmd.throttle() << " " << cmd.body_rates_radps().z();
    EXPECT_EQ(cmd.source(), hyfcq_msgs::msg::TRACKER_GROUND);
  }
  EXPECT_GE(latest_counters().at("stale_setpoint"), 25u);
  EXPECT_EQ(g_recorded.statuses.back().level(), hyfcq_msgs::msg::COMPONENT_LEVEL_WARN);

  g_script.publish_setpoint = true;  // recovers
  run_until_s(*c, 1.2);
  for (const auto& cmd : commands_between(1.02, 1.2)) EXPECT_FALSE(is_zero(cmd));
}

TEST(GroundTrackerBus, StaleOdometryGivesZeroCommand) {
  script_known_error();
  auto c = make_container();
  run_until_s(*c, 0.5);
  g_script.publish_odometry = false;  // last odometry stamped 0.5 s
  run_until_s(*c, 1.0);
  for (const auto& cmd : commands_between(0.5, 0.6)) EXPECT_FALSE(is_zero(cmd));
  const auto stale = commands_between(0.61, 1.0);
  ASSERT_GE(stale.size(), 35u);
  for (const auto& cmd : stale) EXPECT_TRUE(is_zero(cmd));
  const auto counters = latest_counters();
  EXPECT_GE(counters.at("stale_odometry"), 35u);
  EXPECT_EQ(counters.at("stale_setpoint"), 0u);
}

TEST(GroundTrackerBus, NonFiniteInputsAreRejectedAndCounted) {
  script_known_error();
  auto c = make_container();
  run_until_s(*c, 0.5);
  ASSERT_EQ(latest_counters().at("rejected_non_finite"), 0u);

  // NaN odometry: rejected, the last good one ages out → zero command.
  const m::Odometry good_odometry = g_script.odometry;
  g_script.odometry.position_m().x(kNaN);
  const uint64_t before = g_script.odometries_published;
  run_until_s(*c, 1.0);
  const uint64_t nan_odometries = g_script.odometries_published - before;
  ASSERT_EQ(nan_odometries, 50u);
  g_script.odometry = good_odometry;
  run_until_s(*c, 1.2);
  for (const auto& [t, cmd] : g_recorded.commands) {
    EXPECT_TRUE(std::isfinite(cmd.throttle()) && is_finite(cmd.body_rates_radps()));
  }
  const auto blind = commands_between(0.61, 1.0);
  ASSERT_GE(blind.size(), 35u);
  for (const auto& cmd : blind) EXPECT_TRUE(is_zero(cmd));
  auto counters = latest_counters();  // status at 1.0 s counts every NaN sample
  EXPECT_EQ(counters.at("rejected_non_finite"), nan_odometries);
  EXPECT_GE(counters.at("stale_odometry"), 35u);
  for (const auto& cmd : commands_between(1.02, 1.2)) EXPECT_FALSE(is_zero(cmd));  // recovered

  // A setpoint with an infinite yaw and a quaternion of zero norm are rejected too.
  g_script.setpoint.yaw_rad(std::numeric_limits<double>::infinity());
  g_script.odometry.orientation(m::Quaternion{});  // (0, 0, 0, 0)
  run_until_s(*c, 1.5);
  counters = latest_counters();  // status at 1.5 s
  EXPECT_EQ(counters.at("rejected_non_finite"), nan_odometries + 2 * 30u);
}

TEST(GroundTrackerBus, HoldFlagGivesZeroCommand) {
  script_known_error();
  g_script.setpoint.hold(true);
  auto c = make_container();
  run_until_s(*c, 0.5);
  ASSERT_GE(g_recorded.commands.size(), 45u);
  for (const auto& [t, cmd] : g_recorded.commands) EXPECT_TRUE(is_zero(cmd));
  EXPECT_GE(latest_counters().at("hold_ticks"), 40u);
}

TEST(GroundTrackerBus, ConfigFileHoldsEveryParameterWithItsDefault) {
  expect_config_file_holds_every_default(kBus, 19);
}

TEST(GroundTrackerBus, BadParametersFailStartWithTheKeyNamed) {
  expect_start_fails_naming(kBus, "{throttle_max: 0.5}", "throttle_max",
                            "throttle_max above the crawl cap was accepted");
  // position_error_threshold_m below the 0.02 m deadband:
  expect_start_fails_naming(kBus, "{position_error_threshold_m: 0.01}",
                            "position_error_threshold_m",
                            "inconsistent weight schedule was accepted");
  EXPECT_THROW(make_container("{k_yy: 1.0}"), rt::ParameterError);  // unknown key
}

TEST(GroundTrackerBus, ImprovedModeAddsTheReferenceYawRate) {
  script_known_error();
  g_script.setpoint_yaw_rate_radps = 0.5;  // the reference turns at 0.5 rad/s
  // Only the feed-forward: the map is fixed and the pose is not predicted, so the command is
  // the law's with psi_dot_ff = 0.5 (the low-pass has long settled after 1 s).
  auto c = make_container(
      "{mode: improved, estimate_speed_map: false, predict_latency: false, k_y: 1.5}");
  run_until_s(*c, 1.0);
  gc::Config config;
  config.yaw_gain_k_y = 1.5;
  gc::Setpoint sp;
  sp.position_m = to_eigen(g_script.setpoint.position_m());
  sp.velocity_mps = to_eigen(g_script.setpoint.velocity_mps());
  sp.yaw_rad = g_script.setpoint.yaw_rad() + 0.5 * 1.0;  // as published at 1.0 s
  gc::State state;
  state.position_m = to_eigen(g_script.odometry.position_m());
  state.velocity_mps = to_eigen(g_script.odometry.velocity_mps());
  state.yaw_rad = 0.1;
  gc::Adaptation adaptation;
  adaptation.yaw_rate_feedforward_radps = 0.5;
  const gc::Command expected = gc::GroundController(config).compute(sp, state, adaptation);
  const gc::Command paper = gc::GroundController(config).compute(sp, state);
  ASSERT_FALSE(expected.yaw_rate_saturated);
  ASSERT_GT(std::abs(expected.body_rates_radps.z() - paper.body_rates_radps.z()), 0.4);
  ASSERT_FALSE(g_recorded.commands.empty());
  const m::ActuatorCommand& last = g_recorded.commands.back().second;
  EXPECT_NEAR(last.body_rates_radps().z(), expected.body_rates_radps.z(), 1e-6);
  EXPECT_NEAR(last.throttle(), expected.throttle, 1e-12);
  ASSERT_FALSE(g_recorded.statuses.empty());
  EXPECT_NE(g_recorded.statuses.back().message().find("improved law"), std::string::npos)
      << g_recorded.statuses.back().message();
}

TEST(GroundTrackerBus, ImprovedModeFeedsMeasuredSpeedsToTheCrawlMap) {
  script_known_error();
  // The odometry says the robot moves at 0.6 m/s along its heading while the law commands
  // about 1 m/s worth of throttle: the identified slope a must fall below the paper's 6.838.
  g_script.odometry.velocity_mps(to_msg(Eigen::Vector3d(0.6 * std::cos(0.1), 0.6 * std::sin(0.1), 0.0)));
  auto c = make_container("{predict_latency: false, yaw_rate_feedforward: false}");
  run_until_s(*c, 2.0);
  const auto counters = latest_counters();
  EXPECT_GT(counters.at("speed_map_used"), 50u);
  EXPECT_EQ(counters.at("rejected_non_finite"), 0u);
  const std::string message = g_recorded.statuses.back().message();
  const auto at = message.find("crawl map a ");
  ASSERT_NE(at, std::string::npos) << message;
  const double slope = std::stod(message.substr(at + 12));
  EXPECT_LT(slope, 6.5) << message;
  EXPECT_GE(slope, 3.0) << "bounded by speed_map_min_mps";
  for (const auto& cmd : commands_between(0.0, 2.0)) {
    EXPECT_GE(cmd.throttle(), 0.0);
    EXPECT_LE(cmd.throttle(), 0.2);
  }
}

TEST(GroundTrackerBus, PaperModeIgnoresTheImprovedParameters) {
  script_known_error();
  g_script.setpoint_yaw_rate_radps = 0.5;
  auto c = make_container("{mode: paper, speed_lead_time_s: 0.5, extra_prediction_s: 0.1}");
  run_until_s(*c, 1.0);
  gc::Setpoint sp;
  sp.position_m = to_eigen(g_script.setpoint.position_m());
  sp.velocity_mps = to_eigen(g_script.setpoint.velocity_mps());
  sp.yaw_rad = g_script.setpoint.yaw_rad() + 0.5 * 1.0;
  gc::State state;
  state.position_m = to_eigen(g_script.odometry.position_m());
  state.velocity_mps = to_eigen(g_script.odometry.velocity_mps());
  state.yaw_rad = 0.1;
  const gc::Command expected = gc::GroundController(gc::Config{}).compute(sp, state);
  const m::ActuatorCommand& last = g_recorded.commands.back().second;
  EXPECT_NEAR(last.body_rates_radps().z(), expected.body_rates_radps.z(), 1e-12);
  EXPECT_NEAR(last.throttle(), expected.throttle, 1e-12);
  EXPECT_EQ(latest_counters().at("speed_map_used"), 0u);
  EXPECT_NE(g_recorded.statuses.back().message().find("paper law"), std::string::npos);
}

TEST(GroundTrackerBus, BadModeFailsStartNamingTheKeyAndTheChoices) {
  try {
    make_container("{mode: fancy}");
    FAIL() << "mode 'fancy' was accepted";
  } catch (const rt::ParameterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("mode"), std::string::npos) << what;
    EXPECT_NE(what.find("paper"), std::string::npos) << what;
    EXPECT_NE(what.find("improved"), std::string::npos) << what;
  }
  try {
    make_container("{speed_map_min_mps: 8.0}");  // above the 6.838 prior
    FAIL() << "crawl map bounds that exclude the prior were accepted";
  } catch (const rt::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("speed_map_min_mps"), std::string::npos)
        << e.what();
  }
  try {
    make_container("{speed_map_forgetting_factor: 0.2}");
    FAIL() << "out-of-range forgetting factor was accepted";
  } catch (const rt::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("speed_map_forgetting_factor"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hyfcq::ground_tracker
