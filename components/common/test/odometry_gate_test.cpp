#include "hyfcq/common/odometry_gate.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace hyfcq {
namespace {

constexpr int64_t kMs = 1'000'000;

OdometrySample at(int64_t stamp_ms, double x, double vx = 1.0) {
  OdometrySample s;
  s.stamp_ns = stamp_ms * kMs;
  s.position_m = {x, 0.0, 0.5};
  s.velocity_mps = {vx, 0.0, 0.0};
  return s;
}

TEST(OdometryGate, AcceptsAPlausibleStream) {
  OdometryGate gate;
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(gate.check(at(10 * i, 0.01 * i), 10 * i * kMs), OdometryVerdict::kAccepted) << i;
  }
  EXPECT_EQ(gate.count(OdometryVerdict::kAccepted), 100u);
  EXPECT_EQ(gate.rejected(), 0u);
}

TEST(OdometryGate, RejectsNonFiniteAndBadQuaternions) {
  OdometryGate gate;
  OdometrySample s = at(0, 0.0);
  s.velocity_mps.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(gate.check(s, 0), OdometryVerdict::kNonFinite);
  s = at(0, 0.0);
  s.angular_velocity_radps.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(gate.check(s, 0), OdometryVerdict::kNonFinite);
  s = at(0, 0.0);
  s.orientation_wxyz = {0.9, 0.0, 0.0, 0.0};  // norm 0.9
  EXPECT_EQ(gate.check(s, 0), OdometryVerdict::kBadQuaternion);
  EXPECT_NE(gate.last_reason().find("quaternion norm 0.900"), std::string::npos)
      << gate.last_reason();
  s.orientation_wxyz = {0.6, 0.8, 0.0, 0.0};  // unit, not identity
  EXPECT_EQ(gate.check(s, 0), OdometryVerdict::kAccepted);
  EXPECT_EQ(gate.count(OdometryVerdict::kNonFinite), 2u);
  EXPECT_EQ(gate.count(OdometryVerdict::kBadQuaternion), 1u);
  EXPECT_EQ(gate.rejected(), 3u);
}

TEST(OdometryGate, RejectsStampsFromTheFutureDuplicatesAndReordering) {
  OdometryGate gate;
  EXPECT_EQ(gate.check(at(200, 0.0), 100 * kMs), OdometryVerdict::kFromTheFuture);  // 0.1 s ahead
  EXPECT_EQ(gate.check(at(120, 0.0), 100 * kMs), OdometryVerdict::kAccepted);       // 20 ms ahead
  EXPECT_EQ(gate.check(at(120, 0.0), 130 * kMs), OdometryVerdict::kDuplicate);
  EXPECT_EQ(gate.check(at(110, 0.0), 130 * kMs), OdometryVerdict::kOutOfOrder);
  EXPECT_NE(gate.last_reason().find("out of order"), std::string::npos);
  EXPECT_EQ(gate.check(at(130, 0.01), 140 * kMs), OdometryVerdict::kAccepted);
  EXPECT_EQ(gate.count(OdometryVerdict::kFromTheFuture), 1u);
  EXPECT_EQ(gate.count(OdometryVerdict::kDuplicate), 1u);
  EXPECT_EQ(gate.count(OdometryVerdict::kOutOfOrder), 1u);
  ASSERT_TRUE(gate.last_accepted());
  EXPECT_EQ(gate.last_accepted()->stamp_ns, 130 * kMs);
}

TEST(OdometryGate, RejectsAPhysicallyImpossibleSpeed) {
  OdometryGate gate;
  EXPECT_EQ(gate.check(at(0, 0.0, 25.0), 0), OdometryVerdict::kTooFast);
  EXPECT_EQ(gate.check(at(0, 0.0, 9.0), 0), OdometryVerdict::kAccepted);
}

TEST(OdometryGate, RejectsAFiniteJumpAndKeepsTheReference) {
  OdometryGate gate;
  ASSERT_EQ(gate.check(at(0, 1.0), 0), OdometryVerdict::kAccepted);
  // 40 m in 10 ms with valid floats: corrupted, not physical (bound 10 m/s * 0.01 s + 0.3 m).
  EXPECT_EQ(gate.check(at(10, 41.0), 10 * kMs), OdometryVerdict::kJump);
  EXPECT_NE(gate.last_reason().find("jumped 40.00 m"), std::string::npos) << gate.last_reason();
  // The true stream goes on against the kept reference.
  EXPECT_EQ(gate.check(at(20, 1.02), 20 * kMs), OdometryVerdict::kAccepted);
  // A step just inside the bound passes, just outside does not.
  EXPECT_EQ(gate.check(at(30, 1.02 + 0.39), 30 * kMs), OdometryVerdict::kAccepted);
  EXPECT_EQ(gate.check(at(40, 1.41 + 0.41), 40 * kMs), OdometryVerdict::kJump);
  // After a 2 s gap the allowed step is 20.3 m.
  EXPECT_EQ(gate.check(at(2030, 15.0), 2030 * kMs), OdometryVerdict::kAccepted);
  EXPECT_EQ(gate.count(OdometryVerdict::kJump), 2u);
}

TEST(OdometryGate, IsolatedJumpsInterleavedWithTrueSamplesNeverReanchor) {
  OdometryGate gate;
  int jumps = 0;
  for (int i = 0; i < 200; ++i) {
    const bool corrupt = i % 2 == 1;  // every other sample 40 m off, all agreeing with each other
    const OdometryVerdict v = gate.check(at(10 * i, corrupt ? 40.0 : 0.0, 0.0), 10 * i * kMs);
    if (corrupt) {
      EXPECT_EQ(v, OdometryVerdict::kJump) << i;
      ++jumps;
    } else {
      EXPECT_EQ(v, OdometryVerdict::kAccepted) << i;
    }
  }
  EXPECT_EQ(gate.count(OdometryVerdict::kJump), static_cast<uint64_t>(jumps));
  EXPECT_EQ(gate.count(OdometryVerdict::kAcceptedReanchored), 0u);
  EXPECT_NEAR(gate.last_accepted()->position_m.x(), 0.0, 1e-12);
}

TEST(OdometryGate, ReanchorsOnAConsistentRelocatedStream) {
  OdometryGateConfig config;
  config.reanchor_after = 3;
  OdometryGate gate(config);
  ASSERT_EQ(gate.check(at(0, 0.0), 0), OdometryVerdict::kAccepted);
  // The estimator relocated by 5 m without saying so: two rejections, then the third agreeing
  // sample re-anchors the gate.
  EXPECT_EQ(gate.check(at(10, 5.00), 10 * kMs), OdometryVerdict::kJump);
  EXPECT_EQ(gate.check(at(20, 5.01), 20 * kMs), OdometryVerdict::kJump);
  EXPECT_EQ(gate.check(at(30, 5.02), 30 * kMs), OdometryVerdict::kAcceptedReanchored);
  EXPECT_EQ(gate.check(at(40, 5.03), 40 * kMs), OdometryVerdict::kAccepted);
  // Random (disagreeing) jumps do not re-anchor it.
  EXPECT_EQ(gate.check(at(50, 30.0), 50 * kMs), OdometryVerdict::kJump);
  EXPECT_EQ(gate.check(at(60, -30.0), 60 * kMs), OdometryVerdict::kJump);
  EXPECT_EQ(gate.check(at(70, 30.0), 70 * kMs), OdometryVerdict::kJump);
  EXPECT_EQ(gate.check(at(80, -30.0), 80 * kMs), OdometryVerdict::kJump);
  EXPECT_EQ(gate.check(at(90, 5.05), 90 * kMs), OdometryVerdict::kAccepted);
}

TEST(OdometryGate, AnEstimatorResetReanchorsAtOnce) {
  OdometryGate gate;
  ASSERT_EQ(gate.check(at(0, 0.0), 0), OdometryVerdict::kAccepted);
  OdometrySample s = at(10, 8.0);
  s.reset_counter = 1;
  EXPECT_EQ(gate.check(s, 10 * kMs), OdometryVerdict::kAcceptedReanchored);
  EXPECT_EQ(gate.check(at(20, 0.0), 20 * kMs), OdometryVerdict::kAcceptedReanchored);  // counter 0
  EXPECT_STREQ(to_string(OdometryVerdict::kJump), "jump");
}

}  // namespace
}  // namespace hyfcq
