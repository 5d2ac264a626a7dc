// Map library benchmarks: D435i-size cloud insertion, full ESDF over 20 × 20 × 5 m at 0.1 m,
// the whole per-frame path (preprocess + insert + incremental ESDF), distance + gradient queries,
// and map serialization size.
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <random>

#include "hyfcq/map/esdf_map.hpp"
#include "hyfcq/map/occupancy_map.hpp"
#include "hyfcq/map/preprocess.hpp"

namespace hyfcq::map {
namespace {

constexpr int kWidthPx = 640;
constexpr int kHeightPx = 480;
constexpr double kFxPx = 337.0;  // ≈ 87° horizontal field of view
constexpr double kFyPx = 433.0;  // ≈ 58° vertical field of view
constexpr double kDepthRangeM = 3.0;
constexpr double kFieldSizeM = 20.0;
constexpr double kPi = 3.14159265358979323846;

/// A depth image of ground, a wall and two pillars ahead of the camera, looking along +x, as a
/// world-frame cloud; pixels beyond 3 m are NaN (no return), like the camera.
PointList d435i_cloud(const Eigen::Vector3d& origin) {
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.005);
  PointList cloud;
  cloud.reserve(kWidthPx * kHeightPx);
  const float nan = std::nanf("");
  for (int v = 0; v < kHeightPx; ++v) {
    for (int u = 0; u < kWidthPx; ++u) {
      const Eigen::Vector3d dir =
          Eigen::Vector3d(1.0, -(u - kWidthPx / 2.0) / kFxPx, -(v - kHeightPx / 2.0) / kFyPx)
              .normalized();
      double t = std::numeric_limits<double>::infinity();
      if (dir.z() < 0.0) t = std::min(t, -origin.z() / dir.z());           // ground z = 0
      t = std::min(t, 2.6 / dir.x());  // wall 2.6 m ahead
      for (const Eigen::Vector2d& offset : {Eigen::Vector2d(1.2, 0.5), Eigen::Vector2d(1.8, -0.8)}) {
        const Eigen::Vector2d c = origin.head<2>() + offset;
        // Pillar of radius 0.25 m: solve |o + t d − c|² = r² in the x-y plane.
        const Eigen::Vector2d o = origin.head<2>() - c;
        const Eigen::Vector2d d = dir.head<2>();
        const double a = d.squaredNorm();
        const double b = 2.0 * o.dot(d);
        const double disc = b * b - 4.0 * a * (o.squaredNorm() - 0.0625);
        if (disc >= 0.0) {
          const double t_hit = (-b - std::sqrt(disc)) / (2.0 * a);
          if (t_hit > 0.0) t = std::min(t, t_hit);
        }
      }
      if (t > kDepthRangeM) {
        cloud.emplace_back(nan, nan, nan);
        continue;
      }
      cloud.push_back((origin + (t + noise(rng)) * dir).cast<float>());
    }
  }
  return cloud;
}

/// Surface samples (5 cm apart) of a seeded 20 × 20 m field: 25 low (0.5 m) and 15 tall
/// (2.5 m) boxes and cylinders of 0.3–1.0 m, like the project's random-field scenarios.
PointList random_field_points() {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> pos(-kFieldSizeM / 2 + 1.0, kFieldSizeM / 2 - 1.0);
  std::uniform_real_distribution<double> size(0.3, 1.0);
  constexpr double kStep = 0.05;
  PointList pts;
  for (int i = 0; i < 40; ++i) {
    const double h = i < 25 ? 0.5 : 2.5;
    const Eigen::Vector2d c(pos(rng), pos(rng));
    const double s = size(rng);
    if (i % 2 == 0) {  // box: side faces and top
      const double half = s / 2;
      for (double z = 0.0; z <= h; z += kStep) {
        for (double a = -half; a <= half; a += kStep) {
          for (const Eigen::Vector2d& q : {Eigen::Vector2d(a, -half), Eigen::Vector2d(a, half),
                                           Eigen::Vector2d(-half, a), Eigen::Vector2d(half, a)}) {
            pts.emplace_back(c.x() + q.x(), c.y() + q.y(), z);
          }
        }
      }
      for (double x = -half; x <= half; x += kStep)
        for (double y = -half; y <= half; y += kStep) pts.emplace_back(c.x() + x, c.y() + y, h);
    } else {  // cylinder: mantle and top
      const double r = s / 2;
      const int around = static_cast<int>(std::ceil(2 * kPi * r / kStep));
      for (double z = 0.0; z <= h; z += kStep) {
        for (int k = 0; k < around; ++k) {
          const double phi = 2 * kPi * k / around;
          pts.emplace_back(c.x() + r * std::cos(phi), c.y() + r * std::sin(phi), z);
        }
      }
      for (double x = -r; x <= r; x += kStep)
        for (double y = -r; y <= r; y += kStep)
          if (x * x + y * y <= r * r) pts.emplace_back(c.x() + x, c.y() + y, h);
    }
  }
  return pts;
}

EsdfConfig field_region() {
  EsdfConfig c;
  c.origin_m = Eigen::Vector3d(-kFieldSizeM / 2, -kFieldSizeM / 2, -0.5);
  c.size_m = Eigen::Vector3d(kFieldSizeM, kFieldSizeM, 5.0);
  c.resolution_m = 0.1;
  return c;
}

const OccupancyMap& field_map() {
  static const OccupancyMap map = [] {
    OccupancyMap m;
    m.insert_obstacles(random_field_points());
    return m;
  }();
  return map;
}

void BM_PreprocessD435iCloud(benchmark::State& state) {
  const Eigen::Vector3d origin(0.0, 0.0, 1.0);
  const PointList cloud = d435i_cloud(origin);
  PreprocessConfig cfg;
  cfg.leaf_size_m = 0.1;
  std::size_t kept = 0;
  for (auto _ : state) {
    PreprocessResult r = preprocess_cloud(cloud, origin, cfg);
    kept = r.points_m.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["input_points"] = static_cast<double>(cloud.size());
  state.counters["kept_points"] = static_cast<double>(kept);
}
BENCHMARK(BM_PreprocessD435iCloud)->Unit(benchmark::kMillisecond);

void BM_InsertD435iCloud(benchmark::State& state) {
  const Eigen::Vector3d origin(0.0, 0.0, 1.0);
  const PointList cloud = d435i_cloud(origin);
  PreprocessConfig cfg;
  cfg.leaf_size_m = 0.1;
  OccupancyMap map;
  std::size_t kept = 0;
  for (auto _ : state) {
    const PreprocessResult r = preprocess_cloud(cloud, origin, cfg);
    map.insert_cloud(r.points_m, origin);
    kept = r.points_m.size();
  }
  state.counters["input_points"] = static_cast<double>(cloud.size());
  state.counters["inserted_points"] = static_cast<double>(kept);
}
BENCHMARK(BM_InsertD435iCloud)->Unit(benchmark::kMillisecond);

void BM_EsdfFull20x20x5(benchmark::State& state) {
  const OccupancyMap& map = field_map();
  EsdfMap esdf(field_region());
  for (auto _ : state) {
    esdf.build(map);
    benchmark::ClobberMemory();
  }
  state.counters["voxels"] =
      static_cast<double>(esdf.dims().x()) * esdf.dims().y() * esdf.dims().z();
  state.counters["obstacle_voxels"] = static_cast<double>(esdf.obstacle_count());
}
BENCHMARK(BM_EsdfFull20x20x5)->Unit(benchmark::kMillisecond);

/// A live map of the random field and the ESDF built from it, for the per-frame benchmarks.
struct LiveField {
  OccupancyMap map;
  EsdfMap esdf{field_region()};
  LiveField() {
    map.insert_obstacles(random_field_points());
    esdf.build(map);
  }
};

void BM_EsdfIncrementalAfterD435iCloud(benchmark::State& state) {
  LiveField field;
  const Eigen::Vector3d origin(0.0, 0.0, 1.0);
  const PreprocessResult r = preprocess_cloud(d435i_cloud(origin), origin, {});
  for (auto _ : state) {
    field.map.insert_cloud(r.points_m, origin);
    field.esdf.update(field.map);
  }
}
BENCHMARK(BM_EsdfIncrementalAfterD435iCloud)->Unit(benchmark::kMillisecond);

/// The whole per-frame path of one 640 × 480 depth frame (preprocess with the library's default
/// 0.5–4.5 m range and 0.1 m leaf, ray-cast insertion) followed by the incremental ESDF update a
/// planner holding the live map would run, on the random field. Unlike the mapper (floor_height_m
/// 0.1), no floor is split off: the frame's floor returns are inserted as hits.
void BM_FramePipelineD435i(benchmark::State& state) {
  LiveField field;
  const Eigen::Vector3d origin(0.0, 0.0, 1.0);
  const PointList cloud = d435i_cloud(origin);
  const PreprocessConfig preprocess_config;
  std::size_t kept = 0;
  for (auto _ : state) {
    const PreprocessResult r = preprocess_cloud(cloud, origin, preprocess_config);
    field.map.insert_cloud(r.points_m, origin);
    field.esdf.update(field.map);
    kept = r.points_m.size();
  }
  state.counters["input_points"] = static_cast<double>(cloud.size());
  state.counters["inserted_points"] = static_cast<double>(kept);
}
BENCHMARK(BM_FramePipelineD435i)->Unit(benchmark::kMillisecond);

void BM_DistanceAndGradientQuery(benchmark::State& state) {
  static const EsdfMap esdf = [] {
    EsdfMap e(field_region());
    e.build(field_map());
    return e;
  }();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> xy(-kFieldSizeM / 2, kFieldSizeM / 2);
  std::uniform_real_distribution<double> z(0.0, 3.0);
  std::vector<Eigen::Vector3d> queries(4096);
  for (auto& q : queries) q = Eigen::Vector3d(xy(rng), xy(rng), z(rng));
  std::size_t i = 0;
  Eigen::Vector3d grad;
  for (auto _ : state) {
    benchmark::DoNotOptimize(esdf.distance_and_gradient(queries[i++ & 4095], grad));
    benchmark::DoNotOptimize(grad);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DistanceAndGradientQuery);

/// Times map.serialize() and reports the size in the counter "bytes".
void time_serialize(benchmark::State& state, const OccupancyMap& map) {
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::vector<uint8_t> out = map.serialize();
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

void BM_MapSerialize20x20x5(benchmark::State& state) {
  const OccupancyMap& map = field_map();
  time_serialize(state, map);
  state.counters["occupied_leaves"] = static_cast<double>(map.occupied_leaf_count());
  state.counters["occupied_voxels"] = static_cast<double>(map.occupied_voxel_centers().size());
}
BENCHMARK(BM_MapSerialize20x20x5)->Unit(benchmark::kMillisecond);

/// The same map after 8 depth scans along the diagonal also carries their free space.
void BM_MapSerialize20x20x5WithFreeSpace(benchmark::State& state) {
  OccupancyMap map;
  map.insert_obstacles(random_field_points());
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d origin(-8.0 + 2.0 * k, -8.0 + 2.0 * k, 1.0);
    map.insert_cloud(preprocess_cloud(d435i_cloud(origin), origin, {}).points_m, origin);
  }
  time_serialize(state, map);
  state.counters["nodes"] = static_cast<double>(map.octree().size());
}
BENCHMARK(BM_MapSerialize20x20x5WithFreeSpace)->Unit(benchmark::kMillisecond);

void BM_MapDeserialize20x20x5(benchmark::State& state) {
  const std::vector<uint8_t> bytes = field_map().serialize();
  OccupancyMap map;
  for (auto _ : state) map.deserialize(bytes);
  state.counters["bytes"] = static_cast<double>(bytes.size());
}
BENCHMARK(BM_MapDeserialize20x20x5)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hyfcq::map

BENCHMARK_MAIN();
