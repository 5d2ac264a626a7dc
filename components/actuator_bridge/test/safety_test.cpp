// Unit tests of the bridge's safety logic for PX4 v1.14 (issue 14): the vehicle_command rate
// limit, the airborne detector (no takeoff_time, no vehicle_land_detected), the in-air hold
// fallback when PX4 refuses Hold, the no-flap release, the heartbeat stop, and the link check.
#include <gtest/gtest.h>

#include <cmath>

#include "hyfcq/actuator_bridge/airborne_detector.hpp"
#include "hyfcq/actuator_bridge/command_gate.hpp"
#include "hyfcq/actuator_bridge/command_limiter.hpp"
#include "hyfcq/actuator_bridge/offboard_sequencer.hpp"
#include "hyfcq/actuator_bridge/px4_link_check.hpp"

namespace hyfcq::actuator_bridge {
namespace {

constexpr int64_t kMs = 1'000'000;
constexpr int64_t kT0 = 10'000 * kMs;

TrackerCommand command(double throttle, int64_t stamp_ns) {
  TrackerCommand c;
  c.throttle = throttle;
  c.stamp_ns = stamp_ns;
  return c;
}

VehicleCondition flying(bool px4_offboard = true) {
  VehicleCondition v;
  v.mode = LocomotionMode::kFly;
  v.in_air = true;
  v.px4_offboard = px4_offboard;
  return v;
}

// ---- rate limit

TEST(CommandLimiter, NeverMoreThanMaxInAnyWindow) {
  CommandLimiter limiter({/*max_commands=*/4, /*window_ns=*/1000 * kMs});
  std::vector<int64_t> sent;
  for (int64_t t = 0; t < 5000 * kMs; t += kMs) {  // asks every 1 ms (the burst)
    if (limiter.try_send(t)) sent.push_back(t);
  }
  ASSERT_FALSE(sent.empty());
  size_t first = 0;
  for (size_t i = 0; i < sent.size(); ++i) {
    while (sent[i] - sent[first] >= 1000 * kMs) ++first;
    EXPECT_LE(i - first + 1, 4u) << "at " << sent[i] / kMs << " ms";
  }
  EXPECT_EQ(sent.size(), 20u);  // 4 per second for 5 s
  EXPECT_GT(limiter.dropped(), 4000u);
  EXPECT_THROW(CommandLimiter({0, 1000 * kMs}), std::invalid_argument);
}

// ---- airborne detector

TEST(AirborneDetector, HeightAboveTheGroundNotTakeoffTime) {
  AirborneDetector d;
  d.on_armed(false);                 // PX4's first status at boot: disarmed
  d.on_odometry(0.05, 0.0, 0.0, 0);  // disarmed, resting on a 5 cm step
  d.on_armed(true);
  for (int64_t t = 0; t < 2000 * kMs; t += 10 * kMs) d.on_odometry(0.05, 0.0, 0.15, t);
  EXPECT_FALSE(d.airborne()) << "armed and crawling is on the ground";
  // Take-off: climbs at 0.5 m/s.
  double z = 0.05;
  int64_t t = 2000 * kMs;
  for (; z < 0.2; t += 10 * kMs) {
    z += 0.005;
    d.on_odometry(z, 0.5, 0.55, t);
  }
  EXPECT_FALSE(d.airborne()) << "0.15 m above the step is within the take-off height";
  for (; z < 0.3; t += 10 * kMs) {
    z += 0.005;
    d.on_odometry(z, 0.5, 0.55, t);
  }
  EXPECT_TRUE(d.airborne());
  // Hover at 1 m, then touch down on the floor again: landed after 0.5 s still.
  for (; z < 1.0; t += 10 * kMs) {
    z += 0.005;
    d.on_odometry(z, 0.5, 0.5, t);
  }
  for (int i = 0; i < 100; ++i, t += 10 * kMs) d.on_odometry(1.0, 0.0, 0.45, t);
  EXPECT_TRUE(d.airborne()) << "hovering is not landed";
  for (; z > 0.06; t += 10 * kMs) {
    z -= 0.005;
    d.on_odometry(z, -0.5, 0.4, t);
  }
  for (int i = 0; i < 40; ++i, t += 10 * kMs) d.on_odometry(0.05, 0.0, 0.4, t);
  EXPECT_TRUE(d.airborne()) << "0.4 s still is not enough";
  for (int i = 0; i < 20; ++i, t += 10 * kMs) d.on_odometry(0.05, 0.0, 0.4, t);
  EXPECT_FALSE(d.airborne()) << "landed and still armed: on the ground (morph allowed)";
}

TEST(AirborneDetector, TouchdownOnAHigherSurfaceByLowThrust) {
  AirborneDetector d;
  d.on_armed(false);
  d.on_odometry(0.0, 0.0, 0.0, 0);
  d.on_armed(true);
  int64_t t = 0;
  for (double z = 0.0; z < 0.5; z += 0.01, t += 10 * kMs) d.on_odometry(z, 0.8, 0.6, t);
  ASSERT_TRUE(d.airborne());
  // Resting on a 0.4 m box with hover thrust: not landed (could be a hover).
  for (int i = 0; i < 100; ++i, t += 10 * kMs) d.on_odometry(0.4, 0.0, 0.45, t);
  EXPECT_TRUE(d.airborne());
  // Thrust cut to idle on the box: landed.
  for (int i = 0; i < 60; ++i, t += 10 * kMs) d.on_odometry(0.4, 0.0, 0.05, t);
  EXPECT_FALSE(d.airborne());
  ASSERT_TRUE(d.ground_z_m());
  EXPECT_NEAR(*d.ground_z_m(), 0.4, 1e-9);
  // Disarm: on the ground at once.
  for (int i = 0; i < 60; ++i, t += 10 * kMs) d.on_odometry(0.4 + 0.3 * i / 60.0, 0.5, 0.6, t);
  ASSERT_TRUE(d.airborne());
  d.on_armed(false);
  EXPECT_FALSE(d.airborne());
}

TEST(AirborneDetector, ABridgeThatJoinsAnArmedVehicleStartsAirborne) {
  // Restarted while hovering at 1.76 m: odometry may come before the first status.
  AirborneDetector d;
  int64_t t = 0;
  d.on_odometry(1.76, 0.0, 0.0, t);
  EXPECT_FALSE(d.airborne()) << "no status yet: nothing is known";
  d.on_armed(true);  // the first status says armed: joined a running vehicle
  EXPECT_TRUE(d.airborne());
  ASSERT_TRUE(d.ground_z_m());
  EXPECT_NEAR(*d.ground_z_m(), 0.0, 1e-9) << "the odometry origin, not the hover height";
  // Still in the air with hover thrust (or no command yet forwarded at hover): stays airborne.
  for (int i = 0; i < 200; ++i, t += 10 * kMs) d.on_odometry(1.76, 0.0, 0.45, t);
  EXPECT_TRUE(d.airborne()) << "hovering still is not landed";
  // Descends and lands on the floor with hover-like thrust (the tracker still pushes): still
  // near the ground reference for 0.5 s is landed.
  for (double z = 1.76; z > 0.02; z -= 0.005, t += 10 * kMs) d.on_odometry(z, -0.5, 0.4, t);
  for (int i = 0; i < 40; ++i, t += 10 * kMs) d.on_odometry(0.02, 0.0, 0.4, t);
  EXPECT_TRUE(d.airborne()) << "0.4 s still is not enough";
  for (int i = 0; i < 20; ++i, t += 10 * kMs) d.on_odometry(0.02, 0.0, 0.4, t);
  EXPECT_FALSE(d.airborne());
  ASSERT_TRUE(d.ground_z_m());
  EXPECT_NEAR(*d.ground_z_m(), 0.02, 1e-9);
  // Armed on the ground when the bridge restarts (crawling): airborne until the detector says
  // otherwise, 0.5 s later (still, at the odometry origin, and the crawl throttle is clamped to
  // 0.2, below landed_throttle).
  AirborneDetector g;
  g.on_armed(true);
  int64_t u = 0;
  for (int i = 0; i < 40; ++i, u += 10 * kMs) g.on_odometry(0.02, 0.0, 0.0, u);
  EXPECT_TRUE(g.airborne()) << "0.4 s: not yet";
  for (int i = 0; i < 20; ++i, u += 10 * kMs) g.on_odometry(0.02, 0.0, 0.0, u);
  EXPECT_FALSE(g.airborne());
}

// ---- in-air hold fallback

TEST(CommandGateFallback, RefusedHoldFallsBackToLandWithinBoundedTime) {
  CommandGate gate;  // hold retry 0.3 s, fallback 0.6 s, land retry 0.5 s
  ASSERT_FALSE(gate.submit(command(0.5, kT0), kT0));
  ASSERT_EQ(gate.step(flying(), kT0 + 50 * kMs).action, GateAction::kSendRates);
  // The tracker dies; PX4 refuses Hold (indoor) and stays in OFFBOARD.
  int holds = 0, lands = 0;
  int64_t first_land_ns = -1;
  for (int64_t t = kT0 + 110 * kMs; t < kT0 + 3110 * kMs; t += 10 * kMs) {
    const GateOutput out = gate.step(flying(), t);
    EXPECT_TRUE(out.stop_offboard_stream) << "the heartbeat stops: PX4's own failsafe acts";
    EXPECT_NE(out.action, GateAction::kSendRates);
    if (out.action == GateAction::kRequestHold) ++holds;
    if (out.action == GateAction::kRequestLand) {
      EXPECT_EQ(out.hold_command.command, px4::kCmdNavLand);
      if (first_land_ns < 0) first_land_ns = t;
      ++lands;
    }
  }
  EXPECT_EQ(holds, 2);  // at 0 and 0.3 s
  EXPECT_EQ(first_land_ns, kT0 + 710 * kMs);  // 0.6 s after the first hold request
  EXPECT_EQ(lands, 5);                         // then every 0.5 s while still in OFFBOARD
  // PX4 left OFFBOARD (its offboard-loss failsafe or the land): no more commands.
  for (int64_t t = kT0 + 3110 * kMs; t < kT0 + 5000 * kMs; t += 10 * kMs) {
    EXPECT_EQ(gate.step(flying(/*px4_offboard=*/false), t).action, GateAction::kNone);
  }
  EXPECT_EQ(gate.stats().hold_requests, 2u);
  EXPECT_EQ(gate.stats().land_requests, 5u);
}

TEST(CommandGateFallback, BacklogAfterAStallDoesNotFlap) {
  CommandGate gate;
  ASSERT_FALSE(gate.submit(command(0.5, kT0), kT0));
  gate.step(flying(), kT0 + 10 * kMs);
  // The bridge was stopped 1.4 s; now a backlog of old commands (1 ms apart) arrives.
  const int64_t resume = kT0 + 1400 * kMs;
  int actions = 0;
  int releases = 0;
  for (int i = 0; i < 100; ++i) {
    const int64_t now = resume + i * kMs / 10;
    ASSERT_FALSE(gate.submit(command(0.5, kT0 + 10 * kMs + i * kMs), now));
    const GateOutput out = gate.step(flying(false), now);
    if (out.action == GateAction::kRequestHold || out.action == GateAction::kRequestLand) {
      ++actions;
    }
    releases += out.released;
  }
  EXPECT_EQ(releases, 0) << "stale backlog: no re-engage";
  EXPECT_EQ(actions, 0) << "PX4 already left OFFBOARD: nothing to ask";
  // Fresh commands: released only after the 1 s settle time, then at most once per 5 s even
  // if the stream flaps.
  int64_t t = resume + 100 * kMs;
  int64_t released_at = -1;
  for (; t < resume + 1300 * kMs; t += 10 * kMs) {
    ASSERT_FALSE(gate.submit(command(0.5, t), t));
    if (gate.step(flying(false), t).released && released_at < 0) released_at = t;
  }
  EXPECT_EQ(released_at, resume + 1100 * kMs);
  int flaps = 0;
  for (int cycle = 0; cycle < 8; ++cycle) {  // 8 x (0.3 s stale + 1.2 s fresh) = 12 s
    for (int64_t end = t + 300 * kMs; t < end; t += 10 * kMs) gate.step(flying(false), t);
    for (int64_t end = t + 1200 * kMs; t < end; t += 10 * kMs) {
      ASSERT_FALSE(gate.submit(command(0.5, t), t));
      flaps += gate.step(flying(false), t).released;
    }
  }
  EXPECT_LE(flaps, 3) << "12 s of flapping: at most one release per 5 s";
  EXPECT_GE(flaps, 1);
  // On the ground the first fresh command releases at once.
  CommandGate ground_gate;
  ground_gate.step(flying(), kT0);  // latched in the air
  VehicleCondition landed = flying(false);
  landed.in_air = false;
  ASSERT_FALSE(ground_gate.submit(command(0.1, kT0 + 3000 * kMs), kT0 + 3000 * kMs));
  EXPECT_TRUE(ground_gate.step(landed, kT0 + 3000 * kMs).released);
}

TEST(CommandGateFallback, NoReleaseInTheAirWhileDisarmed) {
  CommandGate gate;
  gate.step(flying(), kT0);
  VehicleCondition disarmed = flying(false);
  disarmed.px4_armed = false;
  bool released = false;
  for (int64_t t = kT0 + 100 * kMs; t < kT0 + 3000 * kMs; t += 10 * kMs) {
    ASSERT_FALSE(gate.submit(command(0.5, t), t));
    released = released || gate.step(disarmed, t).released;
  }
  EXPECT_FALSE(released);
}

// ---- sequencer: heartbeat stop

TEST(OffboardSequencerStream, StopsWhenAskedAndNeedsTheFullWarmupAfter) {
  OffboardSequencer seq;  // 10 Hz, 10 setpoints before the request
  px4::VehicleStatus status;
  status.nav_state = px4::kNavStateOffboard;
  status.arming_state = px4::kArmingStateArmed;
  int64_t t = 0;
  for (; t < 2000 * kMs; t += 10 * kMs) {
    seq.on_status(status, t);
    seq.step(t);
  }
  ASSERT_EQ(seq.state(), OffboardState::kActive);
  for (; t < 3000 * kMs; t += 10 * kMs) {
    seq.on_status(status, t);
    EXPECT_FALSE(seq.step(t, /*offboard_wanted=*/false, /*stream_wanted=*/false).control_mode);
  }
  EXPECT_EQ(seq.stats().stream_pauses, 1u);
  // PX4 left OFFBOARD (failsafe); the caller re-engages: stream first, request after 10.
  status.nav_state = 18;
  seq.restart();
  int streamed = 0;
  int64_t request_at = -1;
  for (; t < 5000 * kMs; t += 10 * kMs) {
    seq.on_status(status, t);
    const OffboardStep s = seq.step(t);
    streamed += s.control_mode.has_value();
    if (!s.commands.empty() && request_at < 0) {
      request_at = t;
      EXPECT_EQ(streamed, 10);
      EXPECT_EQ(s.commands.front().command, px4::kCmdDoSetMode);
    }
  }
  EXPECT_GT(request_at, 0);
}

// ---- link check

TEST(Px4LinkCheck, GoodLinkPassesAndEachFaultIsNamed) {
  auto feed = [](Px4LinkCheck& c, double status_hz, int64_t clock_offset_ns, uint8_t pose_frame,
                 float accel_z) {
    for (int64_t t = kT0; t < kT0 + 5000 * kMs; t += kMs) {
      const uint64_t px4_us = static_cast<uint64_t>((t - clock_offset_ns) / 1000);
      if (status_hz > 0 && (t - kT0) % static_cast<int64_t>(1e9 / status_hz) == 0) {
        c.on_status(px4_us, t + 2 * kMs, false, true, 2, 14);
      }
      if ((t - kT0) % (10 * kMs) == 0) {
        c.on_odometry(px4_us, t + 2 * kMs, pose_frame, 1, {1.0f, 0.0f, 0.0f, 0.0f},
                      {0.0f, 0.0f, -1.0f}, {0.0f, 0.0f, 0.0f});
      }
      if ((t - kT0) % (5 * kMs) == 0) c.on_imu(px4_us, t + 2 * kMs, {0.0f, 0.0f, accel_z});
    }
  };
  Px4LinkCheck good;
  feed(good, 2.0, 0, 1, -9.8f);
  const auto items = good.report(5.0);
  EXPECT_TRUE(Px4LinkCheck::all_ok(items)) << Px4LinkCheck::format(items);

  Px4LinkCheck no_status;
  feed(no_status, 0.0, 0, 1, -9.8f);
  const std::string text = Px4LinkCheck::format(no_status.report(5.0));
  EXPECT_NE(text.find("FAIL fmu/out/vehicle_status rate: missing"), std::string::npos) << text;
  EXPECT_NE(text.find("FAILED"), std::string::npos);

  Px4LinkCheck boot_time;  // UXRCE_DDS_SYNCT = 0: stamps since PX4 boot, far from our clock
  feed(boot_time, 2.0, 3000 * kMs, 1, -9.8f);
  EXPECT_NE(Px4LinkCheck::format(boot_time.report(5.0)).find("FAIL time sync"),
            std::string::npos);

  Px4LinkCheck wrong_frames;  // ENU-like data: pose frame FRD (2), gravity +z
  feed(wrong_frames, 2.0, 0, 2, 9.8f);
  const std::string wf = Px4LinkCheck::format(wrong_frames.report(5.0));
  EXPECT_NE(wf.find("FAIL odometry frames"), std::string::npos) << wf;
  EXPECT_NE(wf.find("FAIL imu frame"), std::string::npos) << wf;
}

}  // namespace
}  // namespace hyfcq::actuator_bridge
