// Unit tests of the improved ground tracker: the crawl-map RLS, the reference yaw-rate
// feed-forward, the latency prediction, and that the paper's law is unchanged by the new path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <utility>
#include <vector>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/ground_tracker/adaptive_ground_controller.hpp"
#include "hyfcq/ground_tracker/ground_controller.hpp"
#include "hyfcq/ground_tracker/speed_map_estimator.hpp"
#include "support/config_cases.hpp"

namespace hyfcq::ground_tracker {
namespace {

using hyfcq::testing::config_with;
using hyfcq::testing::expect_each_rejected;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int64_t kTickNs = 10'000'000;  // 100 Hz
constexpr double kTickS = 0.01;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// ------------------------------------------------------------------ the crawl-map RLS

/// A crawler speed that follows V = a F + b through a first-order lag (time constant tau),
/// measured with Gaussian noise; the throttle steps between levels every `hold_s`.
struct SyntheticCrawler {
  double slope_mps{5.7};
  double offset_mps{0.0016};
  double tau_s{0.2};
  double noise_mps{0.02};
  double speed_mps{0.0};
  std::mt19937 rng{7};

  double step(double throttle) {
    speed_mps += (1.0 - std::exp(-kTickS / tau_s)) * (slope_mps * throttle + offset_mps - speed_mps);
    std::normal_distribution<double> noise(0.0, noise_mps);
    return speed_mps + noise(rng);
  }
};

/// Runs `seconds` of command steps (the levels in turn, each held `hold_s`) through the
/// estimator; `plant(command)` gives the measurement one tick later. Returns the used samples.
template <class Plant>
uint64_t drive_levels(SpeedMapEstimator& est, const std::vector<double>& levels, double hold_s,
                      double seconds, int64_t& t_ns, Plant&& plant) {
  const uint64_t used_before = est.used_count();
  const int ticks = static_cast<int>(seconds / kTickS);
  for (int k = 0; k < ticks; ++k) {
    const double command = levels[static_cast<size_t>(k * kTickS / hold_s) % levels.size()];
    // Command at t, measured at t + 1 tick (it reflects the command held over the tick).
    est.record_command(t_ns, command);
    t_ns += kTickNs;
    est.add_measurement(t_ns, plant(command));
  }
  return est.used_count() - used_before;
}

/// Runs `seconds` of throttle steps through the estimator; returns the number of used samples.
uint64_t drive(SpeedMapEstimator& est, SyntheticCrawler& crawler, double seconds,
               int64_t& t_ns, double hold_s = 1.5) {
  return drive_levels(est, {0.08, 0.12, 0.15, 0.10, 0.13}, hold_s, seconds, t_ns,
                      [&](double throttle) { return crawler.step(throttle); });
}

TEST(SpeedMapEstimator, StartsAtThePaperPrior) {
  const SpeedMapEstimator est;
  EXPECT_DOUBLE_EQ(est.speed_per_throttle_mps(), 6.838);
  EXPECT_DOUBLE_EQ(est.speed_offset_mps(), 0.0016);
  EXPECT_EQ(est.used_count(), 0u);
}

TEST(SpeedMapEstimator, RejectsInvalidConfig) {
  using EstimatorConfig = SpeedMapEstimatorConfig;
  expect_each_rejected<SpeedMapEstimator>({
      config_with(&EstimatorConfig::prior_speed_per_throttle_mps, 20.0),  // above the upper bound
      config_with(&EstimatorConfig::forgetting_factor, 0.0),
      config_with(&EstimatorConfig::max_covariance, EstimatorConfig{}.initial_covariance / 2.0),
  });
}

/// Expects an estimator fed for 30 s to have used more than 1000 quasi-steady samples (else
/// `few_samples_why` is reported) and to be within 2 % of `truth` (`truth_name` in a failure).
void expect_converged(const SpeedMapEstimator& est, uint64_t used, double truth,
                      const char* few_samples_why, const char* truth_name) {
  EXPECT_GT(used, 1000u) << few_samples_why;
  EXPECT_NEAR(est.speed_per_throttle_mps(), truth, 0.02 * truth) << truth_name << " " << truth;
}

TEST(SpeedMapEstimator, ConvergesToTheTrueSlopeFromLaggedNoisyData) {
  for (const double true_slope : {5.7, 6.838, 7.8}) {
    SpeedMapEstimator est;
    SyntheticCrawler crawler;
    crawler.slope_mps = true_slope;
    int64_t t_ns = 0;
    const uint64_t used = drive(est, crawler, 30.0, t_ns);
    expect_converged(est, used, true_slope,
                     "quasi-steady samples must be found between the throttle steps", "true slope");
  }
}

TEST(SpeedMapEstimator, TransientsAreNotPairedAsSteady) {
  SpeedMapEstimator est;
  SyntheticCrawler crawler;
  crawler.slope_mps = 6.838;
  crawler.noise_mps = 0.0;
  int64_t t_ns = 0;
  // 1 s at a steady 0.05 is used ...
  for (int k = 0; k < 100; ++k) {
    est.record_command(t_ns, 0.05);
    t_ns += kTickNs;
    est.add_measurement(t_ns, crawler.step(0.05));
  }
  ASSERT_GT(est.used_count(), 50u);
  // ... a fast ramp to 0.2 (0.1 s) is not, for as long as it lies in the 0.3 s window.
  for (int k = 1; k <= 30; ++k) {
    const double throttle = std::min(0.2, 0.05 + 0.015 * k);
    est.record_command(t_ns, throttle);
    t_ns += kTickNs;
    const SpeedSampleVerdict v = est.add_measurement(t_ns, crawler.step(throttle));
    if (k >= 3) {
      EXPECT_EQ(v, SpeedSampleVerdict::kNotSteady) << "ramp tick " << k;
    }
  }
}

TEST(SpeedMapEstimator, NoExcitationLeavesEstimateAndCovarianceAlone) {
  SpeedMapEstimator est;
  int64_t t_ns = 0;
  for (int k = 0; k < 10000; ++k) {  // robot standing: throttle 0, speed noise
    est.record_command(t_ns, 0.0);
    t_ns += kTickNs;
    EXPECT_EQ(est.add_measurement(t_ns, 0.01 * std::sin(k)), SpeedSampleVerdict::kLowThrottle);
  }
  EXPECT_DOUBLE_EQ(est.speed_per_throttle_mps(), 6.838);
  EXPECT_DOUBLE_EQ(est.covariance(), est.config().initial_covariance);
}

TEST(SpeedMapEstimator, CovarianceStaysBoundedUnderLongWeakExcitation) {
  SpeedMapEstimatorConfig c;
  c.forgetting_factor = 0.9;  // strong forgetting: without the cap P would grow fast
  SpeedMapEstimator est(c);
  for (int k = 0; k < 200000; ++k) {
    const double f = c.min_throttle_for_update;  // the weakest excitation that is used
    ASSERT_EQ(est.update(f, 6.0 * f + c.speed_offset_mps), SpeedSampleVerdict::kUsed);
    ASSERT_TRUE(std::isfinite(est.covariance()));
    ASSERT_LE(est.covariance(), c.max_covariance);
    ASSERT_GT(est.covariance(), 0.0);
  }
  EXPECT_NEAR(est.speed_per_throttle_mps(), 6.0, 1e-6);
}

TEST(SpeedMapEstimator, SingleOutliersAreRefusedAndDoNotMoveTheEstimate) {
  SpeedMapEstimator est;
  SyntheticCrawler crawler;
  int64_t t_ns = 0;
  drive(est, crawler, 20.0, t_ns);
  const double before = est.speed_per_throttle_mps();
  EXPECT_EQ(est.update(0.12, 5.0), SpeedSampleVerdict::kOutlier);   // a VIO glitch
  EXPECT_EQ(est.update(0.12, -3.0), SpeedSampleVerdict::kOutlier);
  EXPECT_DOUBLE_EQ(est.speed_per_throttle_mps(), before);
  EXPECT_EQ(est.covariance_resets(), 0u);
}

TEST(SpeedMapEstimator, PersistentDisagreementResetsCovarianceAndFollowsTheNewMap) {
  SpeedMapEstimator est;
  // The map drops to 3.4 m/s (e.g. a slippery floor): residual 0.41 m/s at F = 0.12 > 0.3.
  const double f = 0.12;
  for (int k = 0; k < 2000; ++k) est.update(f, 6.838 * f + 0.0016);  // confident prior
  const double confident_p = est.covariance();
  ASSERT_LT(confident_p, est.config().initial_covariance);
  for (int k = 0; k < 500; ++k) est.update(f, 3.4 * f + 0.0016);
  EXPECT_GE(est.covariance_resets(), 1u);
  EXPECT_NEAR(est.speed_per_throttle_mps(), 3.4, 0.05);
}

TEST(SpeedMapEstimator, EstimateStaysWithinItsBounds) {
  SpeedMapEstimator est;
  for (int k = 0; k < 5000; ++k) est.update(0.05, 0.05 * 30.0);  // far too fast
  EXPECT_DOUBLE_EQ(est.speed_per_throttle_mps(), est.config().speed_per_throttle_max_mps);
  for (int k = 0; k < 5000; ++k) est.update(0.05, 0.05 * 0.5);  // far too slow
  EXPECT_DOUBLE_EQ(est.speed_per_throttle_mps(), est.config().speed_per_throttle_min_mps);
}

TEST(SpeedMapEstimator, NonFiniteInputIsRefused) {
  SpeedMapEstimator est;
  EXPECT_FALSE(est.record_command(0, kNaN));
  EXPECT_TRUE(est.record_command(0, 0.1));
  EXPECT_FALSE(est.record_command(0, 0.1)) << "repeated stamp";
  EXPECT_EQ(est.add_measurement(kTickNs, kNaN), SpeedSampleVerdict::kNonFinite);
  EXPECT_EQ(est.add_measurement(kTickNs, std::numeric_limits<double>::infinity()),
            SpeedSampleVerdict::kNonFinite);
  EXPECT_EQ(est.update(kNaN, 0.8), SpeedSampleVerdict::kNonFinite);
  EXPECT_EQ(est.update(0.1, kNaN), SpeedSampleVerdict::kNonFinite);
  EXPECT_EQ(est.add_measurement(-kTickNs, 0.8), SpeedSampleVerdict::kNoHistory);
  EXPECT_DOUBLE_EQ(est.speed_per_throttle_mps(), 6.838);
  EXPECT_TRUE(std::isfinite(est.covariance()));
  EXPECT_EQ(est.used_count(), 0u);
  EXPECT_EQ(est.refused_count(), 5u);
}

// ------------------------------------------------------------------ feed-forward

// ------------------------------------------------------------------ the yaw-gain RLS

/// Runs `seconds` of yaw-rate command steps (both signs, |u| 0.4-1.2 rad/s) through a plant
/// that turns at `gain` x the command through a 0.2 s lag, measured with 0.02 rad/s noise.
uint64_t drive_yaw(SpeedMapEstimator& est, double gain, double seconds, int64_t& t_ns,
                   double level_scale = 1.0) {
  std::vector<double> levels{0.6, -0.9, 1.2, -0.4, 0.8};
  for (double& level : levels) level *= level_scale;
  std::mt19937 rng{11};
  std::normal_distribution<double> noise(0.0, 0.02);
  double rate = 0.0;
  return drive_levels(est, levels, 1.5, seconds, t_ns, [&](double command) {
    rate += (1.0 - std::exp(-kTickS / 0.2)) * (gain * command - rate);
    return rate + noise(rng);
  });
}

TEST(YawGainEstimator, StartsAtOneAndConvergesFromLaggedNoisyData) {
  EXPECT_DOUBLE_EQ(SpeedMapEstimator(yaw_gain_estimator_config({})).speed_per_throttle_mps(), 1.0);
  for (const double true_gain : {0.6, 1.0}) {
    SpeedMapEstimator est(yaw_gain_estimator_config({}));
    int64_t t_ns = 0;
    const uint64_t used = drive_yaw(est, true_gain, 30.0, t_ns);
    expect_converged(est, used, true_gain, "quasi-steady samples of both signs must be used",
                     "true gain");
  }
}

TEST(YawGainEstimator, NoUpdateWithoutExcitation) {
  SpeedMapEstimator est(yaw_gain_estimator_config({}));
  int64_t t_ns = 0;
  // Commands of |u| <= 0.12 rad/s, below the 0.2 rad/s threshold, on a robot with gain 0.5.
  EXPECT_EQ(drive_yaw(est, 0.5, 20.0, t_ns, 0.1), 0u);
  EXPECT_DOUBLE_EQ(est.speed_per_throttle_mps(), 1.0);
  EXPECT_DOUBLE_EQ(est.covariance(), est.config().initial_covariance);
}

TEST(YawGainEstimator, StaysWithinItsBounds) {
  YawGainEstimatorConfig c;
  c.outlier_reset_count = 1;  // follow any disagreement at once: only the bounds hold it
  for (const auto& [true_gain, bound] : {std::pair{0.1, c.gain_min}, std::pair{3.0, c.gain_max}}) {
    SpeedMapEstimator est(yaw_gain_estimator_config(c));
    int64_t t_ns = 0;
    drive_yaw(est, true_gain, 20.0, t_ns);
    EXPECT_DOUBLE_EQ(est.speed_per_throttle_mps(), bound) << "true gain " << true_gain;
    EXPECT_LE(est.covariance(), c.max_covariance);
  }
}

TEST(YawGainEstimator, NonFiniteInputIsRefused) {
  SpeedMapEstimator est(yaw_gain_estimator_config({}));
  int64_t t_ns = 0;
  drive_yaw(est, 0.7, 5.0, t_ns);
  const double before = est.speed_per_throttle_mps();
  ASSERT_LT(before, 0.9) << "the estimate moved towards 0.7 first";
  EXPECT_FALSE(est.record_command(t_ns + kTickNs, kNaN));
  EXPECT_EQ(est.add_measurement(t_ns, kNaN), SpeedSampleVerdict::kNonFinite);
  EXPECT_EQ(est.update(kNaN, 0.5), SpeedSampleVerdict::kNonFinite);
  EXPECT_EQ(est.update(0.5, std::numeric_limits<double>::infinity()),
            SpeedSampleVerdict::kNonFinite);
  EXPECT_DOUBLE_EQ(est.speed_per_throttle_mps(), before);
  YawGainEstimatorConfig bad;
  bad.gain_min = kNaN;
  EXPECT_THROW(SpeedMapEstimator{yaw_gain_estimator_config(bad)}, std::invalid_argument);
}

TEST(YawGainAdaptation, DividesTheCommandedYawRateAndRefusesBadValues) {
  const GroundController law;
  Setpoint sp;
  sp.yaw_rad = 0.05;  // small yaw error, no saturation
  const State st;
  Adaptation a;
  const double unit = law.compute(sp, st, a).body_rates_radps.z();
  a.yaw_rate_effectiveness = 0.5;
  EXPECT_DOUBLE_EQ(law.compute(sp, st, a).body_rates_radps.z(), 2.0 * unit);
  sp.yaw_rad = 1.0;  // 8 rad/s / 0.5: clamped to yaw_rate_max
  EXPECT_DOUBLE_EQ(law.compute(sp, st, a).body_rates_radps.z(), law.config().yaw_rate_max_radps);
  for (const double bad : {kNaN, 0.0, -1.0}) {
    a.yaw_rate_effectiveness = bad;
    const Command c = law.compute(sp, st, a);
    EXPECT_EQ(c.status, Status::kNonFiniteSetpoint);
    EXPECT_EQ(c.body_rates_radps.z(), 0.0);
  }
}

TEST(ReferenceRates, RecoversAConstantYawRateAndStopsAtRest) {
  ReferenceRates ff(0.05, 0.1, 2.0, 0.05, 3.0);
  const Eigen::Vector2d moving(0.8, 0.0);
  double yaw = 3.0;  // crosses ±π: the difference must be wrapped
  for (int k = 0; k < 100; ++k) {
    ff.update(k * kTickNs, wrap_angle(yaw), moving);
    yaw += 0.667 * kTickS;
  }
  EXPECT_NEAR(ff.yaw_rate_radps(), 0.667, 1e-6);
  ff.update(100 * kTickNs, wrap_angle(yaw), Eigen::Vector2d::Zero());
  EXPECT_DOUBLE_EQ(ff.yaw_rate_radps(), 0.0) << "setpoint at rest";

  ReferenceRates unfiltered(0.0, 0.1, 2.0, 0.05, 3.0);
  unfiltered.update(0, 0.0, moving);
  unfiltered.update(kTickNs, 0.004, moving);
  EXPECT_NEAR(unfiltered.yaw_rate_radps(), 0.4, 1e-12);
  unfiltered.update(kTickNs + 1'000'000'000, 0.5, moving);
  EXPECT_DOUBLE_EQ(unfiltered.yaw_rate_radps(), 0.0) << "a 1 s gap restarts";
  unfiltered.update(2 * kTickNs + 1'000'000'000, 0.0, moving);
  EXPECT_DOUBLE_EQ(unfiltered.yaw_rate_radps(), -2.0) << "limited to the yaw-rate cap";
  unfiltered.update(kTickNs, 0.0, moving);
  EXPECT_DOUBLE_EQ(unfiltered.yaw_rate_radps(), 0.0) << "stamps backwards restart";
  unfiltered.update(2 * kTickNs, kNaN, moving);
  EXPECT_DOUBLE_EQ(unfiltered.yaw_rate_radps(), 0.0) << "non-finite input restarts";
}

TEST(ReferenceRates, DifferencesTheVelocityIntoABoundedAcceleration) {
  ReferenceRates rates(0.05, 0.1, 2.0, 0.05, 3.0);
  // Start ramp from rest at 0.4 m/s² along +y: computed at rest too.
  for (int k = 0; k < 100; ++k) rates.update(k * kTickNs, 0.0, Eigen::Vector2d(0.0, 0.004 * k));
  EXPECT_NEAR(rates.acceleration_mps2().x(), 0.0, 1e-12);
  EXPECT_NEAR(rates.acceleration_mps2().y(), 0.4, 1e-6);
  EXPECT_NEAR(rates.speed_rate_mps2(), 0.4, 1e-6);
  // On a circle at constant speed the speed rate is 0 while ‖a_d‖ = v² / R.
  ReferenceRates circle(0.05, 0.1, 2.0, 0.05, 3.0);
  for (int k = 0; k < 200; ++k) {
    const double th = 0.8 / 1.2 * k * kTickS;
    circle.update(k * kTickNs, th + kPi / 2.0, 0.8 * Eigen::Vector2d(-std::sin(th), std::cos(th)));
  }
  EXPECT_NEAR(circle.speed_rate_mps2(), 0.0, 1e-9);
  EXPECT_NEAR(circle.acceleration_mps2().norm(), 0.8 * 0.8 / 1.2, 0.01);
  ReferenceRates unfiltered(0.0, 0.1, 2.0, 0.05, 3.0);
  unfiltered.update(0, 0.0, Eigen::Vector2d::Zero());
  unfiltered.update(kTickNs, 0.0, Eigen::Vector2d(1.0, 0.0));  // a 100 m/s² step
  EXPECT_NEAR(unfiltered.acceleration_mps2().norm(), 3.0, 1e-12);
}

/// Kinematic unicycle for the closed-loop tests: V follows a F + b through a first-order lag
/// (0 = instantaneous), the yaw rate is the command.
struct Unicycle {
  double slope_mps{6.838};
  double offset_mps{0.0016};
  double speed_tau_s{0.0};
  double yaw_gain{1.0};    ///< the robot turns at yaw_gain x the commanded rate (track slip)
  double yaw_tau_s{0.0};   ///< first-order lag of the yaw rate (0 = instantaneous)
  double max_yaw_rate_radps{std::numeric_limits<double>::infinity()};  ///< the robot's own limit
  Eigen::Vector2d p{Eigen::Vector2d::Zero()};
  double yaw{0.0};
  double v{0.0};
  double r{0.0};

  void step(const Command& c) {
    const double v_target = c.throttle > 0.0 ? slope_mps * c.throttle + offset_mps : 0.0;
    v = speed_tau_s > 0.0 ? v + (1.0 - std::exp(-kTickS / speed_tau_s)) * (v_target - v)
                          : v_target;
    const double r_target =
        std::clamp(yaw_gain * c.body_rates_radps.z(), -max_yaw_rate_radps, max_yaw_rate_radps);
    r = yaw_tau_s > 0.0 ? r + (1.0 - std::exp(-kTickS / yaw_tau_s)) * (r_target - r) : r_target;
    p += kTickS * v * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    yaw = wrap_angle(yaw + kTickS * r);
  }
  State state() const {
    State s;
    s.position_m = {p.x(), p.y(), 0.0};
    s.velocity_mps = {v * std::cos(yaw), v * std::sin(yaw), 0.0};
    s.yaw_rad = yaw;
    s.yaw_rate_radps = r;
    return s;
  }
};

/// Counter-clockwise arc of radius R at speed V around the origin, starting at (R, 0).
Setpoint arc_setpoint(double t_s, double radius_m, double speed_mps) {
  const double w = speed_mps / radius_m;
  const double th = w * t_s;
  Setpoint sp;
  sp.position_m = {radius_m * std::cos(th), radius_m * std::sin(th), 0.0};
  sp.velocity_mps = {-speed_mps * std::sin(th), speed_mps * std::cos(th), 0.0};
  sp.yaw_rad = wrap_angle(th + kPi / 2.0);
  return sp;
}

struct ArcResult {
  double yaw_error_rad{0.0};       ///< max |ψ_d - ψ| over the last 5 s
  double position_error_m{0.0};    ///< max ‖p_d - p‖ over the last 5 s
  double slope_estimate_mps{0.0};  ///< identified a at the end (improved only)
  double yaw_gain_estimate{1.0};   ///< identified k_ψ at the end (improved only)
  double mean_position_error_m{0.0};  ///< mean ‖p_d - p‖ over the whole run
  double max_cross_track_m{0.0};      ///< max | ‖p‖ - R | (distance from the circle) over the run
  double max_position_error_m{0.0};   ///< max ‖p_d - p‖ over the whole run
  double late_cross_track_m{0.0};     ///< max | ‖p‖ - R | over the last 5 s
};

/// Runs the law (paper, or the improved tracker with `improved`) on the arc for 25 s starting on
/// the reference, and measures the steady errors over the last 5 s.
ArcResult run_arc(Unicycle plant, const ImprovedConfig* improved) {
  constexpr double kRadius = 1.2;
  constexpr double kSpeed = 0.8;
  const Config law;
  const GroundController paper(law);
  std::optional<AdaptiveGroundController> adaptive;
  if (improved) adaptive.emplace(law, *improved);
  plant.p = {kRadius, 0.0};
  plant.yaw = kPi / 2.0;
  plant.v = kSpeed;
  ArcResult out;
  for (int k = 0; k < 2500; ++k) {
    const int64_t t_ns = k * kTickNs;
    const Setpoint sp = arc_setpoint(k * kTickS, kRadius, kSpeed);
    const State st = plant.state();
    const Command c = adaptive ? adaptive->compute(t_ns, sp, t_ns, st, t_ns) : paper.compute(sp, st);
    EXPECT_EQ(c.status, Status::kOk);
    out.mean_position_error_m += (sp.position_m - st.position_m).head<2>().norm() / 2500.0;
    out.max_position_error_m =
        std::max(out.max_position_error_m, (sp.position_m - st.position_m).head<2>().norm());
    out.max_cross_track_m =
        std::max(out.max_cross_track_m, std::abs(st.position_m.head<2>().norm() - kRadius));
    if (k >= 2000) {
      out.late_cross_track_m =
          std::max(out.late_cross_track_m, std::abs(st.position_m.head<2>().norm() - kRadius));
      out.yaw_error_rad = std::max(out.yaw_error_rad, std::abs(angle_diff(sp.yaw_rad, st.yaw_rad)));
      out.position_error_m =
          std::max(out.position_error_m, (sp.position_m - st.position_m).head<2>().norm());
    }
    plant.step(c);
  }
  if (adaptive) {
    out.slope_estimate_mps = adaptive->speed_map().speed_per_throttle_mps();
    out.yaw_gain_estimate = adaptive->adaptation().yaw_rate_effectiveness;
  }
  return out;
}

TEST(YawRateFeedforward, ZeroSteadyYawErrorOnAnArcWithAMatchedPlant) {
  ImprovedConfig ff_only;
  ff_only.estimate_speed_map = false;
  ff_only.predict_latency = false;
  const ArcResult with_ff = run_arc(Unicycle{}, &ff_only);
  EXPECT_LT(with_ff.yaw_error_rad, 1e-6);
  // What the start transient left inside the 0.02 m deadband stays (λ_p = 0 there).
  EXPECT_LT(with_ff.position_error_m, 0.02);

  // The paper's law on the same arc turns only through its errors: it settles where the bearing
  // term of a position error beyond the deadband supplies ψ̇_d.
  const ArcResult paper = run_arc(Unicycle{}, nullptr);
  EXPECT_GT(paper.yaw_error_rad, 1e-3);
  EXPECT_GT(paper.position_error_m, 0.03);
}

TEST(AdaptiveGroundController, IdentifiesAWrongMapInClosedLoopAndRemovesTheLag) {
  Unicycle slow;  // 15 % slower than the paper's map, with a 0.2 s speed lag
  slow.slope_mps = 0.85 * 6.838;
  slow.speed_tau_s = 0.2;
  const ImprovedConfig improved;
  const ArcResult adaptive = run_arc(slow, &improved);
  EXPECT_NEAR(adaptive.slope_estimate_mps, slow.slope_mps, 0.03 * slow.slope_mps);
  const ArcResult paper = run_arc(slow, nullptr);
  // Paper: a steady along-track lag ≈ 0.15 v_d / (0.85 K_p) ≈ 0.07 m.
  EXPECT_GT(paper.position_error_m, 0.04);
  EXPECT_LT(adaptive.position_error_m, 0.5 * paper.position_error_m);
}

TEST(AdaptiveGroundController, IdentifiedYawGainTracksAnArcBetterOnASlippingRobot) {
  Unicycle slipping;  // turns at 0.65 of the command (track slip), 0.2 s speed and yaw lags
  slipping.yaw_gain = 0.65;
  slipping.yaw_tau_s = 0.2;
  slipping.speed_tau_s = 0.2;
  ImprovedConfig without;
  without.estimate_yaw_gain = false;
  ImprovedConfig with = without;
  with.estimate_yaw_gain = true;
  const ArcResult fixed = run_arc(slipping, &without);
  const ArcResult identified = run_arc(slipping, &with);
  EXPECT_DOUBLE_EQ(fixed.yaw_gain_estimate, 1.0);
  EXPECT_NEAR(identified.yaw_gain_estimate, 0.65, 0.05);
  EXPECT_LT(identified.position_error_m, 0.7 * fixed.position_error_m);
  EXPECT_LT(identified.mean_position_error_m, fixed.mean_position_error_m);
  EXPECT_LT(identified.yaw_error_rad, fixed.yaw_error_rad);
}

// ------------------------------------------------------------------ prediction

TEST(TurnGovernor, ATurnLimitedRobotRunsLessWideAndWithRetimingStaysOnTheCircle) {
  Unicycle limited;  // the arc needs 0.667 rad/s; this robot turns at most 0.55 rad/s
  limited.max_yaw_rate_radps = 0.55;
  limited.yaw_tau_s = 0.2;
  limited.speed_tau_s = 0.2;
  ImprovedConfig without;
  without.turn_governor = false;
  const ImprovedConfig speed_limit_only;  // the default: no retiming
  ImprovedConfig retimed;
  retimed.retimer.max_lag_s = 30.0;
  const ArcResult free_run = run_arc(limited, &without);
  const ArcResult capped = run_arc(limited, &speed_limit_only);
  const ArcResult on_path = run_arc(limited, &retimed);
  // Without the governor K_p p_e speeds the robot up as it runs wide (a wider circle still).
  EXPECT_GT(free_run.max_cross_track_m, 0.3);
  EXPECT_LT(capped.max_position_error_m, free_run.max_position_error_m);
  EXPECT_LT(capped.max_cross_track_m, free_run.max_cross_track_m);
  // Retimed: back on the circle once the limit is learnt (slower, so late in time).
  EXPECT_LT(on_path.late_cross_track_m, 0.05);
  EXPECT_LT(on_path.max_cross_track_m, 0.8 * free_run.max_cross_track_m);
  EXPECT_GT(free_run.late_cross_track_m, 0.3);
}

TEST(PredictState, MovesAlongTheMeasuredVelocityAndYawRate) {
  State s;
  s.position_m = {1.0, 2.0, 0.3};
  s.velocity_mps = {0.5, -0.2, 0.0};
  s.yaw_rad = kPi - 0.01;
  s.yaw_rate_radps = 1.0;
  const State p = predict_state(s, 0.04);
  EXPECT_NEAR(p.position_m.x(), 1.02, 1e-12);
  EXPECT_NEAR(p.position_m.y(), 1.992, 1e-12);
  EXPECT_DOUBLE_EQ(p.position_m.z(), 0.3);
  EXPECT_NEAR(p.yaw_rad, -kPi + 0.03, 1e-12) << "wrapped";
}

TEST(AdaptiveGroundController, PredictsOverTheOdometryAgeWithinTheLimit) {
  ImprovedConfig c;
  c.extra_prediction_s = 0.01;
  c.max_prediction_s = 0.1;
  AdaptiveGroundController ctl(Config{}, c);
  const Setpoint sp = arc_setpoint(0.0, 1.2, 0.8);
  State st;
  st.position_m = sp.position_m;
  ctl.compute(1'000'000'000, sp, 1'000'000'000, st, 1'000'000'000 - 40'000'000);
  EXPECT_NEAR(ctl.last_prediction_s(), 0.05, 1e-12);
  ctl.compute(2'000'000'000, sp, 2'000'000'000, st, 1'000'000'000);
  EXPECT_DOUBLE_EQ(ctl.last_prediction_s(), 0.1);
}

TEST(AdaptiveGroundController, RejectsInvalidConfigAndNonFiniteInput) {
  ImprovedConfig c;
  c.speed_lead_time_s = -0.1;
  EXPECT_THROW(AdaptiveGroundController(Config{}, c), std::invalid_argument);
  c = ImprovedConfig{};
  c.speed_map.forgetting_factor = 1.5;
  EXPECT_THROW(AdaptiveGroundController(Config{}, c), std::invalid_argument);

  AdaptiveGroundController ctl(Config{}, ImprovedConfig{});
  Setpoint sp = arc_setpoint(0.0, 1.2, 0.8);
  State st;
  st.yaw_rate_radps = kNaN;
  Command cmd = ctl.compute(0, sp, 0, st, 0);
  EXPECT_EQ(cmd.status, Status::kOk) << "a NaN yaw rate only disables the prediction";
  EXPECT_DOUBLE_EQ(ctl.last_prediction_s(), 0.0);
  st.position_m.x() = kNaN;
  cmd = ctl.compute(kTickNs, sp, kTickNs, st, kTickNs);
  EXPECT_EQ(cmd.status, Status::kNonFiniteState);
  EXPECT_EQ(cmd.throttle, 0.0);
  sp.yaw_rad = kNaN;
  st = State{};
  cmd = ctl.compute(2 * kTickNs, sp, 2 * kTickNs, st, 2 * kTickNs);
  EXPECT_EQ(cmd.status, Status::kNonFiniteSetpoint);
  EXPECT_TRUE(std::isfinite(ctl.adaptation().yaw_rate_feedforward_radps));
  EXPECT_TRUE(std::isfinite(ctl.speed_map().speed_per_throttle_mps()));
}

// ------------------------------------------------------------------ the paper's law is unchanged

TEST(PaperLaw, ComputeEqualsTheAdaptationPathWithThePaperMapBitForBit) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-2.0, 2.0);
  std::uniform_real_distribution<double> vel(-1.2, 1.2);
  std::uniform_real_distribution<double> ang(-4.0, 4.0);
  const GroundController law;
  Adaptation paper;
  paper.speed_per_throttle_mps = law.config().speed_per_throttle_mps;
  paper.speed_offset_mps = law.config().speed_offset_mps;
  for (int k = 0; k < 20000; ++k) {
    Setpoint sp;
    sp.position_m = {pos(rng), pos(rng), 0.0};
    sp.velocity_mps = k % 4 == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(vel(rng), vel(rng), 0.0);
    sp.yaw_rad = ang(rng);
    State st;
    st.position_m = k % 7 == 0 ? sp.position_m : Eigen::Vector3d(pos(rng), pos(rng), 0.0);
    st.yaw_rad = ang(rng);
    const Command a = law.compute(sp, st);
    const Command b = law.compute(sp, st, paper);
    ASSERT_TRUE(same_bits(a.throttle, b.throttle)) << k;
    ASSERT_TRUE(same_bits(a.body_rates_radps.z(), b.body_rates_radps.z())) << k;
    ASSERT_EQ(a.turn_creep, b.turn_creep);
  }
}

TEST(PaperLaw, ImprovedWithEveryAdditionOffIsThePaperLaw) {
  ImprovedConfig off;
  off.estimate_speed_map = false;
  off.yaw_rate_feedforward = false;
  off.predict_latency = false;
  off.speed_lead_time_s = 0.0;
  off.turn_governor = false;
  const GroundController law;
  AdaptiveGroundController ctl(law.config(), off);
  Unicycle plant;
  plant.speed_tau_s = 0.2;
  for (int k = 0; k < 1500; ++k) {
    const Setpoint sp = arc_setpoint(k * kTickS, 1.2, 0.8);
    const State st = plant.state();
    const Command a = law.compute(sp, st);
    const Command b = ctl.compute(k * kTickNs, sp, k * kTickNs, st, k * kTickNs - 20'000'000);
    ASSERT_TRUE(same_bits(a.throttle, b.throttle)) << k;
    ASSERT_TRUE(same_bits(a.body_rates_radps.z(), b.body_rates_radps.z())) << k;
    plant.step(a);
  }
}

}  // namespace
}  // namespace hyfcq::ground_tracker
