#include <gtest/gtest.h>

#include <cmath>

#include "hyfcq/vehicle_sim/crawl_model.hpp"
#include "hyfcq/vehicle_sim/morph_model.hpp"

namespace hyfcq::vehicle_sim {
namespace {

constexpr double kDt_s = 0.001;
constexpr double kPiForTest = 3.14159265358979323846;

void run(const CrawlModel& model, CrawlState& s, double throttle, double yaw_rate, double t_s,
         bool drive = true) {
  const int n = static_cast<int>(std::lround(t_s / kDt_s));
  for (int i = 0; i < n; ++i) model.step(s, throttle, yaw_rate, kDt_s, drive);
}

TEST(CrawlModel, ThrottlePointOneConvergesToPaperSpeed) {
  const CrawlModel model(CrawlConfig{});
  CrawlState s;
  run(model, s, 0.1, 0.0, 3.0);
  EXPECT_NEAR(s.forward_speed_mps, 0.6854, 1e-4);  // 6.838 * 0.1 + 0.0016
  EXPECT_NEAR(s.yaw_rad, 0.0, 1e-12);
  // Travelled distance = V (t - tau) for a first-order lag after a few tau.
  EXPECT_NEAR(s.position_m.x(), 0.6854 * (3.0 - CrawlConfig{}.speed_time_constant_s), 0.005);
}

TEST(CrawlModel, RemapIsLinearToPointTwoEightThenSaturates) {
  const CrawlConfig config;
  const CrawlModel model(config);
  EXPECT_DOUBLE_EQ(model.steady_speed_mps(0.0), 0.0);
  EXPECT_DOUBLE_EQ(model.steady_speed_mps(-0.1), 0.0);
  EXPECT_NEAR(model.steady_speed_mps(0.2), 1.3692, 1e-12);
  EXPECT_NEAR(model.steady_speed_mps(0.28), 6.838 * 0.28 + 0.0016, 1e-12);
  // Continuous, with the same slope just above the limit, then below the straight line.
  const double eps = 1e-6;
  EXPECT_NEAR((model.steady_speed_mps(0.28 + eps) - model.steady_speed_mps(0.28)) / eps, 6.838,
              1e-3);
  double previous = model.steady_speed_mps(0.28);
  for (double f = 0.3; f <= 1.0; f += 0.05) {
    const double v = model.steady_speed_mps(f);
    EXPECT_GT(v, previous);
    EXPECT_LT(v, 6.838 * f + 0.0016);
    EXPECT_LT(v, config.max_speed_mps);
    previous = v;
  }
}

TEST(CrawlModel, YawRateAboveLimitSaturates) {
  const CrawlConfig config;
  const CrawlModel model(config);
  CrawlState s;
  run(model, s, 0.2, 3.0, 3.0);  // 1.37 m/s: the absolute limit binds
  EXPECT_NEAR(s.yaw_rate_radps, config.max_yaw_rate_radps, 1e-6);
  CrawlState slow;
  run(model, slow, 0.02, -1.0, 3.0);  // 0.138 m/s: the turning radius binds
  const double v = 6.838 * 0.02 + 0.0016;
  EXPECT_NEAR(slow.yaw_rate_radps, -v / config.min_turn_radius_m, 1e-4);
  // Below the limit the command is tracked.
  CrawlState fine;
  run(model, fine, 0.2, 0.5, 3.0);
  EXPECT_NEAR(fine.yaw_rate_radps, 0.5, 1e-6);
  // Turning circle radius is about v / r.
  EXPECT_NEAR(model.yaw_rate_limit_radps(0.0), 0.0, 1e-12);
}

TEST(CrawlModel, CannotTurnOnTheSpot) {
  const CrawlModel model(CrawlConfig{});
  CrawlState s;
  s.yaw_rad = 0.3;
  run(model, s, 0.0, 1.5, 2.0);
  EXPECT_DOUBLE_EQ(s.yaw_rad, 0.3);
  EXPECT_DOUBLE_EQ(s.position_m.norm(), 0.0);
}

TEST(CrawlModel, CircleRadiusMatchesSpeedOverYawRate) {
  CrawlConfig no_drift;
  no_drift.lateral_drift_mps_per_throttle = 0.0;
  const CrawlModel clean(no_drift);
  CrawlState s;
  run(clean, s, 0.1, 0.5, 2.0);  // settle
  const Eigen::Vector2d p0 = s.position_m;
  const double yaw0 = s.yaw_rad;
  run(clean, s, 0.1, 0.5, 2.0 * kPiForTest / 0.5 / 2.0);  // half a circle
  const double expected_diameter = 2.0 * 0.6854 / 0.5;
  EXPECT_NEAR((s.position_m - p0).norm(), expected_diameter, 0.01);
  EXPECT_NEAR(std::abs(std::remainder(s.yaw_rad - yaw0, 2.0 * kPiForTest)), kPiForTest, 0.01);
}

TEST(CrawlModel, LateralDriftProportionalToThrottleAndSlipScalesSpeed) {
  const CrawlConfig config;
  const CrawlModel model(config);
  CrawlState a;
  CrawlState b;
  run(model, a, 0.1, 0.0, 5.0);
  run(model, b, 0.2, 0.0, 5.0);
  EXPECT_GT(a.position_m.y(), 0.0);  // drift to body +y (left)
  EXPECT_NEAR(b.position_m.y() / a.position_m.y(), 2.0, 1e-6);
  EXPECT_NEAR(a.lateral_speed_mps, config.lateral_drift_mps_per_throttle * 0.1, 1e-6);
  CrawlConfig slippy;
  slippy.slip_speed_factor = 0.9;
  const CrawlModel slip(slippy);
  CrawlState c;
  run(slip, c, 0.1, 0.0, 3.0);
  EXPECT_NEAR(c.forward_speed_mps, 0.9 * 0.6854, 1e-4);
}

TEST(CrawlModel, DriveDisabledCoastsToAStop) {
  const CrawlModel model(CrawlConfig{});
  CrawlState s;
  run(model, s, 0.1, 0.0, 3.0);
  const double x = s.position_m.x();
  run(model, s, 0.1, 0.5, 3.0, /*drive=*/false);
  EXPECT_LT(s.forward_speed_mps, 1e-5);
  EXPECT_NEAR(s.position_m.x() - x, 0.6854 * CrawlConfig{}.speed_time_constant_s, 0.005);
}

TEST(CrawlModel, RejectsBadConfig) {
  CrawlConfig bad;
  bad.min_turn_radius_m = 0.0;
  EXPECT_THROW(CrawlModel{bad}, std::invalid_argument);
  bad = CrawlConfig{};
  bad.max_speed_mps = 1.0;  // below the speed at F = 0.28
  EXPECT_THROW(CrawlModel{bad}, std::invalid_argument);
}

TEST(MorphModel, TravelTimeProgressAndReversal) {
  const MorphConfig config;  // 1.5 s, starts in CRAWL
  MorphModel morph(config);
  EXPECT_TRUE(morph.is(MorphStatus::Phase::kCrawl));
  EXPECT_FALSE(morph.command(MorphConfiguration::kFly, /*allowed=*/false));
  EXPECT_TRUE(morph.is(MorphStatus::Phase::kCrawl));
  EXPECT_TRUE(morph.command(MorphConfiguration::kFly, true));
  EXPECT_TRUE(morph.is(MorphStatus::Phase::kMorphing));
  for (int i = 0; i < 750; ++i) morph.step(0.001);
  EXPECT_NEAR(morph.status().progress, 0.5, 1e-9);
  EXPECT_EQ(morph.status().target, MorphConfiguration::kFly);
  // Reverse at half way: 0.75 s back to CRAWL.
  EXPECT_TRUE(morph.command(MorphConfiguration::kCrawl, true));
  EXPECT_NEAR(morph.status().progress, 0.5, 1e-9);
  for (int i = 0; i < 740; ++i) morph.step(0.001);
  EXPECT_TRUE(morph.is(MorphStatus::Phase::kMorphing));
  for (int i = 0; i < 20; ++i) morph.step(0.001);
  EXPECT_TRUE(morph.is(MorphStatus::Phase::kCrawl));
  // Full travel.
  EXPECT_TRUE(morph.command(MorphConfiguration::kFly, true));
  for (int i = 0; i < 1490; ++i) morph.step(0.001);
  EXPECT_TRUE(morph.is(MorphStatus::Phase::kMorphing));
  for (int i = 0; i < 20; ++i) morph.step(0.001);
  EXPECT_TRUE(morph.is(MorphStatus::Phase::kFly));
  EXPECT_DOUBLE_EQ(morph.status().progress, 1.0);
  // Commanding the current configuration is a no-op.
  EXPECT_TRUE(morph.command(MorphConfiguration::kFly, false));
  EXPECT_TRUE(morph.is(MorphStatus::Phase::kFly));
}

}  // namespace
}  // namespace hyfcq::vehicle_sim
