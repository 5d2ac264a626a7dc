// The lift-off spool against a 1-D vertical plant that differs from what the spool assumes:
// a PX4-like quadratic thrust curve (THR_MDL_FAC 0.68, not the linear map of the derivation),
// a 40 ms thrust delay, odometry 15 ms old with white noise, and a ground that carries the
// vehicle until the thrust passes the weight.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>
#include <stdexcept>

#include "hyfcq/aerial_tracker/liftoff_spool.hpp"

namespace hyfcq::aerial_tracker {
namespace {

constexpr double kG = 9.81;
constexpr int64_t kMs = 1'000'000;

/// Thrust as a fraction of its maximum for throttle u (PX4's THR_MDL_FAC model).
double thrust_fraction(double u, double k3 = 0.68) { return (1.0 - k3) * u + k3 * u * u; }

/// 1-D vertical plant at 1 kHz; odometry at 100 Hz.
struct VerticalPlant {
  double hover_throttle{0.45};
  bool tethered{false};          ///< true: the ground never lets go
  double thrust_delay_s{0.04};
  double latency_s{0.015};
  double sigma_z_m{0.01};
  double sigma_vz_mps{0.02};
  double z{0.0}, vz{0.0};
  std::deque<double> throttle_queue;  ///< one entry per ms
  std::deque<std::pair<double, double>> odometry_queue;
  std::mt19937 rng{7};

  /// Advances one millisecond with the commanded throttle u.
  void step_ms(double u) {
    throttle_queue.push_back(u);
    double applied = 0.0;
    if (throttle_queue.size() > static_cast<size_t>(thrust_delay_s * 1000.0)) {
      applied = throttle_queue.front();
      throttle_queue.pop_front();
    }
    const double acc = kG * thrust_fraction(applied) / thrust_fraction(hover_throttle) - kG;
    const bool on_ground = z <= 0.0 && (tethered || acc <= 0.0);
    if (on_ground) {
      z = 0.0;
      vz = 0.0;
    } else {
      vz += acc * 1e-3;
      z += vz * 1e-3;
    }
    odometry_queue.emplace_back(z, vz);
    if (odometry_queue.size() > static_cast<size_t>(latency_s * 1000.0)) odometry_queue.pop_front();
  }
  /// The odometry sample the vehicle sends now: latency_s old, with noise.
  std::pair<double, double> odometry() {
    std::normal_distribution<double> nz(0.0, sigma_z_m), nv(0.0, sigma_vz_mps);
    const auto& [zo, vo] = odometry_queue.front();
    return {zo + nz(rng), vo + nv(rng)};
  }
};

struct SpoolRun {
  SpoolPhase phase{SpoolPhase::kIdle};
  double measured_hover{0.0};
  double time_to_liftoff_s{0.0};
  double z_at_detection_m{0.0};
};

/// Runs the spool on the plant (control at 100 Hz with the odometry) for at most max_s.
SpoolRun run_spool(VerticalPlant& plant, double guess, double max_s = 10.0,
                   const LiftoffSpoolConfig& config = LiftoffSpoolConfig{}) {
  LiftoffSpool spool(config);
  spool.start(guess, 0);
  double u = spool.throttle();
  SpoolRun run;
  for (int ms = 1; ms <= static_cast<int>(max_s * 1000.0); ++ms) {
    plant.step_ms(u);
    if (ms % 10 != 0) continue;
    const double vz = plant.odometry().second;
    u = spool.step(vz, ms * kMs);
    if (spool.phase() != SpoolPhase::kSpooling) {
      run.phase = spool.phase();
      run.measured_hover = spool.measured_hover_throttle();
      run.time_to_liftoff_s = ms * 1e-3;
      run.z_at_detection_m = plant.z;
      return run;
    }
  }
  run.phase = spool.phase();
  return run;
}

TEST(LiftoffSpool, MeasuresTheHoverThrottleWhateverTheGuess) {
  // The true hover throttle is 0.45 (vehicle_sim's value) and the guess 0.30, 0.45 or 0.55.
  for (double guess : {0.30, 0.45, 0.55}) {
    VerticalPlant plant;
    const SpoolRun run = run_spool(plant, guess);
    ASSERT_EQ(run.phase, SpoolPhase::kLifted) << "guess " << guess;
    EXPECT_NEAR(run.measured_hover, 0.45, 0.015) << "guess " << guess;
    EXPECT_LT(run.z_at_detection_m, 0.03) << "detected within a few cm of the ground";
  }
}

TEST(LiftoffSpool, MeasuresDifferentVehicles) {
  for (double hover : {0.25, 0.35, 0.6}) {
    VerticalPlant plant;
    plant.hover_throttle = hover;
    const SpoolRun run = run_spool(plant, 0.30);
    ASSERT_EQ(run.phase, SpoolPhase::kLifted) << "hover " << hover;
    if (hover < 0.7 * 0.30) continue;  // below the ramp start only an upper bound is known
    EXPECT_NEAR(run.measured_hover, hover, 0.015) << "hover " << hover;
  }
}

TEST(LiftoffSpool, LightVehicleLiftsAtTheRampStartAndGivesAnUpperBound) {
  VerticalPlant plant;
  plant.hover_throttle = 0.15;
  const SpoolRun run = run_spool(plant, 0.30);
  ASSERT_EQ(run.phase, SpoolPhase::kLifted);
  EXPECT_LT(run.time_to_liftoff_s, 0.6);
  EXPECT_GE(run.measured_hover, 0.15);
  EXPECT_LE(run.measured_hover, 0.7 * 0.30 + 1e-9);
}

TEST(LiftoffSpool, NoLiftOffFromNoiseAndZeroThrottleWhenStuck) {
  // A tethered vehicle never climbs: odometry noise alone must not count as a lift-off, and at
  // max_throttle the spool gives up with zero throttle.
  VerticalPlant plant;
  plant.tethered = true;
  plant.sigma_vz_mps = 0.03;  // more than vehicle_sim's 0.02
  LiftoffSpool spool;
  spool.start(0.30, 0);
  double u = spool.throttle();
  int ms = 0;
  for (; ms < 20'000 && spool.phase() == SpoolPhase::kSpooling; ++ms) {
    plant.step_ms(u);
    if (ms % 10 != 0) continue;
    u = spool.step(plant.odometry().second, ms * kMs);
  }
  EXPECT_EQ(spool.phase(), SpoolPhase::kFailed);
  EXPECT_DOUBLE_EQ(u, 0.0);
  // (0.8 - 0.21) / 0.1 per s = 5.9 s of ramp.
  EXPECT_NEAR(ms * 1e-3, 5.9, 0.05);
  EXPECT_DOUBLE_EQ(spool.step(0.0, (ms + 10) * kMs), 0.0) << "stays failed";
}

TEST(LiftoffSpool, RampAndTheHoverThrottleBehindTheLiftOff) {
  LiftoffSpoolConfig config;
  config.climb.filter_tau_s = 0.0;  // no filter: the sample is the speed
  config.climb.samples = 1;
  LiftoffSpool spool(config);
  EXPECT_EQ(spool.phase(), SpoolPhase::kIdle);
  spool.start(0.4, 100 * kMs);
  EXPECT_DOUBLE_EQ(spool.throttle(), 0.28);
  EXPECT_NEAR(spool.step(0.0, 600 * kMs), 0.33, 1e-12);
  EXPECT_EQ(spool.phase(), SpoolPhase::kSpooling);
  EXPECT_NEAR(spool.step(0.06, 1100 * kMs), 0.38, 1e-12);
  EXPECT_EQ(spool.phase(), SpoolPhase::kLifted);
  EXPECT_NEAR(spool.liftoff_throttle(), 0.38, 1e-12);
  // 0.38 - 0.1 (sqrt(2 0.05 0.38 / (9.81 0.1)) + 0.04) = 0.38 - 0.1 (0.1968 + 0.04)
  EXPECT_NEAR(spool.measured_hover_throttle(), 0.38 - 0.1 * (std::sqrt(0.0380 / 0.981) + 0.04),
              1e-9);
  EXPECT_NEAR(spool.step(1.0, 1200 * kMs), 0.38, 1e-12) << "after lift-off: the lift throttle";
  spool.reset();
  EXPECT_EQ(spool.phase(), SpoolPhase::kIdle);
}

TEST(LiftoffSpool, OneFastSampleIsNotALiftOffAndNonFiniteInputIsIgnored) {
  LiftoffSpool spool;
  spool.start(0.3, 0);
  spool.step(std::nan(""), 10 * kMs);
  EXPECT_EQ(spool.phase(), SpoolPhase::kSpooling);
  spool.step(1.0, 20 * kMs);  // one outlier: filtered 0.28 m/s, above v_detect once
  EXPECT_EQ(spool.phase(), SpoolPhase::kSpooling);
  spool.step(0.0, 30 * kMs);  // filtered 0.2 m/s: still above, the second sample in a row
  EXPECT_EQ(spool.phase(), SpoolPhase::kLifted);
}

TEST(LiftoffSpool, FollowsTheRequestStartsOnceAndNeverRestartsInTheAir) {
  LiftoffSpoolConfig config;
  config.climb.filter_tau_s = 0.0;
  config.climb.samples = 1;
  LiftoffSpool spool(config);
  SpoolRequest r;
  r.hover_guess = 0.4;
  r.setpoint_fresh = true;
  r.requested = false;
  EXPECT_EQ(spool.follow(r), SpoolEvent::kNone) << "no request, no spool";
  EXPECT_FALSE(spool.owns_throttle());
  r.setpoint_fresh = false;
  r.requested = true;
  EXPECT_EQ(spool.follow(r), SpoolEvent::kNone) << "a stale request starts nothing";
  r.setpoint_fresh = true;
  r.odometry_stamp_ns = 1 * kMs;
  r.now_ns = 100 * kMs;
  EXPECT_EQ(spool.follow(r), SpoolEvent::kStarted);
  EXPECT_TRUE(spool.owns_throttle());
  EXPECT_DOUBLE_EQ(spool.throttle(), 0.28);
  // A new odometry sample steps the ramp; the same sample again does not (samples, not ticks).
  r.odometry_stamp_ns = 2 * kMs;
  r.now_ns = 600 * kMs;
  EXPECT_EQ(spool.follow(r), SpoolEvent::kNone);
  EXPECT_NEAR(spool.throttle(), 0.33, 1e-12);
  r.now_ns = 1100 * kMs;
  EXPECT_EQ(spool.follow(r), SpoolEvent::kNone);
  EXPECT_NEAR(spool.throttle(), 0.33, 1e-12) << "no new sample: no step";
  r.odometry_stamp_ns = 3 * kMs;
  r.vz_mps = 0.06;
  EXPECT_EQ(spool.follow(r), SpoolEvent::kLifted);
  EXPECT_FALSE(spool.owns_throttle()) << "the law takes over at the lift-off";
  // The request is still up (the mode manager has not seen the lift-off yet): no second spool.
  for (int i = 0; i < 5; ++i) {
    r.odometry_stamp_ns += 10 * kMs;
    r.now_ns += 10 * kMs;
    EXPECT_EQ(spool.follow(r), SpoolEvent::kNone);
    EXPECT_EQ(spool.phase(), SpoolPhase::kLifted);
  }
  // The request drops: ready for the next take-off, which starts a new spool.
  r.requested = false;
  EXPECT_EQ(spool.follow(r), SpoolEvent::kNone);
  EXPECT_EQ(spool.phase(), SpoolPhase::kIdle);
  r.requested = true;
  EXPECT_EQ(spool.follow(r), SpoolEvent::kStarted);
}

TEST(LiftoffSpool, AStaleSetpointEndsTheSpoolAndAFailureHoldsUntilTheRequestDrops) {
  LiftoffSpool spool;
  SpoolRequest r;
  r.hover_guess = 0.3;
  r.setpoint_fresh = true;
  r.requested = true;
  ASSERT_EQ(spool.follow(r), SpoolEvent::kStarted);
  r.setpoint_fresh = false;
  r.now_ns = 10 * kMs;
  EXPECT_EQ(spool.follow(r), SpoolEvent::kEndedStale);
  EXPECT_EQ(spool.phase(), SpoolPhase::kIdle);
  EXPECT_FALSE(spool.owns_throttle());
  // Fresh again with the request: a new spool; on the ground for good, it fails.
  r.setpoint_fresh = true;
  ASSERT_EQ(spool.follow(r), SpoolEvent::kStarted);
  SpoolEvent last = SpoolEvent::kNone;
  for (int ms = 10; ms <= 8000 && last != SpoolEvent::kFailed; ms += 10) {
    r.odometry_stamp_ns = ms * kMs;
    r.now_ns = (10 + ms) * kMs;
    last = spool.follow(r);
  }
  EXPECT_EQ(last, SpoolEvent::kFailed);
  EXPECT_TRUE(spool.owns_throttle()) << "failed: the spool holds zero throttle";
  EXPECT_DOUBLE_EQ(spool.throttle(), 0.0);
  r.odometry_stamp_ns += 10 * kMs;
  EXPECT_EQ(spool.follow(r), SpoolEvent::kNone) << "a failure is reported once";
  EXPECT_EQ(spool.phase(), SpoolPhase::kFailed) << "and held while the request stays";
  r.requested = false;
  spool.follow(r);
  EXPECT_EQ(spool.phase(), SpoolPhase::kIdle);
}

TEST(LiftoffSpool, ValidatesItsConfig) {
  EXPECT_TRUE(LiftoffSpoolConfig{}.validate().empty());
  LiftoffSpoolConfig c;
  c.rate_per_s = 0.0;
  EXPECT_FALSE(c.validate().empty());
  EXPECT_THROW(LiftoffSpool{c}, std::invalid_argument);
  c = LiftoffSpoolConfig{};
  c.start_fraction = 1.5;
  EXPECT_FALSE(c.validate().empty());
  c = LiftoffSpoolConfig{};
  c.max_throttle = std::nan("");
  EXPECT_FALSE(c.validate().empty());
  EXPECT_STREQ(to_string(SpoolPhase::kFailed), "failed");
}

}  // namespace
}  // namespace hyfcq::aerial_tracker
