// Realism effects of the vehicle model (all off by default): ICR slip, asymmetry, stiction,
// battery sag, ground effect, Dryden wind, motor spread, VIO-like odometry and IMU biases.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hyfcq/vehicle_sim/crawl_model.hpp"
#include "hyfcq/vehicle_sim/flight_dynamics.hpp"
#include "hyfcq/vehicle_sim/sensors.hpp"
#include "hyfcq/vehicle_sim/vehicle_sim.hpp"
#include "hyfcq/vehicle_sim/wind_model.hpp"

namespace hyfcq::vehicle_sim {
namespace {

constexpr double kDt_s = 0.001;
constexpr int64_t kMs = 1000000;
constexpr int64_t kS = 1000 * kMs;

void run(const CrawlModel& model, CrawlState& s, double throttle, double yaw_rate, double t_s) {
  const int n = static_cast<int>(std::lround(t_s / kDt_s));
  for (int i = 0; i < n; ++i) model.step(s, throttle, yaw_rate, kDt_s, true);
}

/// The state of a crawler that starts at rest and runs `model` for `t_s` at a fixed command.
CrawlState run_from_rest(const CrawlModel& model, double throttle, double yaw_rate, double t_s) {
  CrawlState s;
  run(model, s, throttle, yaw_rate, t_s);
  return s;
}

CrawlConfig slipping_crawler() {
  CrawlConfig c;
  c.icr_expansion = 1.3;
  c.icr_longitudinal_offset_m = 0.04;
  c.track_efficiency = 0.92;
  return c;
}

// ------------------------------------------------------------------------------- crawler

TEST(CrawlEffects, IcrSlipReducesTheTurnRateAndTheSpeed) {
  const CrawlModel ideal{CrawlConfig{}};
  const CrawlModel slipping{slipping_crawler()};
  EXPECT_FALSE(ideal.icr_active());
  EXPECT_TRUE(slipping.icr_active());
  const CrawlState a = run_from_rest(ideal, 0.1, 0.6, 3.0);
  const CrawlState b = run_from_rest(slipping, 0.1, 0.6, 3.0);
  EXPECT_NEAR(a.yaw_rate_radps, 0.6, 1e-3);
  // r = a (V_r - V_l) / (chi B) = 0.92 / 1.3 of the command.
  EXPECT_NEAR(b.yaw_rate_radps, 0.6 * 0.92 / 1.3, 5e-3);
  EXPECT_NEAR(b.forward_speed_mps, 0.92 * a.forward_speed_mps, 5e-3);
}

TEST(CrawlEffects, LateralSlipGrowsWithTheYawRate) {
  CrawlConfig config = slipping_crawler();
  config.lateral_drift_mps_per_throttle = 0.0;  // only the ICR slip
  const CrawlModel model(config);
  double previous = 0.0;
  for (const double cmd : {0.0, 0.3, 0.6, 1.0}) {
    const CrawlState s = run_from_rest(model, 0.15, cmd, 3.0);
    const double slip = std::abs(s.lateral_speed_mps);
    if (cmd == 0.0) {
      EXPECT_NEAR(slip, 0.0, 1e-9);
    } else {
      EXPECT_GT(slip, previous);
      // v_y = -y_ICR r
      EXPECT_NEAR(s.lateral_speed_mps, -config.icr_longitudinal_offset_m * s.yaw_rate_radps, 1e-3);
    }
    previous = slip;
  }
}

TEST(CrawlEffects, EfficiencyLossInTurnsSlowsTheRobot) {
  CrawlConfig config = slipping_crawler();
  config.track_efficiency_loss_per_radps = 0.1;
  const CrawlModel model(config);
  const CrawlState straight = run_from_rest(model, 0.1, 0.0, 3.0);
  const CrawlState turning = run_from_rest(model, 0.1, 0.8, 3.0);
  EXPECT_LT(turning.forward_speed_mps, straight.forward_speed_mps * (1.0 - 0.05));
}

TEST(CrawlEffects, AsymmetryGivesAYawBiasProportionalToSpeed) {
  CrawlConfig config;
  config.track_asymmetry = 0.02;
  const CrawlModel model(config);
  const CrawlState slow = run_from_rest(model, 0.05, 0.0, 3.0);
  const CrawlState fast = run_from_rest(model, 0.15, 0.0, 3.0);
  EXPECT_GT(slow.yaw_rate_radps, 0.0);  // right track faster -> turns left
  EXPECT_NEAR(fast.yaw_rate_radps / slow.yaw_rate_radps,
              fast.forward_speed_mps / slow.forward_speed_mps, 0.02);
  // r = 2 a asym v / (chi B)
  EXPECT_NEAR(fast.yaw_rate_radps, 2.0 * 0.02 * fast.forward_speed_mps / config.track_width_m,
              2e-3);
  config.track_asymmetry = -0.02;
  const CrawlState mirrored = run_from_rest(CrawlModel(config), 0.15, 0.0, 3.0);
  EXPECT_NEAR(mirrored.yaw_rate_radps, -fast.yaw_rate_radps, 1e-9);
}

TEST(CrawlEffects, StictionNoMotionBelowBreakawayWithHysteresis) {
  CrawlConfig config;
  config.breakaway_throttle = 0.05;
  config.deadband_throttle = 0.02;
  const CrawlModel model(config);
  CrawlState s;
  run(model, s, 0.045, 0.5, 2.0);
  EXPECT_EQ(s.position_m.norm(), 0.0);
  EXPECT_EQ(s.forward_speed_mps, 0.0);
  EXPECT_EQ(s.yaw_rad, 0.0);
  run(model, s, 0.06, 0.0, 2.0);
  EXPECT_NEAR(s.forward_speed_mps, model.steady_speed_mps(0.06), 1e-3);
  // Below breakaway but above the deadband: keeps moving.
  run(model, s, 0.03, 0.0, 2.0);
  EXPECT_NEAR(s.forward_speed_mps, model.steady_speed_mps(0.03), 1e-3);
  // At or below the deadband: stops, and stays stopped below breakaway.
  run(model, s, 0.015, 0.0, 3.0);
  EXPECT_LT(std::abs(s.forward_speed_mps), 0.01);
  const Eigen::Vector2d stopped = s.position_m;
  run(model, s, 0.04, 0.0, 2.0);
  EXPECT_LT((s.position_m - stopped).norm(), 1e-3);
  EXPECT_THROW(CrawlModel([] {
                 CrawlConfig bad;
                 bad.breakaway_throttle = 0.01;
                 bad.deadband_throttle = 0.02;
                 return bad;
               }()),
               std::invalid_argument);
}

TEST(CrawlEffects, BatteryScaleSlowsTheCrawler) {
  const CrawlModel model{CrawlConfig{}};
  CrawlState s;
  const int n = 3000;
  for (int i = 0; i < n; ++i) model.step(s, 0.1, 0.0, kDt_s, true, 0.8);
  EXPECT_NEAR(s.forward_speed_mps, 0.8 * model.steady_speed_mps(0.1), 1e-3);
}

// ------------------------------------------------------------------------------- flight

TEST(FlightEffects, GroundEffectRaisesThrustNearTheGround) {
  FlightConfig config;
  config.ground_effect_rotor_radius_m = 0.0635;
  config.ground_effect_rotor_height_m = 0.0;
  const FlightDynamics model(config);
  const FlightDynamics ideal{FlightConfig{}};
  EXPECT_EQ(ideal.ground_effect_gain(0.05), 1.0);
  const double r = 0.0635;
  for (const double z : {0.05, 0.1, 0.3}) {
    const double expected = 1.0 / (1.0 - std::pow(r / (4.0 * z), 2));
    EXPECT_NEAR(model.ground_effect_gain(z), expected, 1e-12);
  }
  EXPECT_GT(model.ground_effect_gain(0.05), model.ground_effect_gain(0.1));
  EXPECT_GT(model.ground_effect_gain(0.1), model.ground_effect_gain(0.3));
  EXPECT_LT(model.ground_effect_gain(2.0), 1.001);
  EXPECT_LE(model.ground_effect_gain(0.0), 4.0 / 3.0 + 1e-12);  // clamped
  // Hover throttle low over the ground climbs; high up it holds.
  FlightState low;
  low.position_m.z() = 0.05;
  low.landed = false;
  low.motor_throttle = config.hover_throttle;
  FlightState high = low;
  high.position_m.z() = 2.0;
  FlightCommand hover;
  hover.throttle = config.hover_throttle;
  const auto a_low = model.step(low, hover, kDt_s, true).acceleration_mps2.z();
  const auto a_high = model.step(high, hover, kDt_s, true).acceleration_mps2.z();
  EXPECT_GT(a_low, 0.5);
  EXPECT_NEAR(a_high, 0.0, 0.05);
}

/// An empty world (no obstacles).
Scenario open_scene() { return Scenario{}; }

TEST(FlightEffects, BatterySagLowersThrustOverTheMission) {
  VehicleSimConfig config;
  config.flight.battery_end_thrust_fraction = 0.85;
  config.flight.battery_sag_duration_s = 100.0;
  const VehicleSim sim(config, open_scene(), 5 * kS);
  EXPECT_DOUBLE_EQ(sim.battery_thrust_factor(5 * kS), 1.0);
  EXPECT_NEAR(sim.battery_thrust_factor(55 * kS), 0.925, 1e-12);
  EXPECT_NEAR(sim.battery_thrust_factor(105 * kS), 0.85, 1e-12);
  EXPECT_NEAR(sim.battery_thrust_factor(500 * kS), 0.85, 1e-12);
  const VehicleSim ideal(VehicleSimConfig{}, open_scene());
  EXPECT_EQ(ideal.battery_thrust_factor(500 * kS), 1.0);
  // Less thrust at the same throttle: a hovering vehicle sinks late in the mission.
  const FlightDynamics model(config.flight);
  FlightState s;
  s.position_m.z() = 1.0;
  s.landed = false;
  s.motor_throttle = config.flight.hover_throttle;
  FlightCommand hover;
  hover.throttle = config.flight.hover_throttle;
  FlightEnvironment sagged;
  sagged.thrust_scale = sim.battery_thrust_factor(105 * kS);
  EXPECT_NEAR(model.step(s, hover, kDt_s, true, sagged).acceleration_mps2.z(), -0.15 * 9.81, 0.05);
}

TEST(FlightEffects, MotorSpreadGivesCollectiveErrorAndRateBias) {
  VehicleSimConfig config;
  config.flight.motor_thrust_gain_spread = 0.05;
  const VehicleSim a(config, open_scene());
  const VehicleSim b(config, open_scene());
  const Eigen::Vector4d& g = a.motor_gains();
  EXPECT_EQ(g, b.motor_gains());  // same seed, same motors
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(g[i], 0.95);
    EXPECT_LE(g[i], 1.05);
  }
  EXPECT_GT(g.maxCoeff() - g.minCoeff(), 1e-4);
  EXPECT_GT(a.flight_environment().rate_bias_radps.head<2>().norm(), 0.0);
  config.seed = 2;
  EXPECT_NE(VehicleSim(config, open_scene()).motor_gains(), g);
  EXPECT_EQ(VehicleSim(VehicleSimConfig{}, open_scene()).motor_gains(), Eigen::Vector4d::Ones());
}

TEST(WindEffects, DrydenGustStatisticsMatchTheConfiguredSigma) {
  WindConfig config;
  config.mean_speed_mps = 4.0;
  config.mean_direction_rad = 0.5;
  config.gust_sigma_mps = 1.0;
  WindModel wind(config, 7);
  const DrydenScales scales = wind.scales();
  // MIL-F-8785C low altitude at 10 ft: L_w = 3.05 m, L_u = 23.0 m, sigma_w / sigma_u = 0.51.
  EXPECT_NEAR(scales.length_w_m, 3.048, 1e-3);
  EXPECT_NEAR(scales.length_u_m, 23.0, 0.3);
  EXPECT_NEAR(scales.sigma_w_mps / scales.sigma_u_mps, 0.509, 0.005);
  const double dt = 0.01;
  const int n = 300000;  // 3000 s: about 500 correlation times of u at 4 m/s
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_sq = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_wind = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    mean_wind += wind.step(dt);
    const Eigen::Vector3d g = wind.gust_wind_axes_mps();
    sum += g;
    sum_sq += g.cwiseProduct(g);
  }
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Vector3d sigma = (sum_sq / n - mean.cwiseProduct(mean)).cwiseSqrt();
  EXPECT_NEAR(sigma.x(), scales.sigma_u_mps, 0.2 * scales.sigma_u_mps);
  EXPECT_NEAR(sigma.y(), scales.sigma_u_mps, 0.2 * scales.sigma_u_mps);
  EXPECT_NEAR(sigma.z(), scales.sigma_w_mps, 0.2 * scales.sigma_w_mps);
  mean_wind /= n;
  EXPECT_NEAR(mean_wind.x(), 4.0 * std::cos(0.5), 0.3);
  EXPECT_NEAR(mean_wind.y(), 4.0 * std::sin(0.5), 0.3);
  // Seeded: the same seed gives the same gusts, another seed others.
  WindModel again(config, 7);
  WindModel other(config, 8);
  const Eigen::Vector3d first = again.step(dt);
  EXPECT_EQ(first, WindModel(config, 7).step(dt));
  EXPECT_NE(first, other.step(dt));
  EXPECT_FALSE(WindModel(WindConfig{}, 7).active());
}

TEST(WindEffects, WindPushesAHoveringVehicleThroughDrag) {
  const FlightDynamics model{FlightConfig{}};
  FlightState s;
  s.position_m.z() = 1.0;
  s.landed = false;
  s.motor_throttle = FlightConfig{}.hover_throttle;
  FlightCommand hover;
  hover.throttle = FlightConfig{}.hover_throttle;
  FlightEnvironment env;
  env.wind_world_mps = Eigen::Vector3d(2.0, 0.0, 0.0);
  const double ax = model.step(s, hover, kDt_s, true, env).acceleration_mps2.x();
  EXPECT_NEAR(ax, 2.0 * FlightConfig{}.linear_drag_per_s.x(), 1e-3);
}

// ------------------------------------------------------------------------------- odometry

TruthState truth_at(double t_s, double speed_mps = 0.0) {
  TruthState truth;
  truth.position_m = Eigen::Vector3d(speed_mps * t_s, 0.0, 0.0);
  truth.velocity_mps = Eigen::Vector3d(speed_mps, 0.0, 0.0);
  return truth;
}

/// Samples `sensor` at its rate for `duration_s` and returns everything released.
std::vector<OdometrySample> record(OdometrySensor& sensor, double duration_s,
                                   double speed_mps = 0.0) {
  std::vector<OdometrySample> out;
  const int64_t end = static_cast<int64_t>(duration_s * kS);
  for (int64_t t = 0; t <= end; t += sensor.period_ns()) {
    sensor.sample(truth_at(static_cast<double>(t) / kS, speed_mps), t);
    sensor.collect(t, out);
  }
  sensor.collect(end + kS, out);
  return out;
}

/// What a fresh sensor of `config` seeded with `seed` releases in `duration_s` (see above).
std::vector<OdometrySample> record_fresh(const OdometryConfig& config, uint64_t seed,
                                         double duration_s, double speed_mps = 0.0) {
  OdometrySensor sensor(config, seed);
  return record(sensor, duration_s, speed_mps);
}

/// The default odometry without white position noise, so that an effect shows alone.
OdometryConfig without_position_noise() {
  OdometryConfig config;
  config.sigma_position_m = 0.0;
  return config;
}

TEST(OdometryEffects, LatencyJitterStaysInRangeAndInOrder) {
  OdometryConfig config;
  config.latency_s = 0.01;
  config.latency_jitter_s = 0.05;
  const auto samples = record_fresh(config, 3, 60.0);
  ASSERT_EQ(samples.size(), 6001u);
  double min_latency = 1.0;
  double max_latency = 0.0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const double latency =
        static_cast<double>(samples[i].timestamp_ns - samples[i].timestamp_sample_ns) / kS;
    min_latency = std::min(min_latency, latency);
    max_latency = std::max(max_latency, latency);
    if (i > 0) {
      EXPECT_GE(samples[i].timestamp_ns, samples[i - 1].timestamp_ns);
      EXPECT_GT(samples[i].timestamp_sample_ns, samples[i - 1].timestamp_sample_ns);
    }
  }
  EXPECT_GE(min_latency, 0.01 - 1e-9);
  EXPECT_LE(max_latency, 0.06 + 1e-9);
  EXPECT_LT(min_latency, 0.015);  // the jitter spans the range
  EXPECT_GT(max_latency, 0.055);
}

TEST(OdometryEffects, RandomWalkDriftGrows) {
  OdometryConfig config = without_position_noise();
  config.drift_position_m_per_sqrt_s = 0.01;
  config.drift_yaw_rad_per_sqrt_s = 0.002;
  // E|d(t)|^2 = 3 sigma^2 t: average over sensors with different seeds.
  double early = 0.0;
  double late = 0.0;
  double yaw_late = 0.0;
  constexpr int kSensors = 40;
  for (int k = 0; k < kSensors; ++k) {
    OdometrySensor sensor(config, 100 + k);
    const auto samples = record(sensor, 4.0);
    early += (samples.back().position_m - truth_at(4.0).position_m).squaredNorm();
    (void)record(sensor, 96.0);  // continues to 100 s (time restarts at 0; dt >= 0 clamps)
    late += sensor.drift_position_m().squaredNorm();
    yaw_late += sensor.drift_yaw_rad() * sensor.drift_yaw_rad();
  }
  early /= kSensors;
  late /= kSensors;
  yaw_late /= kSensors;
  EXPECT_NEAR(early, 3.0 * 1e-4 * 4.0, 0.4 * 3.0 * 1e-4 * 4.0);
  EXPECT_GT(late, 5.0 * early);
  EXPECT_GT(yaw_late, 0.0);
}

TEST(OdometryEffects, ScaleErrorScalesTheDisplacement) {
  OdometryConfig config = without_position_noise();
  config.sigma_velocity_mps = 0.0;
  config.scale_error = 0.05;
  const auto samples = record_fresh(config, 1, 10.0, 1.0);
  EXPECT_NEAR(samples.back().position_m.x(), 1.05 * 10.0, 1e-9);
  EXPECT_NEAR(samples.back().velocity_mps.x(), 1.05, 1e-9);
}

TEST(OdometryEffects, DropoutsAndOutliersHappenAtTheConfiguredRates) {
  OdometryConfig config = without_position_noise();
  config.dropout_rate_hz = 0.5;
  config.dropout_duration_s = 0.2;
  config.outlier_probability = 0.01;
  config.outlier_magnitude_m = 0.5;
  OdometrySensor sensor(config, 11);
  const double duration_s = 600.0;
  const auto samples = record(sensor, duration_s);
  const double produced = duration_s * 100.0 + 1.0;
  // Bursts start at 0.5 Hz while not in a burst (90 % of the time).
  EXPECT_NEAR(static_cast<double>(sensor.dropout_bursts()), 0.5 * duration_s / 1.1, 45.0);
  const double dropped_fraction = static_cast<double>(sensor.dropped_samples()) / produced;
  EXPECT_NEAR(dropped_fraction, 0.1 / 1.1, 0.03);
  EXPECT_EQ(samples.size() + sensor.dropped_samples(), static_cast<size_t>(produced));
  // Outliers: jumps of the configured size, about 1 % of the samples.
  size_t jumps = 0;
  for (const auto& s : samples) {
    if (s.position_m.norm() > 0.1) {
      ++jumps;
      EXPECT_NEAR(s.position_m.norm(), 0.5, 1e-9);
    }
  }
  EXPECT_NEAR(static_cast<double>(jumps), 0.01 * samples.size(), 0.3 * 0.01 * samples.size());
  EXPECT_GE(sensor.outlier_samples(), jumps);
}

TEST(OdometryEffects, SameSeedSameSamplesOtherSeedOthers) {
  OdometryConfig config;
  config.latency_jitter_s = 0.03;
  config.drift_position_m_per_sqrt_s = 0.01;
  config.dropout_rate_hz = 1.0;
  config.outlier_probability = 0.02;
  const auto sa = record_fresh(config, 5, 20.0, 0.5);
  const auto sb = record_fresh(config, 5, 20.0, 0.5);
  const auto sc = record_fresh(config, 6, 20.0, 0.5);
  ASSERT_EQ(sa.size(), sb.size());
  for (size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i].timestamp_ns, sb[i].timestamp_ns);
    EXPECT_EQ(sa[i].position_m, sb[i].position_m);
  }
  bool differs = sa.size() != sc.size();
  for (size_t i = 0; !differs && i < sa.size(); ++i) differs = sa[i].position_m != sc[i].position_m;
  EXPECT_TRUE(differs);
}

TEST(OdometryEffects, EffectsUseTheirOwnStreamSoTheWhiteNoiseIsUnchanged) {
  OdometryConfig plain;
  OdometryConfig jittered = plain;
  jittered.latency_jitter_s = 0.02;
  const auto sa = record_fresh(plain, 9, 2.0);
  const auto sb = record_fresh(jittered, 9, 2.0);
  ASSERT_EQ(sa.size(), sb.size());
  for (size_t i = 0; i < sa.size(); ++i) EXPECT_EQ(sa[i].position_m, sb[i].position_m);
}

// ------------------------------------------------------------------------------- IMU

TEST(ImuEffects, ConstantBiasInRangeAndRandomWalk) {
  ImuConfig config;
  config.sigma_accel_mps2 = 0.0;
  config.sigma_gyro_radps = 0.0;
  config.accel_bias_mps2 = 0.1;
  config.gyro_bias_radps = 0.01;
  ImuSensor still(config, 4);
  const Eigen::Vector3d b0 = still.gyro_bias_radps();
  EXPECT_LE(b0.cwiseAbs().maxCoeff(), 0.01);
  EXPECT_GT(b0.norm(), 0.0);
  EXPECT_LE(still.accel_bias_mps2().cwiseAbs().maxCoeff(), 0.1);
  const ImuSample s = still.sample(TruthState{}, 0, 9.81);
  EXPECT_EQ(s.angular_velocity_radps, b0);  // constant bias only: no walk
  EXPECT_EQ(s.specific_force_mps2, Eigen::Vector3d(0, 0, 9.81) + still.accel_bias_mps2());

  config.gyro_bias_walk_radps_per_sqrt_s = 0.001;
  ImuSensor walking(config, 4);
  const Eigen::Vector3d start = walking.gyro_bias_radps();
  for (int i = 0; i < 200 * 100; ++i) walking.sample(TruthState{}, i * walking.period_ns(), 9.81);
  // 100 s of walk: sigma 0.01 rad/s per axis.
  EXPECT_GT((walking.gyro_bias_radps() - start).norm(), 1e-3);
}

}  // namespace
}  // namespace hyfcq::vehicle_sim
