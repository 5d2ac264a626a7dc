#include "hyfcq/vehicle_sim/vehicle_sim.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace hyfcq::vehicle_sim {
namespace {

constexpr int64_t kMs = 1000000;
constexpr int64_t kS = 1000 * kMs;

Scenario open_scene() {
  Scenario s;
  s.name = "open";
  s.bounds_min_m = Eigen::Vector3d(-20.0, -20.0, 0.0);
  s.bounds_max_m = Eigen::Vector3d(20.0, 20.0, 3.0);
  return s;
}

/// Rates setpoint in PX4 conventions from a FLU yaw rate and a throttle.
RatesSetpointIn setpoint(double throttle, double yaw_rate_flu_radps = 0.0) {
  RatesSetpointIn sp;
  sp.thrust_body[2] = static_cast<float>(-throttle);
  sp.yaw_radps = static_cast<float>(-yaw_rate_flu_radps);
  return sp;
}

/// Drives the sim like the actuator bridge: OffboardControlMode at 10 Hz (while `streaming`),
/// a rates setpoint from `law` at 100 Hz.
class Pilot {
 public:
  using Law = std::function<RatesSetpointIn(const TruthState&)>;
  explicit Pilot(VehicleSim& sim) : sim_(sim) {}

  void run_for(int64_t duration_ns, const Law& law) {
    const int64_t end = sim_.now_ns() + duration_ns;
    while (sim_.now_ns() < end) {
      const int64_t t = sim_.now_ns();
      if (streaming && t >= next_ocm_ns_) {
        sim_.on_offboard_control_mode(OffboardControlModeIn{});
        next_ocm_ns_ = t + 100 * kMs;
      }
      if (streaming) sim_.on_rates_setpoint(law(sim_.truth()));
      sim_.step_to(std::min(t + 10 * kMs, end));
    }
  }
  void run_for(int64_t duration_ns, double throttle, double yaw_rate = 0.0) {
    run_for(duration_ns, [=](const TruthState&) { return setpoint(throttle, yaw_rate); });
  }
  /// Streams for 1.2 s, then switches to OFFBOARD and arms.
  void engage() {
    run_for(1200 * kMs, 0.0);
    VehicleCommandIn mode;
    mode.command = kCmdDoSetMode;
    mode.param1 = 1.0f;
    mode.param2 = 6.0f;
    ASSERT_EQ(sim_.on_vehicle_command(mode).result, CommandResult::kAccepted);
    VehicleCommandIn arm;
    arm.command = kCmdComponentArmDisarm;
    arm.param1 = 1.0f;
    ASSERT_EQ(sim_.on_vehicle_command(arm).result, CommandResult::kAccepted);
  }
  /// Simple altitude hold on ground truth (rates zero: the attitude stays level).
  static Law altitude_law(double z_ref_m) {
    return [z_ref_m](const TruthState& t) {
      const double u = 0.45 + 0.15 * (z_ref_m - t.position_m.z()) - 0.2 * t.velocity_mps.z();
      return setpoint(std::clamp(u, 0.0, 0.8));
    };
  }
  /// Morphs to FLY, engages and climbs to z_ref; returns with the vehicle hovering.
  void take_off_to(double z_ref_m) {
    ASSERT_TRUE(sim_.on_servo_command(MorphConfiguration::kFly));
    run_for(1600 * kMs, 0.0);
    ASSERT_EQ(sim_.morph().phase, MorphStatus::Phase::kFly);
    engage();
    run_for(6 * kS, altitude_law(z_ref_m));
  }

  bool streaming{true};

 private:
  VehicleSim& sim_;
  int64_t next_ocm_ns_{0};
};

TEST(VehicleSim, FixedStepsAndConfigValidation) {
  VehicleSimConfig config;
  VehicleSim sim(config, open_scene(), 5 * kMs);
  EXPECT_EQ(sim.step_ns(), kMs);
  sim.step_to(5 * kMs + 2500000);  // 2.5 steps -> 2 steps
  EXPECT_EQ(sim.now_ns(), 7 * kMs);
  sim.step_to(0);  // never backwards
  EXPECT_EQ(sim.now_ns(), 7 * kMs);
  config.dynamics_rate_hz = 400.0;
  EXPECT_THROW(VehicleSim(config, open_scene()), std::invalid_argument);
  EXPECT_EQ(sim.status().locomotion, Locomotion::kCrawling);
  EXPECT_EQ(sim.status().morph.phase, MorphStatus::Phase::kCrawl);
}

TEST(VehicleSim, CrawlAtThrottlePointOneReachesPaperSpeed) {
  Scenario scene = open_scene();
  scene.start.yaw_rad = 0.7;
  VehicleSim sim(VehicleSimConfig{}, scene);
  Pilot pilot(sim);
  pilot.engage();
  pilot.run_for(4 * kS, 0.1);
  const TruthState& t = sim.truth();
  const Eigen::Vector2d heading(std::cos(0.7), std::sin(0.7));
  EXPECT_NEAR(heading.dot(t.velocity_mps.head<2>()), 0.685, 0.001);
  EXPECT_DOUBLE_EQ(t.position_m.z(), 0.0);
  EXPECT_EQ(t.locomotion, Locomotion::kCrawling);
  EXPECT_TRUE(t.landed);
}

TEST(VehicleSim, TakeOffRefusedInCrawl) {
  VehicleSim sim(VehicleSimConfig{}, open_scene());
  Pilot pilot(sim);
  pilot.engage();
  pilot.run_for(2 * kS, 0.9);
  EXPECT_DOUBLE_EQ(sim.truth().position_m.z(), 0.0);
  EXPECT_TRUE(sim.truth().landed);
  EXPECT_TRUE(sim.status().liftoff_blocked);
  EXPECT_EQ(sim.status().locomotion, Locomotion::kCrawling);
  EXPECT_TRUE(sim.take_touchdowns().empty());
}

TEST(VehicleSim, MorphBlocksMotionForItsDuration) {
  VehicleSim sim(VehicleSimConfig{}, open_scene());
  Pilot pilot(sim);
  pilot.engage();
  const Eigen::Vector3d p0 = sim.truth().position_m;
  ASSERT_TRUE(sim.on_servo_command(MorphConfiguration::kFly));
  pilot.run_for(1400 * kMs, 0.9);  // full throttle while morphing: nothing moves
  EXPECT_EQ(sim.status().locomotion, Locomotion::kMorphing);
  EXPECT_EQ(sim.morph().phase, MorphStatus::Phase::kMorphing);
  EXPECT_NEAR(sim.morph().progress, 1.4 / 1.5, 0.002);
  EXPECT_LT((sim.truth().position_m - p0).norm(), 1e-9);
  EXPECT_TRUE(sim.truth().landed);
  pilot.run_for(200 * kMs, 0.1);
  EXPECT_EQ(sim.morph().phase, MorphStatus::Phase::kFly);
  // FLY configuration on the ground: no crawling, and 0.1 throttle does not lift off.
  pilot.run_for(2 * kS, 0.1);
  EXPECT_LT((sim.truth().position_m - p0).norm(), 1e-9);
  EXPECT_EQ(sim.status().locomotion, Locomotion::kLandedFly);
  // Back to CRAWL: blocked for 1.5 s again, then it drives.
  ASSERT_TRUE(sim.on_servo_command(MorphConfiguration::kCrawl));
  pilot.run_for(1450 * kMs, 0.1);
  EXPECT_LT((sim.truth().position_m - p0).norm(), 1e-9);
  pilot.run_for(3 * kS, 0.1);
  EXPECT_EQ(sim.morph().phase, MorphStatus::Phase::kCrawl);
  EXPECT_GT(sim.truth().position_m.x() - p0.x(), 1.0);
}

TEST(VehicleSim, TakeOffInFlyHoverAndServoRefusedInAir) {
  VehicleSim sim(VehicleSimConfig{}, open_scene());
  Pilot pilot(sim);
  pilot.take_off_to(1.5);
  EXPECT_FALSE(sim.truth().landed);
  EXPECT_EQ(sim.status().locomotion, Locomotion::kFlying);
  EXPECT_NEAR(sim.truth().position_m.z(), 1.5, 0.05);
  EXPECT_GT(sim.status().px4.takeoff_time_ns, 0);
  EXPECT_FALSE(sim.on_servo_command(MorphConfiguration::kCrawl));
  EXPECT_EQ(sim.status().rejected_servo_commands, 1u);
  EXPECT_EQ(sim.morph().phase, MorphStatus::Phase::kFly);
}

TEST(VehicleSim, OffboardLossInTheAirHoldsPositionThenLandCommandLands) {
  VehicleSimConfig config;  // outdoor PX4 with COM_OBL_RC_ACT = Hold (indoor: Land)
  config.px4.global_position_valid = true;
  config.px4.offboard_loss_action = 5;
  VehicleSim sim(config, open_scene());
  Pilot pilot(sim);
  pilot.take_off_to(1.5);
  pilot.streaming = false;  // the companion computer dies
  // The last OffboardControlMode went out at most 100 ms before the stop.
  pilot.run_for(850 * kMs, 0.0);
  EXPECT_EQ(sim.status().px4.nav_state, NavState::kOffboard);
  pilot.run_for(200 * kMs, 0.0);
  const SimStatus s = sim.status();
  EXPECT_EQ(static_cast<int>(s.px4.nav_state), 4);
  EXPECT_TRUE(s.px4.failsafe);
  const Eigen::Vector3d hold = sim.truth().position_m;
  double worst = 0.0;
  for (int i = 0; i < 50; ++i) {
    pilot.run_for(100 * kMs, 0.0);
    worst = std::max(worst, (sim.truth().position_m - hold).norm());
  }
  EXPECT_LT(worst, 0.15);
  EXPECT_FALSE(sim.truth().landed);
  EXPECT_EQ(static_cast<int>(sim.status().px4.arming_state), 2);
  // Land through the autopilot.
  VehicleCommandIn land;
  land.command = kCmdNavLand;
  EXPECT_EQ(sim.on_vehicle_command(land).result, CommandResult::kAccepted);
  pilot.run_for(6 * kS, 0.0);
  EXPECT_TRUE(sim.truth().landed);
  const auto touchdowns = sim.take_touchdowns();
  ASSERT_EQ(touchdowns.size(), 1u);
  EXPECT_NEAR(touchdowns[0].vertical_speed_mps, -0.5, 0.15);
  EXPECT_NEAR(touchdowns[0].position_m.head<2>().norm(), hold.head<2>().norm(), 0.2);
  EXPECT_EQ(sim.take_command_acks().size(), 3u);  // set mode, arm, land
}

TEST(VehicleSim, OffboardLossOnTheGroundStops) {
  VehicleSim sim(VehicleSimConfig{}, open_scene());
  Pilot pilot(sim);
  pilot.engage();
  pilot.run_for(3 * kS, 0.1);
  pilot.streaming = false;
  pilot.run_for(900 * kMs, 0.0);
  EXPECT_GT(sim.truth().velocity_mps.norm(), 0.6);  // last setpoint still applies
  pilot.run_for(2 * kS, 0.0);
  EXPECT_EQ(sim.status().px4.nav_state, NavState::kAutoLand);  // indoor, no RC: Land
  EXPECT_LT(sim.truth().velocity_mps.norm(), 0.01);
}

TEST(VehicleSim, SameSeedSameRunDifferentSeedDifferentNoise) {
  const auto run = [](uint64_t seed) {
    VehicleSimConfig config;
    config.seed = seed;
    config.camera.enabled = true;
    config.camera.width_px = 32;
    config.camera.height_px = 24;
    Scenario scene = open_scene();
    BoxObstacle box;
    box.min_corner_m = Eigen::Vector3d(3.0, -1.0, 0.0);
    box.max_corner_m = Eigen::Vector3d(3.5, 1.0, 0.5);
    scene.boxes.push_back(box);
    VehicleSim sim(config, scene);
    Pilot pilot(sim);
    pilot.engage();
    pilot.run_for(2 * kS, 0.1, 0.3);
    pilot.run_for(2 * kS, 0.15, -0.4);
    struct Result {
      std::vector<OdometrySample> odometry;
      std::vector<ImuSample> imu;
      std::vector<DepthFrame> frames;
      TruthState truth;
    };
    return Result{sim.take_odometry(), sim.take_imu(), sim.take_depth_frames(), sim.truth()};
  };
  const auto a = run(7);
  const auto b = run(7);
  const auto c = run(8);
  ASSERT_EQ(a.odometry.size(), b.odometry.size());
  ASSERT_GT(a.odometry.size(), 500u);
  for (size_t i = 0; i < a.odometry.size(); ++i) {
    ASSERT_EQ(a.odometry[i].position_m, b.odometry[i].position_m) << i;
    ASSERT_EQ(a.odometry[i].attitude.coeffs(), b.odometry[i].attitude.coeffs()) << i;
    ASSERT_EQ(a.odometry[i].timestamp_ns, b.odometry[i].timestamp_ns);
  }
  ASSERT_EQ(a.imu.size(), b.imu.size());
  for (size_t i = 0; i < a.imu.size(); ++i) {
    ASSERT_EQ(a.imu[i].specific_force_mps2, b.imu[i].specific_force_mps2) << i;
  }
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    ASSERT_EQ(a.frames[i].points_world_m, b.frames[i].points_world_m) << i;
  }
  EXPECT_EQ(a.truth.position_m, b.truth.position_m);
  // The open-loop script makes the truth seed-independent; only the noise differs.
  EXPECT_EQ(a.truth.position_m, c.truth.position_m);
  EXPECT_NE(a.odometry[10].position_m, c.odometry[10].position_m);
}

TEST(VehicleSim, CollisionReportedWhenDrivingIntoABox) {
  Scenario scene = open_scene();
  BoxObstacle box;
  box.min_corner_m = Eigen::Vector3d(2.0, -1.0, 0.0);
  box.max_corner_m = Eigen::Vector3d(3.0, 1.0, 0.5);
  scene.boxes.push_back(box);
  VehicleSimConfig config;
  VehicleSim sim(config, scene);
  Pilot pilot(sim);
  pilot.engage();
  const int64_t start = sim.now_ns();
  pilot.run_for(6 * kS, 0.1);
  const auto events = sim.take_collisions();
  ASSERT_EQ(events.size(), 1u);  // one contact, not one per step
  EXPECT_NEAR(events[0].position_m.x(), 2.0 - config.collision.radius_m, 0.01);
  EXPECT_NEAR(events[0].clearance_m, config.collision.radius_m, 0.01);
  // 1.83 m at 0.685 m/s after a 0.2 s lag: about 2.9 s after the start.
  EXPECT_NEAR(static_cast<double>(events[0].timestamp_ns - start) / kS, 2.87, 0.1);
  EXPECT_EQ(sim.status().collision_count, 1u);
  EXPECT_TRUE(sim.status().in_contact);
  EXPECT_LT(sim.truth().position_m.x(), 2.0 - config.collision.radius_m + 0.001);  // blocked
}

TEST(VehicleSim, SensorRatesAndLatency) {
  VehicleSimConfig config;
  config.camera.enabled = true;
  VehicleSim sim(config, open_scene());
  sim.step_to(kS);
  const auto odom = sim.take_odometry();
  // Samples at 0, 10, ..., 980 ms are released by 1 s (the 990 ms one at 1.005 s).
  EXPECT_EQ(odom.size(), 99u);
  for (const auto& s : odom) EXPECT_EQ(s.timestamp_ns - s.timestamp_sample_ns, 15 * kMs);
  const auto imu = sim.take_imu();
  EXPECT_EQ(imu.size(), 201u);  // 0, 5, ..., 1000 ms
  EXPECT_EQ(imu.front().timestamp_ns, 0);
  EXPECT_NEAR(imu.back().specific_force_mps2.z(), 9.81, 0.3);
  const auto frames = sim.take_depth_frames();
  ASSERT_EQ(frames.size(), 31u);  // 0, 33.3, ..., 1000 ms (on the 1 ms step grid)
  EXPECT_EQ(frames[1].timestamp_ns, 34 * kMs);
  EXPECT_TRUE(sim.take_odometry().empty());
}

}  // namespace
}  // namespace hyfcq::vehicle_sim
