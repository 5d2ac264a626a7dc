#include "hyfcq/actuator_bridge/offboard_sequencer.hpp"

#include <gtest/gtest.h>

namespace hyfcq::actuator_bridge {
namespace {

constexpr int64_t kMs = 1'000'000;

px4::VehicleStatus status(uint8_t nav_state, uint8_t arming_state) {
  px4::VehicleStatus s;
  s.nav_state = nav_state;
  s.arming_state = arming_state;
  return s;
}

const px4::VehicleStatus kPosctlDisarmed = status(px4::kNavStatePosctl, px4::kArmingStateStandby);
const px4::VehicleStatus kOffboardArmed = status(px4::kNavStateOffboard, px4::kArmingStateArmed);
const px4::VehicleStatus kOffboardDisarmed =
    status(px4::kNavStateOffboard, px4::kArmingStateStandby);

/// Drives the sequencer with a 50 Hz timer and a 5 Hz status feed; collects what it sends.
struct Harness {
  explicit Harness(OffboardSequencerConfig config = {}) : seq(config) {}

  /// Runs until `until_ns`; `px4` is the status PX4 reports (nullptr: PX4 silent).
  void run(int64_t until_ns, const px4::VehicleStatus* px4, bool wanted = true) {
    for (; now_ns <= until_ns; now_ns += 20 * kMs) {
      if (px4 && now_ns % (200 * kMs) == 0) seq.on_status(*px4, now_ns);
      OffboardStep s = seq.step(now_ns, wanted);
      if (s.control_mode) {
        ++modes;
        EXPECT_TRUE(s.control_mode->body_rate);
        EXPECT_FALSE(s.control_mode->position || s.control_mode->velocity ||
                     s.control_mode->acceleration || s.control_mode->attitude ||
                     s.control_mode->actuator);
        if (last_mode_ns >= 0) max_gap_ns = std::max(max_gap_ns, now_ns - last_mode_ns);
        last_mode_ns = now_ns;
      }
      for (const auto& c : s.commands) commands.push_back({now_ns, c});
    }
  }
  /// The handshake with a cooperative PX4 (POSCTL disarmed, then OFFBOARD armed), 2 s.
  void run_handshake() {
    run(1000 * kMs, &kPosctlDisarmed);
    run(2000 * kMs, &kOffboardArmed);
  }
  int count(uint32_t command) const {
    int n = 0;
    for (const auto& c : commands) n += c.second.command == command ? 1 : 0;
    return n;
  }

  OffboardSequencer seq;
  int64_t now_ns{0};
  int modes{0};
  int64_t last_mode_ns{-1};
  int64_t max_gap_ns{0};
  std::vector<std::pair<int64_t, px4::VehicleCommand>> commands;
};

TEST(OffboardSequencer, StreamsAtTenHzAndRequestsAfterTenSetpoints) {
  Harness h;
  h.run(2000 * kMs, &kPosctlDisarmed);
  EXPECT_LE(h.max_gap_ns, 100 * kMs);  // >= 10 Hz
  EXPECT_GE(h.modes, 20);
  ASSERT_GE(h.commands.size(), 2u);
  const auto& [t_mode, mode] = h.commands[0];
  const auto& [t_arm, arm] = h.commands[1];
  // First request at the 10th setpoint: 9 periods after the first (t = 0 .. 900 ms).
  EXPECT_EQ(t_mode, 900 * kMs);
  EXPECT_EQ(t_arm, t_mode);
  EXPECT_EQ(mode.command, 176u);
  EXPECT_FLOAT_EQ(mode.param1, 1.0f);
  EXPECT_FLOAT_EQ(mode.param2, 6.0f);
  EXPECT_EQ(arm.command, 400u);
  EXPECT_FLOAT_EQ(arm.param1, 1.0f);
  for (const auto& c : {mode, arm}) {
    EXPECT_EQ(c.target_system, 1);
    EXPECT_EQ(c.target_component, 1);
    EXPECT_EQ(c.source_system, 1);
    EXPECT_EQ(c.source_component, 1);
    EXPECT_TRUE(c.from_external);
    EXPECT_EQ(c.timestamp_us, 900'000u);
  }
  EXPECT_EQ(h.seq.state(), OffboardState::kRequesting);
}

TEST(OffboardSequencer, RetriesOnlyWhatIsUnconfirmedThenActive) {
  Harness h;
  h.run(1000 * kMs, &kPosctlDisarmed);
  ASSERT_EQ(h.commands.size(), 2u);
  // PX4 switched to OFFBOARD but did not arm: only ARM is retried, one interval later.
  h.run(1850 * kMs, &kOffboardDisarmed);
  EXPECT_EQ(h.commands.size(), 2u);
  h.run(2100 * kMs, &kOffboardDisarmed);
  ASSERT_EQ(h.commands.size(), 3u);
  EXPECT_EQ(h.commands[2].second.command, px4::kCmdComponentArmDisarm);
  EXPECT_EQ(h.commands[2].first, 1900 * kMs);
  h.run(3000 * kMs, &kOffboardArmed);
  EXPECT_EQ(h.seq.state(), OffboardState::kActive);
  const size_t n = h.commands.size();
  h.run(6000 * kMs, &kOffboardArmed);
  EXPECT_EQ(h.commands.size(), n);  // quiet while active
  EXPECT_EQ(h.seq.state(), OffboardState::kActive);
}

TEST(OffboardSequencer, GivesUpAfterMaxAttempts) {
  OffboardSequencerConfig config;
  config.max_attempts = 3;
  Harness h(config);
  h.run(10'000 * kMs, &kPosctlDisarmed);
  EXPECT_EQ(h.count(px4::kCmdDoSetMode), 3);
  EXPECT_EQ(h.count(px4::kCmdComponentArmDisarm), 3);
  EXPECT_EQ(h.seq.state(), OffboardState::kFailed);
  EXPECT_LE(h.max_gap_ns, 100 * kMs);  // still streaming
}

TEST(OffboardSequencer, NoCommandsWithoutStatus) {
  Harness h;
  h.run(3000 * kMs, nullptr);
  EXPECT_TRUE(h.commands.empty());
  EXPECT_GE(h.modes, 30);
  EXPECT_EQ(h.seq.state(), OffboardState::kNoStatus);
}

TEST(OffboardSequencer, NoAutoArmOnlyStreamsAndWaitsForPilot) {
  OffboardSequencerConfig config;
  config.auto_arm = false;
  Harness h(config);
  h.run(3000 * kMs, &kPosctlDisarmed);
  EXPECT_TRUE(h.commands.empty());
  EXPECT_EQ(h.seq.state(), OffboardState::kWaitingPilot);
  h.run(3500 * kMs, &kOffboardArmed);
  EXPECT_EQ(h.seq.state(), OffboardState::kActive);
}

TEST(OffboardSequencer, PilotTakeoverIsNotFought) {
  Harness h;
  h.run_handshake();
  ASSERT_EQ(h.seq.state(), OffboardState::kActive);
  const size_t n = h.commands.size();
  const px4::VehicleStatus posctl_armed = status(px4::kNavStatePosctl, px4::kArmingStateArmed);
  h.run(6000 * kMs, &posctl_armed);
  EXPECT_EQ(h.seq.state(), OffboardState::kPreempted);
  EXPECT_EQ(h.commands.size(), n);
  h.seq.restart();
  h.run(8000 * kMs, &posctl_armed);
  EXPECT_GT(h.count(px4::kCmdDoSetMode), 1);
  EXPECT_EQ(h.count(px4::kCmdComponentArmDisarm), 1);  // already armed: only the mode again
}

TEST(OffboardSequencer, RehandshakesAfterStatusLossAndReturn) {
  Harness h;
  h.run_handshake();
  ASSERT_EQ(h.seq.state(), OffboardState::kActive);
  // PX4 (or the agent) goes away: keep streaming, no commands.
  const size_t n = h.commands.size();
  h.run(5000 * kMs, nullptr);
  EXPECT_EQ(h.seq.state(), OffboardState::kNoStatus);
  EXPECT_EQ(h.commands.size(), n);
  EXPECT_EQ(h.seq.stats().status_losses, 1u);
  EXPECT_LE(h.max_gap_ns, 100 * kMs);
  // PX4 rebooted: disarmed, not offboard. A fresh warm-up of 10 setpoints, then requests.
  const int64_t back_ns = h.now_ns;
  h.run(7000 * kMs, &kPosctlDisarmed);
  ASSERT_GE(h.commands.size(), n + 2);
  EXPECT_EQ(h.commands[n].second.command, px4::kCmdDoSetMode);
  EXPECT_GE(h.commands[n].first, back_ns + 900 * kMs);
  EXPECT_EQ(h.seq.stats().handshakes_started, 2u);
}

TEST(OffboardSequencer, SuspendsWhenNotWantedAndResumes) {
  Harness h;
  h.run_handshake();
  const size_t n = h.commands.size();
  const px4::VehicleStatus loiter = status(px4::kNavStateAutoLoiter, px4::kArmingStateArmed);
  h.run(5000 * kMs, &loiter, /*wanted=*/false);
  EXPECT_EQ(h.seq.state(), OffboardState::kSuspended);
  EXPECT_EQ(h.commands.size(), n);  // the hold is not fought
  h.run(7000 * kMs, &loiter, /*wanted=*/true);
  EXPECT_GT(h.commands.size(), n);
  EXPECT_EQ(h.commands[n].second.command, px4::kCmdDoSetMode);
}

}  // namespace
}  // namespace hyfcq::actuator_bridge
