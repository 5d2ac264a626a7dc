// Bus tests of actuator_bridge + vehicle_sim composed in a lockstep container on
// config/scenarios/open_floor.yaml, driven by a scripted tracker component. Runs inside a
// private network namespace (NETNS). Everything runs on the test thread (lockstep executor), so
// the script and the recordings need no locks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <sstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/px4/px4_types.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/runtime/topic_namespace.hpp"
#include "hyfcq/topics/topics.hpp"
#include "support/bus_component.hpp"

namespace hyfcq {
namespace {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;

// ---- the scripted tracker: what to send, and what was seen

struct Script {
  uint8_t active_tracker{m::TRACKER_GROUND};  ///< published on active_tracker every tick
  bool send{false};                 ///< publish a command every tick (50 Hz)
  bool aerial{false};               ///< on aerial_command instead of ground_command
  double throttle{0.0};
  Eigen::Vector3d rates_flu_radps{Eigen::Vector3d::Zero()};
  std::optional<uint8_t> morph_target;  ///< published once when set
  std::optional<double> z_target_m;     ///< aerial: throttle from a PD on the true height

  std::vector<double> vehicle_commands_s;  ///< sim time of every fmu/in/vehicle_command
  std::vector<px4_msgs::msg::VehicleCommand> vehicle_commands;
  uint64_t px4_status_count{0};

  std::vector<m::SimStatus> sim;
  std::vector<m::Odometry> odometry;
  std::optional<m::BridgeStatus> bridge;
  std::optional<m::AutopilotState> autopilot;
  std::optional<m::MorphState> morph;
  uint64_t imu_count{0};
  std::optional<m::Imu> imu;
};
Script g;

class ScriptedTracker final : public testing::BusComponent {
 public:
  explicit ScriptedTracker(rt::Node& node) : BusComponent(node) {
    advertise(rt::topics::kActiveTracker, rt::topics::kGroundCommand, rt::topics::kAerialCommand,
              rt::topics::kMorphCommand);
    subscribe(rt::topics::kSimStatus, [](const m::SimStatus& s) { g.sim.push_back(s); });
    subscribe(rt::topics::kOdometry, [](const m::Odometry& o) { g.odometry.push_back(o); });
    subscribe(rt::topics::kBridgeStatus, [](const m::BridgeStatus& b) { g.bridge = b; });
    subscribe(rt::topics::kAutopilotState, [](const m::AutopilotState& a) { g.autopilot = a; });
    subscribe(rt::topics::kMorphState, [](const m::MorphState& s) { g.morph = s; });
    subscribe(rt::topics::kImu, [](const m::Imu& i) {
      ++g.imu_count;
      g.imu = i;
    });
    subscribe(rt::topics::kPx4VehicleCommand, [this](const px4_msgs::msg::VehicleCommand& c) {
      g.vehicle_commands_s.push_back(now_ns() * 1e-9);
      g.vehicle_commands.push_back(c);
    });
    subscribe(rt::topics::kPx4Status,
              [](const px4_msgs::msg::VehicleStatus&) { ++g.px4_status_count; });
    every(20 * rt::kNsPerMs, [this] { tick(); });
  }

 private:
  void tick() {
    m::ActiveTracker a;
    a.header().stamp_ns(now_ns());
    a.tracker(g.active_tracker);
    publish(rt::topics::kActiveTracker, a);
    if (g.morph_target && g.morph_target != sent_morph_) {
      m::MorphCommand mc;
      mc.header().stamp_ns(now_ns());
      mc.target(*g.morph_target);
      publish(rt::topics::kMorphCommand, mc);
      sent_morph_ = g.morph_target;
    }
    if (!g.send) return;
    double throttle = g.throttle;
    if (g.aerial && g.z_target_m && !g.sim.empty()) {
      const m::SimStatus& s = g.sim.back();
      const double e = *g.z_target_m - s.true_position_m().z();
      throttle = std::clamp(0.45 + 0.25 * e - 0.25 * s.true_velocity_mps().z(), 0.2, 0.7);
    }
    m::ActuatorCommand c;
    c.header().stamp_ns(now_ns());
    c.source(g.aerial ? m::TRACKER_AERIAL : m::TRACKER_GROUND);
    c.throttle(throttle);
    c.body_rates_radps(to_msg(g.rates_flu_radps));
    publish(g.aerial ? rt::topics::kAerialCommand : rt::topics::kGroundCommand, c);
  }

  std::optional<uint8_t> sent_morph_;
};
HYFCQ_REGISTER_COMPONENT(ScriptedTracker, "test_scripted_tracker")

// ---- the rig

std::string source_dir() {
  if (const char* dir = std::getenv("HYFCQ_SOURCE_DIR")) return dir;
  return HYFCQ_TEST_SOURCE_DIR;
}

/// What a rig composes besides the scripted tracker.
struct RigOptions {
  bool with_sim{true};
  bool with_bridge{true};
  YAML::Node bridge_overrides;  ///< keys replacing config/actuator_bridge.yaml values
  YAML::Node sim_overrides;     ///< keys replacing config/vehicle_sim.yaml values
  YAML::Node check_params;      ///< set: also run px4_check with these parameters
  std::string extra_plugin;     ///< set: also run this plugin (named "extra")
};

/// vehicle_sim (config/vehicle_sim.yaml, scenario open_floor) + actuator_bridge
/// (config/actuator_bridge.yaml) + the scripted tracker, lockstep.
class Rig {
 public:
  explicit Rig(RigOptions options = {}) {
    g = Script{};
    const std::string src = source_dir();
    YAML::Node sim_params = YAML::LoadFile(src + "/config/vehicle_sim.yaml");
    sim_params["scenario_file"] = src + "/config/scenarios/open_floor.yaml";
    for (const auto& kv : options.sim_overrides) sim_params[kv.first.as<std::string>()] = kv.second;
    YAML::Node bridge_params = YAML::LoadFile(src + "/config/actuator_bridge.yaml");
    for (const auto& kv : options.bridge_overrides) {
      bridge_params[kv.first.as<std::string>()] = kv.second;
    }
    YAML::Node root;
    root["executor"] = "lockstep";
    root["name"] = "bridge_sim_bus_test";
    YAML::Node sim;
    sim["name"] = "vehicle_sim";
    sim["plugin"] = "vehicle_sim";
    sim["params"] = sim_params;
    YAML::Node bridge;
    bridge["name"] = "actuator_bridge";
    bridge["plugin"] = "actuator_bridge";
    bridge["params"] = bridge_params;
    YAML::Node tracker;
    tracker["name"] = "tracker";
    tracker["plugin"] = "test_scripted_tracker";
    if (!options.extra_plugin.empty()) {
      YAML::Node extra;
      extra["name"] = "extra";
      extra["plugin"] = options.extra_plugin;
      root["components"].push_back(extra);
    }
    if (options.with_sim) root["components"].push_back(sim);
    if (options.with_bridge) root["components"].push_back(bridge);
    root["components"].push_back(tracker);
    if (options.check_params.IsMap()) {
      YAML::Node check;
      check["name"] = "px4_check";
      check["plugin"] = "px4_check";
      check["params"] = options.check_params;
      root["components"].push_back(check);
    }
    container_ = std::make_unique<rt::Container>(rt::parse_system(root, "bridge_sim_bus_test", src));
  }

  /// Advances simulated time by `seconds`.
  void run_for(double seconds) {
    auto* ls = container_->lockstep();
    ASSERT_NE(ls, nullptr);
    ls->run_until(ls->now_ns() + static_cast<int64_t>(std::llround(seconds * 1e9)));
  }
  double now_s() const { return container_->lockstep()->now_ns() * 1e-9; }
  rt::Node& node(const std::string& name) { return *container_->node(name); }

  /// Runs up to 3 s of sim time; returns true once the bridge reports armed + offboard.
  bool wait_for_offboard() {
    for (int i = 0; i < 30; ++i) {
      run_for(0.1);
      if (g.autopilot && g.autopilot->connected() && g.autopilot->armed() &&
          g.autopilot->offboard()) {
        return true;
      }
    }
    return false;
  }

  /// Waits for offboard (wait_for_offboard), then has the tracker send ground commands of
  /// `throttle` and `rates_flu_radps` for `seconds`; false if offboard never came.
  bool crawl_after_offboard(double throttle, double seconds,
                            const Eigen::Vector3d& rates_flu_radps = Eigen::Vector3d::Zero()) {
    if (!wait_for_offboard()) return false;
    g.send = true;
    g.throttle = throttle;
    g.rates_flu_radps = rates_flu_radps;
    run_for(seconds);
    return true;
  }

 private:
  std::unique_ptr<rt::Container> container_;
};

const m::SimStatus& last_sim() {
  EXPECT_FALSE(g.sim.empty());
  static const m::SimStatus empty;
  return g.sim.empty() ? empty : g.sim.back();
}

double yaw_of(const m::Quaternion& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

double forward_speed(const m::SimStatus& s) {
  const double yaw = yaw_of(s.true_orientation());
  return std::cos(yaw) * s.true_velocity_mps().x() + std::sin(yaw) * s.true_velocity_mps().y();
}

double planar_speed(const m::SimStatus& s) {
  return std::hypot(s.true_velocity_mps().x(), s.true_velocity_mps().y());
}

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// ---- tests

TEST(BridgeSim, ArmsAndEntersOffboardWithinThreeSeconds) {
  Rig rig;
  ASSERT_TRUE(rig.wait_for_offboard()) << "after " << rig.now_s() << " s sim time";
  EXPECT_FALSE(g.autopilot->failsafe());
  EXPECT_EQ(g.autopilot->px4_nav_state(), px4::kNavStateOffboard);
  EXPECT_EQ(g.autopilot->px4_arming_state(), px4::kArmingStateArmed);
  EXPECT_TRUE(g.autopilot->landed());
  rig.run_for(0.1);
  EXPECT_TRUE(last_sim().armed());
  EXPECT_TRUE(last_sim().offboard());
  EXPECT_TRUE(last_sim().on_ground());
  ASSERT_TRUE(g.bridge);
  EXPECT_EQ(g.bridge->forwarded_commands(), 0u);
  EXPECT_TRUE(g.bridge->watchdog_active());  // no command yet: zero output
  // The bridge republishes PX4's IMU in FLU: at rest the specific force points up.
  ASSERT_TRUE(g.imu);
  EXPECT_GT(g.imu_count, 100u);
  EXPECT_NEAR(g.imu->linear_acceleration_mps2().z(), 9.81, 0.3);
  // No morph command yet: the sim reports CRAWL and the bridge follows it.
  ASSERT_TRUE(g.morph);
  EXPECT_EQ(g.morph->state(), m::MORPH_STATE_CRAWL);
}

TEST(BridgeSim, WatchdogZeroesThrottleWhenCommandsStop) {
  Rig rig;
  ASSERT_TRUE(rig.crawl_after_offboard(0.15, 2.0));
  EXPECT_GT(forward_speed(last_sim()), 0.8);  // 6.838 * 0.15 = 1.03 m/s
  ASSERT_TRUE(g.bridge);
  EXPECT_FALSE(g.bridge->watchdog_active());
  EXPECT_GT(g.bridge->forwarded_commands(), 80u);
  const uint64_t trips_before = g.bridge->watchdog_trips();

  g.send = false;  // the tracker dies
  rig.run_for(0.5);
  EXPECT_TRUE(g.bridge->watchdog_active());
  EXPECT_EQ(g.bridge->watchdog_trips(), trips_before + 1);
  EXPECT_NE(g.bridge->last_fault().find("watchdog"), std::string::npos) << g.bridge->last_fault();
  rig.run_for(1.5);
  EXPECT_LT(planar_speed(last_sim()), 0.02);
  const m::Vector3 stopped = last_sim().true_position_m();
  rig.run_for(1.0);
  EXPECT_NEAR(last_sim().true_position_m().x(), stopped.x(), 0.005);
  EXPECT_NEAR(last_sim().true_position_m().y(), stopped.y(), 0.005);
  EXPECT_TRUE(last_sim().offboard());  // the stream goes on; only the setpoint is zero
}

TEST(BridgeSim, NonFiniteCommandsAreRejectedAndNeverReachTheSim) {
  Rig rig;
  ASSERT_TRUE(rig.wait_for_offboard());
  rig.run_for(0.2);
  const m::Vector3 start = last_sim().true_position_m();
  g.send = true;
  g.throttle = std::numeric_limits<double>::quiet_NaN();
  rig.run_for(1.0);
  g.throttle = 0.15;
  g.rates_flu_radps = {0.0, 0.0, std::numeric_limits<double>::infinity()};
  rig.run_for(1.0);
  ASSERT_TRUE(g.bridge);
  EXPECT_GE(g.bridge->rejected_non_finite(), 90u);  // 50 Hz for 2 s
  EXPECT_EQ(g.bridge->forwarded_commands(), 0u);
  EXPECT_TRUE(g.bridge->watchdog_active());
  EXPECT_NE(g.bridge->last_fault().find("non_finite"), std::string::npos) << g.bridge->last_fault();
  EXPECT_NEAR(last_sim().true_position_m().x(), start.x(), 1e-6);
  EXPECT_NEAR(last_sim().true_position_m().y(), start.y(), 1e-6);
  EXPECT_LT(planar_speed(last_sim()), 1e-6);
  // An inactive source is ignored and counted as well.
  g.throttle = 0.15;
  g.rates_flu_radps.setZero();
  g.aerial = true;
  rig.run_for(0.5);
  EXPECT_GT(g.bridge->rejected_inactive_source(), 10u);
  EXPECT_EQ(g.bridge->forwarded_commands(), 0u);
  EXPECT_NEAR(last_sim().true_position_m().x(), start.x(), 1e-6);
}

TEST(BridgeSim, OffboardLossFailsafeWhenTheBridgeFreezes) {
  Rig rig;
  ASSERT_TRUE(rig.crawl_after_offboard(0.15, 1.0));
  EXPECT_GT(forward_speed(last_sim()), 0.5);
  rig.node("actuator_bridge").callback_group().set_frozen(true);  // stream and setpoints stop
  rig.run_for(0.3);
  EXPECT_TRUE(last_sim().offboard()) << "COM_OF_LOSS_T is 0.5 s (config/vehicle_sim.yaml)";
  rig.run_for(0.5);
  EXPECT_FALSE(last_sim().offboard());
  EXPECT_TRUE(last_sim().armed());  // failsafe Hold (COM_OBL_RC_ACT 5), not a disarm
  rig.run_for(1.0);
  rig.run_for(1.5);
  EXPECT_LT(planar_speed(last_sim()), 0.02);  // hold on the ground = stop
  EXPECT_GT(rig.node("actuator_bridge").callback_group().dropped_while_frozen(), 0u);
}

TEST(BridgeSim, CrawlThrottleIsClampedToPointTwo) {
  Rig rig;
  // Unclamped, 0.5 is beyond the linear range, ~2.5 m/s saturation (3.4 linear).
  ASSERT_TRUE(rig.crawl_after_offboard(0.5, 3.0));
  const size_t from = g.sim.size();
  rig.run_for(1.0);
  ASSERT_GT(g.sim.size(), from + 10);
  double sum = 0.0;
  for (size_t i = from; i < g.sim.size(); ++i) sum += forward_speed(g.sim[i]);
  const double mean = sum / static_cast<double>(g.sim.size() - from);
  EXPECT_NEAR(mean, 6.838 * 0.2 + 0.0016, 0.03);
  EXPECT_EQ(g.bridge->rejected_non_finite(), 0u);
  EXPECT_EQ(last_sim().collision_count(), 0u);
}

TEST(BridgeSim, OdometryInEnuMatchesGroundTruth) {
  Rig rig;
  // Turning left (counter-clockwise seen from above).
  ASSERT_TRUE(rig.crawl_after_offboard(0.15, 3.0, {0.0, 0.0, 0.5}));
  // Really moved left and turned: a frame mistake (NED vs ENU, FRD vs FLU) cannot pass below.
  EXPECT_GT(last_sim().true_position_m().y(), 0.3);
  EXPECT_GT(yaw_of(last_sim().true_orientation()), 0.5);

  size_t matched = 0;
  size_t j = 0;
  for (const m::SimStatus& s : g.sim) {
    const int64_t t = s.header().stamp_ns();
    while (j < g.odometry.size() && g.odometry[j].header().stamp_ns() < t) ++j;
    if (j >= g.odometry.size()) break;
    const m::Odometry& o = g.odometry[j];
    if (o.header().stamp_ns() != t) continue;
    ++matched;
    const Eigen::Vector3d dp = to_eigen(o.position_m()) - to_eigen(s.true_position_m());
    const Eigen::Vector3d dv = to_eigen(o.velocity_mps()) - to_eigen(s.true_velocity_mps());
    EXPECT_LT(dp.norm(), 0.06) << "t = " << t * 1e-9;  // sigma 1 cm per axis
    EXPECT_LT(dv.norm(), 0.12) << "t = " << t * 1e-9;  // sigma 2 cm/s per axis
    EXPECT_LT(std::abs(wrap(yaw_of(o.orientation()) - yaw_of(s.true_orientation()))), 0.03)
        << "t = " << t * 1e-9;
    EXPECT_EQ(o.header().frame_id(), "world");
  }
  EXPECT_GT(matched, 50u);
  EXPECT_GT(g.odometry.size(), 300u);  // 100 Hz
  const m::Odometry& last = g.odometry.back();
  EXPECT_NEAR(last.angular_velocity_radps().z(), 0.5, 0.1);  // body FLU: + = left turn
  EXPECT_GT(last.position_variance_m2()[0], 0.0);
}

TEST(BridgeSim, MorphCommandGoesThroughTheSimServo) {
  Rig rig;
  rig.run_for(0.5);
  g.morph_target = m::MORPH_TARGET_FLY;
  rig.run_for(0.5);
  ASSERT_TRUE(g.morph);
  EXPECT_EQ(g.morph->state(), m::MORPH_STATE_MORPHING);  // 1.5 s travel
  EXPECT_EQ(g.morph->target(), m::MORPH_TARGET_FLY);
  EXPECT_GT(g.morph->progress(), 0.0);
  EXPECT_LT(g.morph->progress(), 1.0);
  EXPECT_EQ(last_sim().morph_state(), m::MORPH_STATE_MORPHING);
  rig.run_for(1.5);
  EXPECT_EQ(last_sim().morph_state(), m::MORPH_STATE_FLY);
  EXPECT_EQ(g.morph->state(), m::MORPH_STATE_FLY);
}


// ---- issue 14: PX4 v1.14 refusals, stalls, landed-but-armed, namespace, link check

/// Most vehicle_commands seen in any 1 s window (sim time).
int max_commands_in_one_second() {
  int best = 0;
  size_t first = 0;
  const auto& t = g.vehicle_commands_s;
  for (size_t i = 0; i < t.size(); ++i) {
    while (t[i] - t[first] >= 1.0) ++first;
    best = std::max(best, static_cast<int>(i - first + 1));
  }
  return best;
}

/// DO_SET_MODE OFFBOARD requests seen at or after sim time `from_s`.
int offboard_requests_since(double from_s) {
  int n = 0;
  for (size_t i = 0; i < g.vehicle_commands.size(); ++i) {
    const auto& c = g.vehicle_commands[i];
    if (g.vehicle_commands_s[i] >= from_s && c.command() == px4::kCmdDoSetMode &&
        c.param2() == px4::kCustomMainModeOffboard) {
      ++n;
    }
  }
  return n;
}

/// Morphs to FLY and climbs to `z_m` with the aerial command (a PD on the true height).
void take_off(Rig& rig, double z_m) {
  ASSERT_TRUE(rig.wait_for_offboard());
  g.morph_target = m::MORPH_TARGET_FLY;
  rig.run_for(2.0);
  ASSERT_EQ(last_sim().morph_state(), m::MORPH_STATE_FLY);
  g.active_tracker = m::TRACKER_AERIAL;
  g.aerial = true;
  g.send = true;
  g.z_target_m = z_m;
  rig.run_for(4.0);
  ASSERT_FALSE(last_sim().on_ground());
  ASSERT_NEAR(last_sim().true_position_m().z(), z_m, 0.15);
  ASSERT_TRUE(g.autopilot);
  ASSERT_FALSE(g.autopilot->landed()) << "the bridge's airborne detector: in the air";
}

/// PX4 without an EKF origin (indoor, nobody set it): Hold refused, offboard loss -> Land.
RigOptions no_origin() {
  RigOptions o;
  o.sim_overrides["global_position_valid"] = false;
  o.sim_overrides["offboard_loss_action"] = 4;
  return o;
}

TEST(BridgeSimPx4, RefusedHoldFallsBackToLandThenLandedArmedMorphsAndCrawls) {
  Rig rig(no_origin());
  take_off(rig, 1.0);
  // vehicle_status at PX4 v1.14's rate: 2 Hz (+ on change) during a steady hover.
  const uint64_t status_before = g.px4_status_count;
  rig.run_for(5.0);
  const double status_hz = static_cast<double>(g.px4_status_count - status_before) / 5.0;
  EXPECT_GE(status_hz, 1.8);
  EXPECT_LE(status_hz, 2.6);
  ASSERT_TRUE(g.autopilot->offboard());

  g.send = false;  // the aerial tracker dies in the air; PX4 (indoor) refuses Hold
  const double dead_s = rig.now_s();
  rig.run_for(1.0);
  ASSERT_TRUE(g.bridge);
  EXPECT_TRUE(g.bridge->hold_requested());
  bool hold_sent = false;
  for (size_t i = 0; i < g.vehicle_commands.size(); ++i) {
    const auto& c = g.vehicle_commands[i];
    if (g.vehicle_commands_s[i] >= dead_s && c.command() == px4::kCmdDoSetMode &&
        c.param2() == px4::kCustomMainModeAuto && c.param3() == px4::kCustomSubModeAutoLoiter) {
      hold_sent = true;
    }
  }
  EXPECT_TRUE(hold_sent);
  // Bounded fallback: the heartbeat stopped, PX4's offboard loss (0.5 s) or the AUTO_LAND
  // fallback (0.6 s after the refused Hold) lands it.
  EXPECT_FALSE(last_sim().offboard());
  EXPECT_EQ(g.autopilot->px4_nav_state(), 18) << "AUTO_LAND within 1 s of the tracker's death";
  EXPECT_TRUE(last_sim().armed());
  rig.run_for(4.0);
  ASSERT_TRUE(last_sim().on_ground());
  EXPECT_TRUE(last_sim().armed()) << "COM_DISARM_LAND -1: stays armed to crawl";
  EXPECT_TRUE(g.autopilot->landed()) << "landed although PX4 keeps takeoff_time until disarm";

  // Landed but armed: the arms fold (the bridge does not think it is airborne) and it crawls.
  g.morph_target = m::MORPH_TARGET_CRAWL;
  rig.run_for(2.0);
  EXPECT_EQ(last_sim().morph_state(), m::MORPH_STATE_CRAWL);
  ASSERT_TRUE(g.morph);
  EXPECT_EQ(g.morph->state(), m::MORPH_STATE_CRAWL);
  g.active_tracker = m::TRACKER_GROUND;
  g.aerial = false;
  g.z_target_m.reset();
  g.throttle = 0.15;
  g.send = true;  // the ground tracker: the bridge releases its hold and re-engages offboard
  const double resume_s = rig.now_s();
  rig.run_for(4.0);
  EXPECT_TRUE(g.autopilot->offboard());
  EXPECT_GT(forward_speed(last_sim()), 0.5);
  EXPECT_EQ(offboard_requests_since(resume_s), 1);
  EXPECT_LE(max_commands_in_one_second(), 4) << "rate limit";
  EXPECT_EQ(last_sim().collision_count(), 0u);
}

TEST(BridgeSimPx4, BridgeStallInHoverIsSurvivedWithoutFlapping) {
  Rig rig;
  take_off(rig, 1.5);
  const size_t commands_before = g.vehicle_commands.size();
  // SIGSTOP-like stall of the bridge for 1.4 s: no heartbeat, no setpoints; the tracker goes on.
  rig.node("actuator_bridge").callback_group().set_frozen(true);
  rig.run_for(1.4);
  EXPECT_FALSE(last_sim().offboard()) << "PX4's offboard loss after COM_OF_LOSS_T 0.5 s";
  EXPECT_GT(last_sim().true_position_m().z(), 1.0);
  rig.node("actuator_bridge").callback_group().set_frozen(false);
  const double resume_s = rig.now_s();
  rig.run_for(5.0);
  // Re-engaged once, after the settle time, without a hold / re-engage burst.
  EXPECT_TRUE(last_sim().offboard());
  EXPECT_EQ(offboard_requests_since(resume_s), 1);
  EXPECT_LE(g.vehicle_commands.size() - commands_before, 4u);
  EXPECT_LE(max_commands_in_one_second(), 4);
  EXPECT_FALSE(last_sim().on_ground());
  EXPECT_EQ(last_sim().collision_count(), 0u);
}

/// A stand-in PX4 started with `-n px4_1`: publishes vehicle_status on rt/px4_1/fmu/out/...
/// and counts OffboardControlMode on rt/px4_1/fmu/in/....
struct NamespacedPx4 {
  uint64_t heartbeats{0};
};
NamespacedPx4 g_ns;

class NamespacedPx4Stub final : public rt::Component {
 public:
  explicit NamespacedPx4Stub(rt::Node& node)
      : node_(node),
        status_info_(rt::with_dds_namespace(*rt::topics::kPx4Status.info, "px4_1")),
        ocm_info_(rt::with_dds_namespace(*rt::topics::kPx4OffboardControlMode.info, "px4_1")),
        status_pub_(node.create_publisher(
            rt::Topic<px4_msgs::msg::VehicleStatus, px4_msgs::msg::VehicleStatusPubSubType>{
                &status_info_})) {
    ocm_sub_ = node.create_subscription(
        rt::Topic<px4_msgs::msg::OffboardControlMode,
                  px4_msgs::msg::OffboardControlModePubSubType>{&ocm_info_},
        [](const px4_msgs::msg::OffboardControlMode&) { ++g_ns.heartbeats; });
    timer_ = node.create_timer(500 * rt::kNsPerMs, [this] {
      px4_msgs::msg::VehicleStatus s;
      s.timestamp(static_cast<uint64_t>(node_.now_ns() / 1000));
      s.arming_state(1);
      s.nav_state(0);
      status_pub_.publish(s);
    });
  }

 private:
  rt::Node& node_;
  rt::TopicInfo status_info_;
  rt::TopicInfo ocm_info_;
  rt::Publisher<px4_msgs::msg::VehicleStatus> status_pub_;
  rt::SubscriptionPtr<px4_msgs::msg::OffboardControlMode> ocm_sub_;
  rt::TimerHandle timer_;
};
HYFCQ_REGISTER_COMPONENT(NamespacedPx4Stub, "test_namespaced_px4")

TEST(BridgeSimPx4, Px4NamespaceParameterPrefixesEveryPx4Topic) {
  EXPECT_EQ(rt::with_dds_namespace(*rt::topics::kPx4Status.info, "px4_1").dds_name,
            "rt/px4_1/fmu/out/vehicle_status");
  EXPECT_EQ(rt::with_dds_namespace(*rt::topics::kPx4Status.info, "").dds_name,
            "rt/fmu/out/vehicle_status");
  {
    // The bridge with px4_namespace px4_1 and a PX4 on rt/px4_1/...: connected.
    g_ns = NamespacedPx4{};
    RigOptions o;
    o.with_sim = false;
    o.extra_plugin = "test_namespaced_px4";
    o.bridge_overrides["px4_namespace"] = "px4_1";
    Rig rig(o);
    rig.run_for(3.0);
    ASSERT_TRUE(g.autopilot);
    EXPECT_TRUE(g.autopilot->connected());
    EXPECT_GT(g_ns.heartbeats, 40u);  // 20 Hz on rt/px4_1/fmu/in/offboard_control_mode
  }
  {
    // The default bridge ('' -> rt/fmu/...) does not see that PX4.
    g_ns = NamespacedPx4{};
    RigOptions o;
    o.with_sim = false;
    o.extra_plugin = "test_namespaced_px4";
    Rig rig(o);
    rig.run_for(3.0);
    EXPECT_TRUE(!g.autopilot || !g.autopilot->connected());
    EXPECT_EQ(g_ns.heartbeats, 0u);
  }
  // A bad namespace fails at start, naming the key.
  RigOptions bad;
  bad.bridge_overrides["px4_namespace"] = "/px4_1";
  try {
    Rig rig(bad);
    FAIL() << "a leading '/' must be refused";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("px4_namespace"), std::string::npos) << e.what();
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(BridgeSimPx4, LinkCheckPassesOnVehicleSimAndNamesWhatIsMissing) {
  const std::string good_path = ::testing::TempDir() + "px4_check_good.txt";
  const std::string bad_path = ::testing::TempDir() + "px4_check_bad.txt";
  std::remove(good_path.c_str());
  std::remove(bad_path.c_str());
  {
    RigOptions o;
    o.with_bridge = false;  // the check runs before the bridge, against PX4 alone
    o.check_params["check_duration_s"] = 3.0;
    o.check_params["report_file"] = good_path;
    Rig rig(o);
    rig.run_for(3.5);
  }
  const std::string good = read_file(good_path);
  EXPECT_NE(good.find("all passed"), std::string::npos) << good;
  EXPECT_NE(good.find("PASS fmu/out/vehicle_status rate"), std::string::npos) << good;
  EXPECT_NE(good.find("PASS time sync"), std::string::npos) << good;
  EXPECT_NE(good.find("PASS odometry frames"), std::string::npos) << good;
  {
    RigOptions o;
    o.with_bridge = false;
    o.check_params["check_duration_s"] = 3.0;
    o.check_params["report_file"] = bad_path;
    o.check_params["px4_namespace"] = "wrong_ns";  // looks where PX4 does not publish
    Rig rig(o);
    rig.run_for(3.5);
  }
  const std::string bad = read_file(bad_path);
  EXPECT_NE(bad.find("FAIL fmu/out/vehicle_status rate: missing"), std::string::npos) << bad;
  EXPECT_NE(bad.find("FAILED"), std::string::npos) << bad;
}

}  // namespace
}  // namespace hyfcq
