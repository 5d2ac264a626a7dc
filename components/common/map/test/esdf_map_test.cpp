#include "hyfcq/map/esdf_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "hyfcq/map/occupancy_map.hpp"

namespace hyfcq::map {
namespace {

constexpr double kRes = 0.1;

EsdfConfig small_region(double max_distance_m = 10.0) {
  EsdfConfig c;
  c.origin_m = Eigen::Vector3d(-2.0, -2.0, -0.5);
  c.size_m = Eigen::Vector3d(4.0, 4.0, 3.0);
  c.resolution_m = kRes;
  c.max_distance_m = max_distance_m;
  c.robot_radius_m = 0.2;
  return c;
}

PointList random_points(std::mt19937& rng, int n, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  PointList pts;
  for (int i = 0; i < n; ++i) {
    pts.emplace_back(lo.x() + (hi.x() - lo.x()) * u(rng), lo.y() + (hi.y() - lo.y()) * u(rng),
                     lo.z() + (hi.z() - lo.z()) * u(rng));
  }
  return pts;
}

// Brute force: distance from q to the nearest of `sites`.
double nearest(const Eigen::Vector3d& q, const std::vector<Eigen::Vector3d>& sites) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : sites) best = std::min(best, (q - s).norm());
  return best;
}

std::vector<Eigen::Vector3d> obstacle_centers(const EsdfMap& esdf) {
  std::vector<Eigen::Vector3d> out;
  const VoxelIndex d = esdf.dims();
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y)
      for (int x = 0; x < d.x(); ++x)
        if (esdf.is_obstacle_voxel({x, y, z})) out.push_back(esdf.voxel_center({x, y, z}));
  return out;
}

// Solid box of points filling [lo, hi) at half-voxel spacing (voxel-aligned).
PointList solid_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  PointList pts;
  const double step = kRes / 2.0;
  for (double x = lo.x() + step / 2; x < hi.x(); x += step)
    for (double y = lo.y() + step / 2; y < hi.y(); y += step)
      for (double z = lo.z() + step / 2; z < hi.z(); z += step)
        pts.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  return pts;
}

TEST(EsdfMap, MatchesBruteForceOnSeededRandomMaps) {
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    const PointList pts = random_points(rng, 40, {-1.9f, -1.9f, 0.2f}, {1.9f, 1.9f, 2.4f});
    EsdfMap esdf(small_region());
    esdf.build(pts);
    const auto sites = obstacle_centers(esdf);
    ASSERT_GT(sites.size(), 30u);
    std::vector<Eigen::Vector3d> raw;
    for (const auto& p : pts) raw.push_back(p.cast<double>());

    const VoxelIndex d = esdf.dims();
    double max_err_exact = 0.0;
    double max_err_raw = 0.0;
    for (int z = 0; z < d.z(); z += 2) {
      for (int y = 0; y < d.y(); y += 2) {
        for (int x = 0; x < d.x(); x += 2) {
          const VoxelIndex v(x, y, z);
          const Eigen::Vector3d c = esdf.voxel_center(v);
          if (esdf.is_obstacle_voxel(v)) {
            EXPECT_EQ(esdf.voxel_distance(v), 0.0);  // isolated points: surface voxels read 0
            continue;
          }
          // The EDT is exact with respect to obstacle voxel centers ...
          max_err_exact = std::max(max_err_exact, std::abs(esdf.voxel_distance(v) - nearest(c, sites)));
          // ... and within one voxel of the raw points.
          max_err_raw = std::max(max_err_raw, std::abs(esdf.voxel_distance(v) - nearest(c, raw)));
        }
      }
    }
    EXPECT_LT(max_err_exact, 1e-5) << "seed " << seed;
    EXPECT_LE(max_err_raw, kRes) << "seed " << seed;

    // Interpolated queries at arbitrary points stay within one voxel of the brute force.
    std::uniform_real_distribution<double> u(-1.95, 1.95);
    std::uniform_real_distribution<double> uz(-0.45, 2.45);
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector3d q(u(rng), u(rng), uz(rng));
      EXPECT_LE(std::abs(esdf.distance(q) - nearest(q, sites)), kRes) << q.transpose();
    }
  }
}

TEST(EsdfMap, NegativeInsideObstacles) {
  const Eigen::Vector3d lo(-0.5, -0.5, 0.5);
  const Eigen::Vector3d hi(0.5, 0.5, 1.5);
  EsdfMap esdf(small_region());
  esdf.build(solid_box(lo, hi));
  ASSERT_EQ(esdf.obstacle_count(), 1000u);
  auto true_signed = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d outside = (lo - p).cwiseMax(p - hi).cwiseMax(Eigen::Vector3d::Zero());
    if (outside.norm() > 0.0) return outside.norm();
    return -std::min((p - lo).minCoeff(), (hi - p).minCoeff());
  };
  const VoxelIndex first = esdf.voxel_of(lo + Eigen::Vector3d::Constant(kRes / 2));
  for (int x = 0; x < 10; ++x) {
    for (int y = 0; y < 10; ++y) {
      for (int z = 0; z < 10; ++z) {
        const VoxelIndex v = first + VoxelIndex(x, y, z);
        ASSERT_TRUE(esdf.is_obstacle_voxel(v));
        const Eigen::Vector3d c = esdf.voxel_center(v);
        const double d = esdf.voxel_distance(v);
        EXPECT_LE(d, 0.0) << c.transpose();
        EXPECT_LE(std::abs(d - true_signed(c)), kRes + 1e-6) << c.transpose();
        // One voxel or more below the surface the field is strictly negative.
        if (std::min({x, y, z, 9 - x, 9 - y, 9 - z}) >= 1) {
          EXPECT_LT(d, 0.0) << c.transpose();
        }
      }
    }
  }
  EXPECT_LT(esdf.distance({0.0, 0.0, 1.0}), -0.3);
  EXPECT_NEAR(esdf.distance({0.0, 0.0, 1.0}), -0.5, kRes + 1e-6);
  // Outside the box the sign flips.
  EXPECT_GT(esdf.distance({0.8, 0.0, 1.0}), 0.2);
}

// Inside obstacles the field is −(distance to the nearest free voxel center − one voxel), truncated
// at −max_distance_m: checked voxel by voxel against brute force on overlapping solid boxes, some
// cut by the region border, with a truncation shorter and one longer than their half-widths.
TEST(EsdfMap, InsideDistancesMatchBruteForce) {
  for (const double max_distance_m : {0.15, 3.0}) {
    std::mt19937 rng(17);
    std::uniform_int_distribution<int> corner(-12, 8);
    std::uniform_int_distribution<int> extent(3, 10);
    PointList pts;
    for (int i = 0; i < 6; ++i) {
      const Eigen::Vector3d lo =
          kRes * Eigen::Vector3d(corner(rng), corner(rng), 0.5 * corner(rng) + 10);
      const Eigen::Vector3d hi = lo + kRes * Eigen::Vector3d(extent(rng), extent(rng), extent(rng));
      const PointList box = solid_box(lo, hi);
      pts.insert(pts.end(), box.begin(), box.end());
    }
    EsdfConfig cfg = small_region(max_distance_m);
    cfg.robot_radius_m = std::min(cfg.robot_radius_m, max_distance_m);
    cfg.origin_m = Eigen::Vector3d(-1.0, -1.0, 0.5);
    cfg.size_m = Eigen::Vector3d(1.8, 1.8, 1.2);
    EsdfMap esdf(cfg);
    esdf.build(pts);
    std::vector<Eigen::Vector3d> free_centers;
    const VoxelIndex d = esdf.dims();
    for (int z = 0; z < d.z(); ++z)
      for (int y = 0; y < d.y(); ++y)
        for (int x = 0; x < d.x(); ++x)
          if (!esdf.is_obstacle_voxel({x, y, z}))
            free_centers.push_back(esdf.voxel_center({x, y, z}));
    std::size_t interior = 0;
    std::size_t truncated = 0;
    for (int z = 0; z < d.z(); ++z) {
      for (int y = 0; y < d.y(); ++y) {
        for (int x = 0; x < d.x(); ++x) {
          const VoxelIndex v(x, y, z);
          if (!esdf.is_obstacle_voxel(v)) continue;
          const double to_free_m = nearest(esdf.voxel_center(v), free_centers);
          if (to_free_m > 1.5 * kRes) ++interior;
          const double expected = std::max(-(to_free_m - kRes), -max_distance_m);
          if (expected == -max_distance_m) ++truncated;
          EXPECT_NEAR(esdf.voxel_distance(v), expected, 1e-5) << v.transpose();
          EXPECT_TRUE(esdf.is_inflated_voxel(v));
        }
      }
    }
    EXPECT_GT(interior, 100u);  // the boxes have insides
    if (max_distance_m < 1.0) {
      EXPECT_GT(truncated, 0u);
    }
  }
}

TEST(EsdfMap, GradientPointsAwayFromObstacleAndMatchesFiniteDifferences) {
  EsdfMap esdf(small_region());
  esdf.build(solid_box({-0.2, -0.2, 0.8}, {0.2, 0.2, 1.2}));
  const Eigen::Vector3d center(0.0, 0.0, 1.0);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> r(0.6, 1.3);
  constexpr double kStep = 1e-5;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3d q = center + r(rng) * dir;
    Eigen::Vector3d grad;
    const double d = esdf.distance_and_gradient(q, grad);
    EXPECT_DOUBLE_EQ(d, esdf.distance(q));
    EXPECT_GT(grad.dot(q - center), 0.0) << q.transpose();
    EXPECT_GT(grad.normalized().dot(dir), 0.7) << q.transpose();
    EXPECT_NEAR(grad.norm(), 1.0, 0.25) << q.transpose();
    for (int a = 0; a < 3; ++a) {
      // The interpolant is piecewise trilinear: skip axes where the stencil crosses a cell face.
      const double u = (q[a] - esdf.config().origin_m[a]) / kRes - 0.5;
      if (std::abs(u - std::round(u)) < 4.0 * kStep / kRes) continue;
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[a] = kStep;
      const double fd = (esdf.distance(q + e) - esdf.distance(q - e)) / (2.0 * kStep);
      EXPECT_NEAR(grad[a], fd, 1e-4) << "axis " << a << " at " << q.transpose();
    }
  }
}

TEST(EsdfMap, InflatesObstaclesByRobotRadius) {
  EsdfConfig cfg = small_region(1.0);
  cfg.robot_radius_m = 0.3;
  EsdfMap esdf(cfg);
  const Eigen::Vector3d c(0.05, 0.05, 1.05);  // a voxel center
  esdf.build(PointList{c.cast<float>()});
  ASSERT_EQ(esdf.obstacle_count(), 1u);
  EXPECT_TRUE(esdf.is_occupied(c));
  EXPECT_TRUE(esdf.is_occupied(c + Eigen::Vector3d(0.2, 0.0, 0.0)));
  EXPECT_TRUE(esdf.is_occupied(c + Eigen::Vector3d(0.0, -0.3, 0.0)));   // exactly the radius
  EXPECT_TRUE(esdf.is_occupied(c + Eigen::Vector3d(0.2, 0.2, 0.0)));    // 0.28 m
  EXPECT_FALSE(esdf.is_occupied(c + Eigen::Vector3d(0.4, 0.0, 0.0)));
  EXPECT_FALSE(esdf.is_occupied(c + Eigen::Vector3d(0.2, 0.2, 0.2)));   // 0.35 m
  EXPECT_FALSE(esdf.is_occupied(c + Eigen::Vector3d(0.0, 0.0, -0.4)));
  // Inflation agrees with the distance field everywhere.
  const VoxelIndex d = esdf.dims();
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y)
      for (int x = 0; x < d.x(); ++x) {
        const VoxelIndex v(x, y, z);
        EXPECT_EQ(esdf.is_inflated_voxel(v), esdf.voxel_distance(v) <= 0.3 + 1e-6) << v.transpose();
      }
}

TEST(EsdfMap, GroundPlaneIsNotAnObstacle) {
  PointList pts;
  for (double x = -1.95; x < 2.0; x += 0.05) {
    for (double y = -1.95; y < 2.0; y += 0.05) {
      for (double z : {-0.2, -0.01, 0.0, 0.01, 0.04}) {  // ground hits, with noise
        pts.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
      }
    }
  }
  const PointList box = solid_box({1.0, 1.0, 0.0}, {1.4, 1.4, 0.6});
  pts.insert(pts.end(), box.begin(), box.end());

  EsdfMap from_points(small_region(2.0));
  from_points.build(pts);
  OccupancyMap occ;
  occ.insert_obstacles(pts);
  EsdfMap from_map(small_region(2.0));
  from_map.build(occ);

  for (const EsdfMap* esdf : {&from_points, &from_map}) {
    // Only the box above the lowest layer remains: 4 × 4 × 5 voxels.
    EXPECT_EQ(esdf->obstacle_count(), 80u);
    EXPECT_FALSE(esdf->is_occupied({-1.0, -1.0, 0.05}));
    EXPECT_FALSE(esdf->is_occupied({0.0, 0.0, 0.15}));
    // Far from the box the robot on the ground sees no obstacle within 2 m.
    EXPECT_NEAR(esdf->distance({-1.5, -1.5, 0.15}), 2.0, 1e-6);
    // The box itself is still there.
    EXPECT_TRUE(esdf->is_occupied({1.2, 1.2, 0.3}));
    EXPECT_LT(esdf->distance({1.2, 1.2, 0.3}), 0.0);
  }
}

TEST(EsdfMap, OutsideTheRegionIsOccupied) {
  EsdfMap esdf(small_region());
  esdf.build(PointList{});
  EXPECT_EQ(esdf.obstacle_count(), 0u);
  EXPECT_TRUE(esdf.inside({0.0, 0.0, 1.0}));
  EXPECT_FALSE(esdf.is_occupied({0.0, 0.0, 1.0}));
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(2.01, 0, 1), Eigen::Vector3d(-2.01, 0, 1), Eigen::Vector3d(0, 2.5, 1),
        Eigen::Vector3d(0, -2.01, 1), Eigen::Vector3d(0, 0, 2.51), Eigen::Vector3d(0, 0, -0.51),
        Eigen::Vector3d(0, 0, std::nan(""))}) {
    EXPECT_FALSE(esdf.inside(p)) << p.transpose();
    EXPECT_TRUE(esdf.is_occupied(p)) << p.transpose();
  }
  // Region borders: the minimum corner is inside, the maximum corner is not.
  EXPECT_TRUE(esdf.inside({-2.0, -2.0, -0.5}));
  EXPECT_FALSE(esdf.inside({2.0, 2.0, 2.5}));
}

TEST(EsdfMap, DistanceOutsideIsClampedOntoTheRegion) {
  EsdfMap esdf(small_region());
  esdf.build(solid_box({1.0, -0.2, 0.8}, {1.4, 0.2, 1.2}));
  EXPECT_NEAR(esdf.distance({5.0, 0.0, 1.0}), esdf.distance({1.95, 0.0, 1.0}), 1e-6);
  EXPECT_NEAR(esdf.distance({1.2, 0.0, 9.0}), esdf.distance({1.2, 0.0, 2.45}), 1e-6);
}

TEST(EsdfMap, BuildFromOccupancyMapEqualsBuildFromPoints) {
  std::mt19937 rng(11);
  const PointList pts = random_points(rng, 300, {-1.9f, -1.9f, 0.2f}, {1.9f, 1.9f, 2.4f});
  OccupancyMap occ;
  occ.insert_obstacles(pts);
  EsdfMap a(small_region(1.5));
  a.build(occ);
  EsdfMap b(small_region(1.5));
  b.build(pts);
  ASSERT_GT(a.obstacle_count(), 250u);
  EXPECT_EQ(a.obstacle_count(), b.obstacle_count());
  const VoxelIndex d = a.dims();
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y)
      for (int x = 0; x < d.x(); ++x)
        ASSERT_EQ(a.voxel_distance({x, y, z}), b.voxel_distance({x, y, z}));
}

std::size_t count_differences(const EsdfMap& a, const EsdfMap& b) {
  const VoxelIndex d = a.dims();
  std::size_t mismatches = 0;
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y)
      for (int x = 0; x < d.x(); ++x) {
        const VoxelIndex v(x, y, z);
        if (a.voxel_distance(v) != b.voxel_distance(v) ||
            a.is_inflated_voxel(v) != b.is_inflated_voxel(v) ||
            a.is_obstacle_voxel(v) != b.is_obstacle_voxel(v)) {
          ++mismatches;
        }
      }
  return mismatches;
}

TEST(EsdfMap, IncrementalUpdateEqualsFullRecompute) {
  EsdfConfig cfg;
  cfg.origin_m = Eigen::Vector3d(-6.0, -6.0, -0.5);
  cfg.size_m = Eigen::Vector3d(12.0, 12.0, 3.5);
  cfg.max_distance_m = 0.8;
  cfg.robot_radius_m = 0.3;
  std::mt19937 rng(5);
  OccupancyMap occ;
  occ.insert_obstacles(random_points(rng, 4000, {-6.0f, -6.0f, 0.0f}, {6.0f, 6.0f, 3.0f}));
  EsdfMap incremental(cfg);
  incremental.build(occ);
  const EsdfMap initial = incremental;

  // A sensor scan near one corner: clears along rays and adds a wall.
  PointList scan;
  for (double y = -5.5; y <= -2.5; y += 0.05)
    for (double z = 0.2; z <= 2.0; z += 0.05)
      scan.emplace_back(-3.0f, static_cast<float>(y), static_cast<float>(z));
  const Eigen::Vector3d sensor(-5.5, -4.0, 1.0);
  for (int i = 0; i < 4; ++i) {
    occ.insert_cloud(scan, sensor);
    incremental.update(occ);
    EXPECT_EQ(incremental.source_version(), occ.version());
    EsdfMap full(cfg);
    full.build(occ);
    EXPECT_EQ(count_differences(incremental, full), 0u);
  }
  // The change must be local to make this meaningful.
  const Aabb box = occ.last_update_box();
  EXPECT_LT(box.max_m.x(), -2.5);
  EXPECT_LT(box.max_m.y(), -2.0);
  // Direct obstacle insertion far from the scan, updated through the explicit box overload.
  occ.insert_obstacles(random_points(rng, 50, {3.0f, 3.0f, 0.5f}, {4.0f, 4.0f, 1.5f}));
  incremental.update(occ, occ.last_update_box());
  EsdfMap full(cfg);
  full.build(occ);
  EXPECT_EQ(count_differences(incremental, full), 0u);
  // The updates did change the field.
  EXPECT_GT(count_differences(initial, incremental), 100u);
}

// Incremental updates (which transform only around the changed box and write only its padded
// part) equal a full rebuild exactly, over seeded random scenes with solid boxes, truncation
// distances and scans from sensors inside, at the edge of and outside the region.
TEST(EsdfMap, IncrementalUpdateEqualsFullRecomputeOnRandomScenes) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    EsdfConfig cfg;
    cfg.origin_m = Eigen::Vector3d(-3.0 - 0.1 * (seed % 3), -3.0, -0.5);
    cfg.size_m = Eigen::Vector3d(6.0, 5.0 + 0.1 * seed, 3.0);
    cfg.max_distance_m = std::array<double, 3>{0.5, 0.8, 1.5}[seed % 3];
    cfg.robot_radius_m = std::min(0.3, cfg.max_distance_m);
    OccupancyMap occ;
    occ.insert_obstacles(random_points(rng, 1500, {-3.5f, -3.5f, 0.0f}, {3.5f, 3.5f, 2.5f}));
    for (int i = 0; i < 3; ++i) {  // solid boxes: voxels inside obstacles
      const Eigen::Vector3d lo =
          kRes * Eigen::Vector3d(std::floor(-35 + 60 * u(rng)), std::floor(-35 + 60 * u(rng)), 2.0);
      occ.insert_obstacles(solid_box(lo, lo + Eigen::Vector3d(1.0, 0.8, 1.2)));
    }
    EsdfMap incremental(cfg);
    incremental.build(occ);
    for (int scan_index = 0; scan_index < 5; ++scan_index) {
      const Eigen::Vector3d sensor(-4.0 + 8.0 * u(rng), -4.0 + 8.0 * u(rng), 0.3 + 1.5 * u(rng));
      const Eigen::Vector3f s = sensor.cast<float>();
      const PointList scan = random_points(rng, 300, s - Eigen::Vector3f(2.5f, 2.5f, 1.5f),
                                           s + Eigen::Vector3f(2.5f, 2.5f, 1.5f));
      occ.insert_cloud(scan, sensor);
      incremental.update(occ);
      EsdfMap full(cfg);
      full.build(occ);
      ASSERT_EQ(count_differences(incremental, full), 0u)
          << "seed " << seed << " scan " << scan_index;
    }
  }
}

/// An obstacle voxel cleared while the only other obstacle lies at `separation_m` along x: the
/// rows of the update's region beside it are written even when the transform's box misses them.
TEST(EsdfMap, IncrementalUpdateEqualsFullRecomputeWhenTheOtherObstacleIsFarAlongX) {
  for (const double direction : {1.0, -1.0}) {
    for (int step = 4; step <= 30; ++step) {
      const double separation_m = direction * kRes * step;
      EsdfConfig cfg;
      cfg.origin_m = Eigen::Vector3d(-3.0, -1.0, 0.0);
      cfg.size_m = Eigen::Vector3d(6.0, 2.0, 2.0);
      cfg.max_distance_m = 0.5;
      cfg.robot_radius_m = 0.2;
      OccupancyMap occ;
      occ.insert_obstacles(
          {{0.05f, 0.05f, 1.05f}, {static_cast<float>(0.05 + separation_m), 0.05f, 1.05f}});
      EsdfMap incremental(cfg);
      incremental.build(occ);
      // Rays through the first voxel (from below it, ending above it) clear it.
      const PointList ends{{0.05f, 0.05f, 1.6f}};
      for (int i = 0; i < 4; ++i) {  // one update per map version (the incremental path)
        occ.clear_rays(ends, Eigen::Vector3d(0.05, 0.05, 0.45));
        incremental.update(occ);
      }
      ASSERT_FALSE(occ.is_occupied({0.05, 0.05, 1.05}));
      EsdfMap full(cfg);
      full.build(occ);
      ASSERT_EQ(count_differences(incremental, full), 0u) << "separation " << separation_m << " m";
    }
  }
}

TEST(EsdfMap, QueriesAreConstAndConsistent) {
  EsdfMap esdf(small_region());
  esdf.build(solid_box({-0.2, -0.2, 0.8}, {0.2, 0.2, 1.2}));
  const EsdfMap& view = esdf;
  const Eigen::Vector3d q(0.7, 0.3, 1.1);
  EXPECT_EQ(view.distance(q), view.distance(q));
  Eigen::Vector3d g;
  EXPECT_TRUE(std::isfinite(view.distance_and_gradient(q, g)));
  EXPECT_TRUE(g.allFinite());
}

TEST(EsdfMap, RejectsInvalidConfig) {
  EsdfConfig c = small_region();
  c.resolution_m = 0.0;
  EXPECT_THROW(EsdfMap{c}, std::invalid_argument);
  c = small_region(1.0);
  c.robot_radius_m = 1.5;
  EXPECT_THROW(EsdfMap{c}, std::invalid_argument);
  c = small_region();
  c.size_m.z() = 0.1;
  EXPECT_THROW(EsdfMap{c}, std::invalid_argument);
}

}  // namespace
}  // namespace hyfcq::map
