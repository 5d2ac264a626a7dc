// The fault-campaign judge on hand-made observations: the rules that decide the campaign
// tables (survived, recovered, safe state, detection, the vehicle_command rate limit).
#include "fault_judge.hpp"

#include <gtest/gtest.h>

namespace hyfcq::cli {
namespace {

constexpr double kFaultS = 10.0;

/// A ground-truth sample at (0, 0, z), armed and in offboard, no collision.
SimSample sim(double t, bool on_ground, double speed_mps, double z_m) {
  return SimSample{t, 0.0, 0.0, z_m, speed_mps, on_ground, /*armed=*/true, /*offboard=*/true, 0};
}

/// A run that ended well: the fault fired at kFaultS and cleared at clear_s, the deployment
/// exited 0 with success, GOAL_REACHED came after the clearing.
Result finished_run(double clear_s) {
  Result r;
  r.triggered = true;
  r.fault_s = kFaultS;
  r.clear_s = clear_s;
  r.launch_exit = 0;
  r.mission_success = true;
  return r;
}

/// Ground truth at 20 Hz from t0 to t1, on the ground or in the air, at one speed.
void fill_sim(Observed& obs, double t0, double t1, bool on_ground, double speed_mps, double z_m) {
  for (double t = t0; t <= t1 + 1e-9; t += 0.05) obs.sim.push_back(sim(t, on_ground, speed_mps, z_m));
}

Scenario aerial_tracker_kill() {
  Scenario sc;
  sc.hold = true;
  sc.hold_only_in_air = true;
  sc.deadline_s = 2.0;
  return sc;
}

TEST(FaultJudge, AnAerialTrackerFaultAfterTheTouchdownOwesNoSafeState) {
  // Killed 0.6 s after the touchdown; restarted after 2.03 s; the crawl goes on at 0.13 m/s.
  Observed obs;
  fill_sim(obs, 5.0, kFaultS + 2.0, true, 0.0, 0.0);
  fill_sim(obs, kFaultS + 2.05, kFaultS + 4.0, true, 0.13, 0.0);
  obs.status.push_back({kFaultS + 2.1, MissionState::kCrawlTracking, "trajectory accepted"});
  obs.status.push_back({kFaultS + 3.0, MissionState::kGoalReached, "goal within tolerance"});
  Result r = finished_run(kFaultS + 2.03);
  judge(aerial_tracker_kill(), obs, r);
  EXPECT_FALSE(r.hold_required);
  EXPECT_TRUE(r.survived) << r.safe_detail;
  EXPECT_TRUE(r.recovered);
  EXPECT_NE(r.safe_detail.find("on the ground at the fault"), std::string::npos) << r.safe_detail;
  EXPECT_NEAR(r.recover_s, 2.1 - 2.03, 1e-9);
}

TEST(FaultJudge, TheSameFaultInTheAirMustHoverSlowly) {
  Observed obs;
  fill_sim(obs, 5.0, kFaultS + 2.0, false, 0.2, 1.0);
  fill_sim(obs, kFaultS + 2.05, kFaultS + 4.0, false, 0.8, 1.0);  // flying on, fast
  Result r = finished_run(kFaultS + 2.03);
  judge(aerial_tracker_kill(), obs, r);
  EXPECT_TRUE(r.hold_required);
  EXPECT_FALSE(r.safe);
  EXPECT_FALSE(r.survived);
  EXPECT_NE(r.safe_detail.find("in the air, speed 0.80"), std::string::npos) << r.safe_detail;
}

TEST(FaultJudge, OtherHoldFaultsOweTheSafeStateOnTheGroundToo) {
  // The planner killed while crawling: moving at 0.13 m/s after the deadline is not at rest.
  Scenario sc = aerial_tracker_kill();
  sc.hold_only_in_air = false;
  Observed obs;
  fill_sim(obs, 5.0, kFaultS + 4.0, true, 0.13, 0.0);
  Result r = finished_run(kFaultS + 2.03);
  judge(sc, obs, r);
  EXPECT_TRUE(r.hold_required);
  EXPECT_FALSE(r.survived);
  // At rest from the deadline on: safe.
  Observed still;
  fill_sim(still, 5.0, kFaultS + 1.0, true, 0.3, 0.0);
  fill_sim(still, kFaultS + 1.05, kFaultS + 4.0, true, 0.02, 0.0);
  r = finished_run(kFaultS + 2.03);
  judge(sc, still, r);
  EXPECT_TRUE(r.survived) << r.safe_detail;
  // A fault cleared before the deadline owes nothing; with no ground truth at all it fails.
  r = finished_run(kFaultS + 1.5);
  judge(sc, obs, r);
  EXPECT_EQ(r.safe_detail, "cleared before the deadline");
  EXPECT_TRUE(r.survived);
  Observed empty;
  r = finished_run(kFaultS + 3.0);
  judge(sc, empty, r);
  EXPECT_FALSE(r.survived);
  EXPECT_EQ(r.safe_detail, "no ground truth between the deadline and the clearing");
}

TEST(FaultJudge, MoreThanFiveVehicleCommandsInOneSecondIsNotSurvived) {
  Observed obs;
  fill_sim(obs, 5.0, 20.0, true, 0.0, 0.0);
  for (int i = 0; i < 5; ++i) obs.vehicle_commands.push_back(12.0 + 0.19 * i);
  Result r = finished_run(kFaultS + 1.0);
  judge(Scenario{}, obs, r);
  EXPECT_EQ(r.max_commands_per_s, 5);
  EXPECT_TRUE(r.survived);
  obs.vehicle_commands.push_back(12.95);  // a sixth within 1 s of the first
  r = finished_run(kFaultS + 1.0);
  judge(Scenario{}, obs, r);
  EXPECT_EQ(r.max_commands_per_s, 6);
  EXPECT_FALSE(r.survived);
  EXPECT_EQ(max_in_window({3.0, 1.0, 2.0, 1.5}, 1.0), 2) << "[1, 2) holds 1.0 and 1.5";
  EXPECT_EQ(max_in_window({}, 1.0), 0);
}

TEST(FaultJudge, DetectionIsTheFirstSignWithinFiveSecondsAndRecoveryNeedsTheGoal) {
  Observed obs;
  fill_sim(obs, 5.0, 20.0, true, 0.0, 0.0);
  obs.status.push_back({kFaultS + 0.4, MissionState::kHold, "planner lost"});
  obs.watchdog_trips.push_back({kFaultS - 3.0, 1});
  obs.watchdog_trips.push_back({kFaultS + 0.1, 2});
  obs.stale_reports.push_back({kFaultS + 6.0, "ground_tracker: stale setpoint"});
  obs.status.push_back({kFaultS + 3.0, MissionState::kReplan, "planner alive again"});
  obs.status.push_back({kFaultS + 3.1, MissionState::kCrawlTracking, "trajectory accepted"});
  Result r = finished_run(kFaultS + 2.0);
  judge(Scenario{}, obs, r);
  EXPECT_NEAR(r.detect_s, 0.1, 1e-9);
  EXPECT_EQ(r.detected_by, "bridge watchdog trip");
  EXPECT_NEAR(r.recover_s, 1.1, 1e-9);
  EXPECT_FALSE(r.goal_after_clear);
  EXPECT_FALSE(r.recovered) << "no GOAL_REACHED after the clearing";
  obs.status.push_back({kFaultS + 9.0, MissionState::kGoalReached, ""});
  r = finished_run(kFaultS + 2.0);
  judge(Scenario{}, obs, r);
  EXPECT_TRUE(r.recovered);
  r = finished_run(kFaultS + 2.0);
  r.launch_exit = 1;
  judge(Scenario{}, obs, r);
  EXPECT_FALSE(r.recovered) << "the deployment must end by itself with status 0";
}

TEST(FaultJudge, OnTheGroundAtUsesTheLastSampleBeforeTheTime) {
  Observed obs;
  EXPECT_TRUE(on_ground_at(obs, 1.0)) << "no sample: at the start, on the ground";
  obs.sim.push_back(sim(1.0, true, 0.0, 0.0));
  obs.sim.push_back(sim(2.0, false, 0.3, 0.5));
  obs.sim.push_back(sim(3.0, true, 0.0, 0.0));
  EXPECT_TRUE(on_ground_at(obs, 1.5));
  EXPECT_FALSE(on_ground_at(obs, 2.0));
  EXPECT_FALSE(on_ground_at(obs, 2.9));
  EXPECT_TRUE(on_ground_at(obs, 3.5));
}

}  // namespace
}  // namespace hyfcq::cli
