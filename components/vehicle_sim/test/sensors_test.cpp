#include "hyfcq/vehicle_sim/sensors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "hyfcq/vehicle_sim/flight_dynamics.hpp"

namespace hyfcq::vehicle_sim {
namespace {

constexpr int64_t kMs = 1000000;
constexpr double kPiForTest() { return 3.14159265358979323846; }

Scenario wall_scene(double wall_x_m) {
  Scenario s;
  s.name = "wall";
  BoxObstacle wall;
  wall.min_corner_m = Eigen::Vector3d(wall_x_m, -10.0, 0.0);
  wall.max_corner_m = Eigen::Vector3d(wall_x_m + 0.2, 10.0, 3.0);
  s.boxes.push_back(wall);
  BoxObstacle behind;  // hidden behind the wall
  behind.min_corner_m = Eigen::Vector3d(wall_x_m + 0.5, -1.0, 0.0);
  behind.max_corner_m = Eigen::Vector3d(wall_x_m + 1.0, 1.0, 1.0);
  s.boxes.push_back(behind);
  return s;
}

TruthState at(const Eigen::Vector3d& p, double yaw = 0.0) {
  TruthState t;
  t.position_m = p;
  t.attitude = level_attitude(yaw);
  return t;
}

double stddev(const std::vector<double>& v) {
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  double acc = 0.0;
  for (double x : v) acc += (x - mean) * (x - mean);
  return std::sqrt(acc / (v.size() - 1));
}

TEST(NoiseSource, SeededMomentsAndReproducible) {
  NoiseSource a(5);
  NoiseSource b(5);
  NoiseSource c(6);
  std::vector<double> xs;
  bool differs = false;
  for (int i = 0; i < 20000; ++i) {
    const double x = a.gaussian(2.0);
    EXPECT_EQ(x, b.gaussian(2.0));
    differs = differs || x != c.gaussian(2.0);
    xs.push_back(x);
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(std::accumulate(xs.begin(), xs.end(), 0.0) / xs.size(), 0.0, 0.05);
  EXPECT_NEAR(stddev(xs), 2.0, 0.05);
  EXPECT_NE(derive_seed(1, 1), derive_seed(1, 2));
  EXPECT_NE(derive_seed(1, 1), derive_seed(2, 1));
}

double standard_normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

/// Kolmogorov-Smirnov distance between the samples' empirical CDF and `cdf`.
template <typename Cdf>
double ks_distance_to(std::vector<double> xs, Cdf&& cdf) {
  std::sort(xs.begin(), xs.end());
  const double n = static_cast<double>(xs.size());
  double d = 0.0;
  for (size_t i = 0; i < xs.size(); ++i) {
    const double p = cdf(xs[i]);
    d = std::max({d, (i + 1) / n - p, p - i / n});
  }
  return d;
}

/// Two-sample Kolmogorov-Smirnov distance.
double ks_distance(std::vector<double> a, std::vector<double> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  double d = 0.0;
  size_t i = 0;
  size_t j = 0;
  while (i < a.size() && j < b.size()) {
    const double x = std::min(a[i], b[j]);
    while (i < a.size() && a[i] <= x) ++i;
    while (j < b.size() && b[j] <= x) ++j;
    d = std::max(d,
                 std::abs(static_cast<double>(i) / a.size() - static_cast<double>(j) / b.size()));
  }
  return d;
}

TEST(NoiseSource, FastGaussianIsTheSameNormalDistribution) {
  constexpr int kSamples = 400000;
  constexpr double kSigma = 0.7;
  NoiseSource a(9);
  NoiseSource b(9);
  NoiseSource box_muller(10);
  std::vector<double> fast;
  std::vector<double> reference;
  for (int i = 0; i < kSamples; ++i) {
    fast.push_back(a.fast_gaussian(kSigma));
    EXPECT_EQ(fast.back(), b.fast_gaussian(kSigma));  // seeded
    reference.push_back(box_muller.gaussian(kSigma));
  }
  EXPECT_EQ(a.fast_gaussian(0.0), 0.0);
  // Moments: mean, variance, skewness, excess kurtosis within 5 standard errors.
  const double n = kSamples;
  double m1 = 0.0, m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (double x : fast) {
    const double z = x / kSigma;
    m1 += z;
    m2 += z * z;
    m3 += z * z * z;
    m4 += z * z * z * z;
  }
  m1 /= n;
  m2 /= n;
  m3 /= n;
  m4 /= n;
  EXPECT_NEAR(m1, 0.0, 5.0 * std::sqrt(1.0 / n));
  EXPECT_NEAR(m2, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m3, 0.0, 5.0 * std::sqrt(15.0 / n));
  EXPECT_NEAR(m4, 3.0, 5.0 * std::sqrt(96.0 / n));
  // Tail frequencies (the ziggurat's tail starts at 3.654 sigma) within 5 binomial sigmas.
  for (const double k : {1.0, 2.0, 3.0, 3.654, 4.0}) {
    const double p = 2.0 * standard_normal_cdf(-k);
    const double beyond =
        std::count_if(fast.begin(), fast.end(), [&](double x) { return std::abs(x) > k * kSigma; });
    EXPECT_NEAR(beyond / n, p, 5.0 * std::sqrt(p * (1.0 - p) / n) + 1.0 / n) << k << " sigma";
  }
  // Kolmogorov-Smirnov against the normal CDF and against Box-Muller samples (1.95 / sqrt(n):
  // the 0.1 % critical value).
  const auto normal_cdf = [&](double x) { return standard_normal_cdf(x / kSigma); };
  EXPECT_LT(ks_distance_to(fast, normal_cdf), 1.95 / std::sqrt(n));
  EXPECT_LT(ks_distance_to(reference, normal_cdf), 1.95 / std::sqrt(n));
  EXPECT_LT(ks_distance(fast, reference), 1.95 * std::sqrt(2.0 / n));
  // The tail beyond the ziggurat's base layer (|x| > 3.654 sigma, its own sampler): KS of the
  // samples there against the normal CDF conditioned on the tail, from 8 million draws.
  constexpr double kTailStart = 3.6541528853610088;
  std::vector<double> tail;
  for (int i = 0; i < 8000000; ++i) {
    const double z = std::abs(a.fast_gaussian(1.0));
    if (z > kTailStart) tail.push_back(z);
  }
  const double tail_probability = 2.0 * standard_normal_cdf(-kTailStart);
  EXPECT_NEAR(tail.size() / 8e6, tail_probability, 5.0 * std::sqrt(tail_probability / 8e6));
  const double tail_ks = ks_distance_to(tail, [&](double z) {
    return 1.0 - standard_normal_cdf(-z) / standard_normal_cdf(-kTailStart);
  });
  EXPECT_LT(tail_ks, 1.95 / std::sqrt(static_cast<double>(tail.size())));
}

TEST(DepthNoiseSource, SeededNormalDistributionOnItsOwnEngine) {
  constexpr int kSamples = 400000;
  constexpr double kSigma = 0.3;
  constexpr uint64_t kSeed = 11;
  DepthNoiseSource a(kSeed), b(kSeed);
  NoiseSource same_seed_mt(kSeed);  // fast_gaussian: the same ziggurat on std::mt19937_64
  std::vector<double> zs;
  zs.reserve(kSamples);
  bool differs_from_mt = false;
  while (zs.size() < kSamples) {
    const double x = a.gaussian(kSigma);
    EXPECT_EQ(x, b.gaussian(kSigma));
    differs_from_mt = differs_from_mt || x != same_seed_mt.fast_gaussian(kSigma);
    zs.push_back(x / kSigma);
  }
  EXPECT_TRUE(differs_from_mt);  // another engine, another sequence
  EXPECT_EQ(a.gaussian(0.0), 0.0);
  const double n = kSamples;
  const double mean = std::accumulate(zs.begin(), zs.end(), 0.0) / n;
  EXPECT_NEAR(mean, 0.0, 5.0 * std::sqrt(1.0 / n));
  EXPECT_NEAR(stddev(zs), 1.0, 5.0 * std::sqrt(0.5 / n));
  for (const double k : {1.0, 2.0, 3.0, 4.0}) {
    const double p = 2.0 * standard_normal_cdf(-k);
    const double beyond =
        std::count_if(zs.begin(), zs.end(), [&](double z) { return std::abs(z) > k; });
    EXPECT_NEAR(beyond / n, p, 5.0 * std::sqrt(p * (1.0 - p) / n) + 1.0 / n) << k << " sigma";
  }
  EXPECT_LT(ks_distance_to(zs, standard_normal_cdf), 1.95 / std::sqrt(n));
}

TEST(DepthCamera, SeesTheWallAtTheRightDistanceAndNothingBehindIt) {
  DepthCameraConfig config;
  config.enabled = true;
  config.include_ground_points = false;
  DepthCamera camera(config, 1);
  const Scenario scene = wall_scene(2.0);
  // Hovering at 1.2 m, 1.88 m from the wall: the whole 87 x 58 deg image sees the wall.
  const DepthFrame frame = camera.capture(scene, at({0.0, 0.0, 1.2}), 7 * kMs);
  EXPECT_EQ(frame.timestamp_ns, 7 * kMs);
  EXPECT_EQ(frame.width_px, 160);
  EXPECT_TRUE(frame.sensor_position_m.isApprox(Eigen::Vector3d(0.12, 0.0, 1.25)));
  EXPECT_EQ(frame.points_world_m.size(), 160u * 120u);
  std::vector<double> xs;
  for (const auto& p : frame.points_world_m) {
    EXPECT_LT(p.x(), 2.2f) << "point behind the wall";
    xs.push_back(p.x());
  }
  std::nth_element(xs.begin(), xs.begin() + xs.size() / 2, xs.end());
  EXPECT_NEAR(xs[xs.size() / 2], 2.0, 0.005);
  // Depth noise sigma = 0.01 z^2 at z = 1.88 m: about 3.5 cm.
  EXPECT_NEAR(stddev(xs), 0.01 * 1.88 * 1.88, 0.006);
}

TEST(DepthCamera, RangeLimitsAndGroundReturns) {
  DepthCameraConfig config;
  config.enabled = true;
  config.include_ground_points = false;
  DepthCamera camera(config, 2);
  // Wall 3.5 m away: beyond the 3 m range.
  EXPECT_TRUE(camera.capture(wall_scene(3.6), at({0.0, 0.0, 0.5}), 0).points_world_m.empty());
  // With ground returns, the floor shows up, within range and on z = 0.
  config.include_ground_points = true;
  DepthCamera with_ground(config, 2);
  const DepthFrame frame = with_ground.capture(Scenario{}, at({0.0, 0.0, 0.5}), 0);
  ASSERT_FALSE(frame.points_world_m.empty());
  for (const auto& p : frame.points_world_m) {
    EXPECT_NEAR(p.z(), 0.0, 0.1);
    const double depth = p.x() - 0.12;
    EXPECT_GT(depth, 0.3 - 0.05);
    EXPECT_LT(depth, 3.0 + 1e-6);
  }
  // Too close (< 0.3 m): nothing.
  EXPECT_TRUE(camera.capture(wall_scene(0.3), at({0.0, 0.0, 0.5}), 0).points_world_m.empty());
}

TEST(DepthCamera, FollowsVehicleYawAndOcclusionByNearObstacle) {
  DepthCameraConfig config;
  config.enabled = true;
  config.include_ground_points = false;
  config.noise_coeff_per_m = 0.0;
  DepthCamera camera(config, 3);
  Scenario scene = wall_scene(2.0);
  // Turn the vehicle around: the wall (at +x) is behind the camera.
  EXPECT_TRUE(camera.capture(scene, at({0.0, 0.0, 0.5}, kPiForTest()), 0).points_world_m.size() ==
              0u);
  // A pillar in front hides part of the wall.
  CylinderObstacle pillar;
  pillar.center_xy_m = Eigen::Vector2d(1.0, 0.0);
  pillar.radius_m = 0.2;
  pillar.z_max_m = 3.0;
  scene.cylinders.push_back(pillar);
  const DepthFrame frame = camera.capture(scene, at({0.0, 0.0, 0.5}), 0);
  int on_pillar = 0;
  for (const auto& p : frame.points_world_m) {
    const bool pillar_hit = std::abs(std::hypot(p.x() - 1.0, p.y()) - 0.2) < 1e-4;
    const bool wall_hit = std::abs(p.x() - 2.0) < 1e-4;
    EXPECT_TRUE(pillar_hit || wall_hit);
    if (pillar_hit) ++on_pillar;
    // Nothing on the wall in the pillar's shadow (|y| < 0.2 * 1.88 / 0.88 ~ 0.42 near centre).
    if (wall_hit) {
      EXPECT_GT(std::abs(p.y()), 0.2 * (2.0 - 0.12) / (1.0 - 0.12) - 0.1);
    }
  }
  EXPECT_GT(on_pillar, 100);
}

/// Straightforward reference renderer: every pixel's ray against the whole scene with
/// Scenario::ray_cast (no culling), the ground filter against every obstacle.
std::vector<DepthCamera::PixelDepth> reference_depths(const DepthCameraConfig& config,
                                                      const DepthCamera& camera,
                                                      const Scenario& scene,
                                                      const TruthState& truth) {
  Eigen::Vector3d origin;
  Eigen::Quaterniond attitude;
  camera.sensor_pose(truth, origin, attitude);
  const Eigen::Matrix3d rotation = attitude.toRotationMatrix();
  const double focal_u_px = 0.5 * config.width_px / std::tan(0.5 * config.horizontal_fov_rad);
  const double focal_v_px = 0.5 * config.height_px / std::tan(0.5 * config.vertical_fov_rad);
  std::vector<DepthCamera::PixelDepth> depths;
  for (int v = 0; v < config.height_px; ++v) {
    for (int u = 0; u < config.width_px; ++u) {
      const Eigen::Vector3d ray =
          Eigen::Vector3d(1.0, -(u + 0.5 - 0.5 * config.width_px) / focal_u_px,
                          -(v + 0.5 - 0.5 * config.height_px) / focal_v_px)
              .normalized();
      const Eigen::Vector3d dir = rotation * ray;
      const auto range = scene.ray_cast(origin, dir, config.max_depth_m / ray.x());
      if (!range) continue;
      const Eigen::Vector3d hit = origin + *range * dir;
      if (!config.include_ground_points && hit.z() <= 1e-6 && scene.obstacle_distance(hit) > 1e-6) {
        continue;
      }
      depths.push_back({v * config.width_px + u, *range * ray.x()});
    }
  }
  return depths;
}

/// Random boxes (some wall-like, some on the ground) and cylinders around the origin.
Scenario random_scene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto between = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  Scenario s;
  const int box_count = static_cast<int>(between(0.0, 25.0));
  for (int i = 0; i < box_count; ++i) {
    BoxObstacle b;
    const Eigen::Vector3d center(between(-4.0, 4.0), between(-4.0, 4.0), between(-0.5, 2.5));
    Eigen::Vector3d size(between(0.05, 2.0), between(0.05, 2.0), between(0.05, 2.0));
    if (unit(rng) < 0.2) size[static_cast<int>(between(0.0, 2.0))] = between(4.0, 14.0);
    b.min_corner_m = center - 0.5 * size;
    b.max_corner_m = center + 0.5 * size;
    if (unit(rng) < 0.3) b.min_corner_m.z() = 0.0;
    s.boxes.push_back(b);
  }
  const int cylinder_count = static_cast<int>(between(0.0, 10.0));
  for (int i = 0; i < cylinder_count; ++i) {
    CylinderObstacle c;
    c.center_xy_m = Eigen::Vector2d(between(-4.0, 4.0), between(-4.0, 4.0));
    c.radius_m = between(0.02, 1.0);
    c.z_min_m = unit(rng) < 0.5 ? 0.0 : between(-0.5, 2.0);
    c.z_max_m = c.z_min_m + between(0.05, 3.0);
    s.cylinders.push_back(c);
  }
  return s;
}

TEST(DepthCamera, MatchesBruteForceReferenceOnRandomScenesAndPoses) {
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto between = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  size_t compared_pixels = 0;
  for (int scene_index = 0; scene_index < 40; ++scene_index) {
    const Scenario scene = random_scene(rng);
    DepthCameraConfig config;
    config.enabled = true;
    config.noise_coeff_per_m = 0.0;
    config.width_px = scene_index % 4 == 0 ? 160 : 64 + static_cast<int>(between(0.0, 40.0));
    config.height_px = scene_index % 4 == 0 ? 120 : 48 + static_cast<int>(between(0.0, 30.0));
    config.horizontal_fov_rad = between(0.3, 2.8);
    config.vertical_fov_rad = between(0.3, 2.5);
    config.max_depth_m = between(1.0, 6.0);
    config.mount_pitch_rad = between(-0.8, 0.8);
    config.include_ground_points = unit(rng) < 0.5;
    DepthCamera camera(config, 1);
    for (int pose_index = 0; pose_index < 6; ++pose_index) {
      TruthState truth;
      truth.position_m =
          Eigen::Vector3d(between(-3.0, 3.0), between(-3.0, 3.0), between(-0.2, 2.5));
      truth.attitude = pose_index < 2 ? level_attitude(between(-3.2, 3.2))
                                      : Eigen::Quaterniond(between(-1, 1), between(-1, 1),
                                                           between(-1, 1), between(-1, 1))
                                            .normalized();
      const auto fast = camera.noise_free_depths(scene, truth);
      const auto reference = reference_depths(config, camera, scene, truth);
      ASSERT_EQ(fast.size(), reference.size()) << "scene " << scene_index << " pose " << pose_index;
      for (size_t i = 0; i < fast.size(); ++i) {
        ASSERT_EQ(fast[i].pixel_index, reference[i].pixel_index) << "scene " << scene_index;
        ASSERT_NEAR(fast[i].depth_m, reference[i].depth_m, 1e-9) << "scene " << scene_index;
      }
      compared_pixels += fast.size();
    }
  }
  EXPECT_GT(compared_pixels, 100000u);  // the scenes are not empty
}

TEST(OdometrySensor, LatencyAndNoise) {
  OdometryConfig config;
  OdometrySensor odom(config, 11);
  TruthState truth = at({1.0, 2.0, 0.0}, 0.5);
  std::vector<OdometrySample> out;
  odom.sample(truth, 100 * kMs);
  odom.collect(114 * kMs, out);
  EXPECT_TRUE(out.empty());
  odom.collect(115 * kMs, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].timestamp_sample_ns, 100 * kMs);
  EXPECT_EQ(out[0].timestamp_ns, 115 * kMs);
  std::vector<double> ex;
  std::vector<double> eyaw;
  for (int i = 0; i < 5000; ++i) {
    odom.sample(truth, (200 + i) * kMs);
  }
  out.clear();
  odom.collect(10000 * kMs, out);
  ASSERT_EQ(out.size(), 5000u);
  for (const auto& s : out) {
    ex.push_back(s.position_m.x() - 1.0);
    eyaw.push_back(yaw_of(s.attitude) - 0.5);
  }
  EXPECT_NEAR(stddev(ex), config.sigma_position_m, 0.001);
  EXPECT_NEAR(stddev(eyaw), config.sigma_yaw_rad, 0.0005);
  EXPECT_NEAR(out[0].position_variance_m2.x(), 1e-4, 1e-12);
}

TEST(ImuSensor, RestReadsGravityAndFreeFallReadsZero) {
  ImuConfig config;
  config.sigma_accel_mps2 = 0.0;
  config.sigma_gyro_radps = 0.0;
  ImuSensor imu(config, 4);
  TruthState rest = at({0.0, 0.0, 0.0}, 1.0);
  ImuSample s = imu.sample(rest, 0, 9.81);
  EXPECT_TRUE(s.specific_force_mps2.isApprox(Eigen::Vector3d(0.0, 0.0, 9.81)));
  TruthState falling = rest;
  falling.acceleration_mps2 = Eigen::Vector3d(0.0, 0.0, -9.81);
  s = imu.sample(falling, 0, 9.81);
  EXPECT_LT(s.specific_force_mps2.norm(), 1e-9);
  // Rolled 90 deg (left side down): gravity reaction along body +y.
  TruthState rolled = rest;
  rolled.attitude =
      Eigen::Quaterniond(Eigen::AngleAxisd(kPiForTest() / 2, Eigen::Vector3d::UnitX()));
  s = imu.sample(rolled, 0, 9.81);
  EXPECT_NEAR(s.specific_force_mps2.y(), 9.81, 1e-9);
}

}  // namespace
}  // namespace hyfcq::vehicle_sim
