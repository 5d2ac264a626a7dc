#include "hyfcq/map/occupancy_map.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <tuple>
#include <unistd.h>

namespace hyfcq::map {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::temp_directory_path() /
                 ("hyfcq_map_" + std::to_string(::getpid()) + "_" + info->name());
  fs::create_directories(dir);
  return dir;
}

std::set<std::tuple<long, long, long>> voxel_set(const OccupancyMap& map) {
  std::set<std::tuple<long, long, long>> out;
  const double res = map.resolution_m();
  for (const auto& c : map.occupied_voxel_centers()) {
    out.emplace(std::lround(std::floor(c.x() / res)), std::lround(std::floor(c.y() / res)),
                std::lround(std::floor(c.z() / res)));
  }
  return out;
}

PointList random_points(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  PointList pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng), 0.5f * u(rng) + 1.5f);
  return pts;
}

TEST(OccupancyMap, DefaultsAreFastPlannerValues) {
  const OccupancyMapConfig c;
  EXPECT_DOUBLE_EQ(c.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(c.prob_hit, 0.65);
  EXPECT_DOUBLE_EQ(c.prob_miss, 0.35);
  EXPECT_DOUBLE_EQ(c.clamp_min, 0.12);
  EXPECT_DOUBLE_EQ(c.clamp_max, 0.90);
  EXPECT_DOUBLE_EQ(c.occupancy_threshold, 0.80);
  EXPECT_DOUBLE_EQ(c.max_range_m, 4.5);
}

TEST(OccupancyMap, InsertObstaclesMarksVoxelsOccupied) {
  OccupancyMap map;
  EXPECT_EQ(map.query({1.05, 0.05, 1.05}), Occupancy::kUnknown);
  map.insert_obstacles({Eigen::Vector3f(1.02f, 0.03f, 1.01f)});
  EXPECT_EQ(map.query({1.05, 0.05, 1.05}), Occupancy::kOccupied);
  EXPECT_NEAR(map.probability({1.05, 0.05, 1.05}), 0.90, 1e-3);
  EXPECT_EQ(map.query({1.15, 0.05, 1.05}), Occupancy::kUnknown);
  EXPECT_EQ(map.occupied_leaf_count(), 1u);
}

TEST(OccupancyMap, RayInsertionClearsFreeSpaceAndMarksEndpoints) {
  OccupancyMap map;
  const Eigen::Vector3d blocker(1.55, 0.05, 1.05);
  map.insert_obstacles({blocker.cast<float>()});
  ASSERT_TRUE(map.is_occupied(blocker));

  const Eigen::Vector3d sensor(0.05, 0.05, 1.05);
  const PointList scan{Eigen::Vector3f(3.05f, 0.05f, 1.05f)};
  int passes = 0;
  while (map.is_occupied(blocker) && passes < 10) {
    map.insert_cloud(scan, sensor);
    ++passes;
  }
  // clamp_max 0.9 minus misses of 0.35 each: below the 0.8 threshold after two rays.
  EXPECT_EQ(passes, 2);
  EXPECT_EQ(map.query(blocker), Occupancy::kFree);
  EXPECT_EQ(map.query({0.85, 0.05, 1.05}), Occupancy::kFree);
  // Endpoint: 0.65 after one hit, occupied (≥ 0.8) from the third hit on.
  EXPECT_FALSE(map.is_occupied({3.05, 0.05, 1.05}));
  map.insert_cloud(scan, sensor);
  EXPECT_TRUE(map.is_occupied({3.05, 0.05, 1.05}));
  // A few more rays drive the blocker well below even odds.
  for (int i = 0; i < 3; ++i) map.insert_cloud(scan, sensor);
  EXPECT_LT(map.probability(blocker), 0.5);
  // Beyond the endpoint nothing is known.
  EXPECT_EQ(map.query({3.35, 0.05, 1.05}), Occupancy::kUnknown);
}

// insert_cloud gives the tree octomap's own insertPointCloud(discretize = true, non-lazy) gives:
// same nodes, same log-odds, leaf by leaf, after several scans with duplicates, non-finite points,
// points beyond max_range_m and points on the sensor, on top of pre-inserted obstacles.
TEST(OccupancyMap, CloudInsertionEqualsOctomapsDiscretizedInsertion) {
  const OccupancyMapConfig cfg;
  OccupancyMap map(cfg);
  octomap::OcTree reference(cfg.resolution_m);
  reference.setProbHit(cfg.prob_hit);
  reference.setProbMiss(cfg.prob_miss);
  reference.setClampingThresMin(cfg.clamp_min);
  reference.setClampingThresMax(cfg.clamp_max);
  reference.setOccupancyThres(cfg.occupancy_threshold);
  const PointList obstacles = random_points(3, 400);
  map.insert_obstacles(obstacles);
  for (const Eigen::Vector3f& p : obstacles) {
    reference.setNodeValue(octomap::point3d(p.x(), p.y(), p.z()),
                           reference.getClampingThresMaxLog(), /*lazy_eval=*/true);
  }
  reference.updateInnerOccupancy();
  reference.prune();

  std::mt19937 rng(21);
  std::uniform_real_distribution<float> u(-7.0f, 7.0f);
  for (int scan_index = 0; scan_index < 6; ++scan_index) {
    const Eigen::Vector3d sensor(0.5 * scan_index - 1.0, 0.3 * scan_index, 1.0);
    PointList scan;
    for (int i = 0; i < 1500; ++i) scan.emplace_back(u(rng), u(rng), 0.5f * u(rng) + 1.0f);
    for (int i = 0; i < 100; ++i) scan.push_back(scan[i]);  // duplicates
    scan.emplace_back(std::nanf(""), 0.0f, 0.0f);
    scan.push_back(sensor.cast<float>());
    map.insert_cloud(scan, sensor);

    octomap::Pointcloud cloud;
    for (const Eigen::Vector3f& p : scan) {
      if (p.allFinite()) cloud.push_back(p.x(), p.y(), p.z());
    }
    reference.insertPointCloud(cloud, octomap::point3d(sensor.x(), sensor.y(), sensor.z()),
                               cfg.max_range_m, /*lazy_eval=*/false, /*discretize=*/true);

    const octomap::OcTree& tree = map.octree();
    ASSERT_EQ(tree.size(), reference.size()) << "scan " << scan_index;
    auto it = tree.begin_leafs();
    auto ref = reference.begin_leafs();
    for (; ref != reference.end_leafs(); ++it, ++ref) {
      ASSERT_TRUE(it != tree.end_leafs());
      ASSERT_EQ(it.getKey(), ref.getKey());
      ASSERT_EQ(it.getDepth(), ref.getDepth());
      ASSERT_EQ(it->getLogOdds(), ref->getLogOdds()) << "scan " << scan_index;
    }
    EXPECT_TRUE(it == tree.end_leafs());
  }
}

TEST(OccupancyMap, ObstaclesExtendUpwardUntilARayShowsFreeSpace) {
  OccupancyMap map;
  map.insert_obstacles({Eigen::Vector3f(1.05f, 0.05f, 0.05f), Eigen::Vector3f(2.05f, 0.05f, 0.05f)});
  // A ray along z = 0.35 m over the second column: free there after a few passes.
  const Eigen::Vector3d sensor(1.75, 0.05, 0.35);
  for (int i = 0; i < 3; ++i) map.insert_cloud({Eigen::Vector3f(2.95f, 0.05f, 0.35f)}, sensor);
  ASSERT_LT(map.probability({2.05, 0.05, 0.35}), 0.5);
  const size_t marked = map.extend_obstacles_upward(0.5);
  // First column: 0.15 .. 0.55 m, all unknown before.
  for (double z : {0.15, 0.25, 0.35, 0.45, 0.55}) {
    EXPECT_TRUE(map.is_occupied({1.05, 0.05, z})) << z;
  }
  EXPECT_FALSE(map.is_occupied({1.05, 0.05, 0.65}));
  // Second column: up to the free voxel the ray crossed, not beyond.
  EXPECT_TRUE(map.is_occupied({2.05, 0.05, 0.15}));
  EXPECT_TRUE(map.is_occupied({2.05, 0.05, 0.25}));
  EXPECT_FALSE(map.is_occupied({2.05, 0.05, 0.35}));
  EXPECT_FALSE(map.is_occupied({2.05, 0.05, 0.45}));
  // The ray's endpoint (2.95, 0.05, 0.35) is a seen obstacle too: 0.45 .. 0.85 m above it.
  EXPECT_TRUE(map.is_occupied({2.95, 0.05, 0.85}));
  EXPECT_EQ(marked, 5u + 2u + 5u);
  EXPECT_EQ(map.extend_obstacles_upward(0.0), 0u);
}

/// A wall face at y = 0.15 seen square-on (scan A, x 2.0-3.0), then at a 15 degree slant from
/// further back (scan B, x 3.0-3.5): B's rays run beside the face for 0.05 / sin 15 = 0.19 m
/// before they end. Whether the face voxels at x 2.8-3.0 survive B.
bool slanted_rays_keep_the_face(double free_space_margin_m) {
  OccupancyMapConfig config;
  config.free_space_margin_m = free_space_margin_m;
  OccupancyMap map(config);
  constexpr double kFaceY = 0.15;
  constexpr double kZ = 0.55;
  PointList a;
  for (double x = 2.0; x < 3.0; x += 0.05) a.emplace_back(x, kFaceY, kZ);
  PointList b;
  for (double x = 3.0; x <= 3.5; x += 0.05) b.emplace_back(x, kFaceY, kZ);
  const Eigen::Vector3d sensor_a(2.5, 1.5, kZ);
  const Eigen::Vector3d sensor_b(0.0, kFaceY + 3.0 * std::tan(15.0 * M_PI / 180.0), kZ);
  for (int i = 0; i < 3; ++i) map.insert_cloud(a, sensor_a);
  EXPECT_TRUE(map.is_occupied({2.85, kFaceY, kZ}));
  EXPECT_TRUE(map.is_occupied({2.95, kFaceY, kZ}));
  for (int i = 0; i < 3; ++i) map.insert_cloud(b, sensor_b);
  EXPECT_TRUE(map.is_occupied({3.25, kFaceY, kZ})) << "B's own returns";
  const Eigen::Vector3d halfway = 0.5 * (sensor_b + Eigen::Vector3d(3.0, kFaceY, kZ));
  EXPECT_EQ(map.query(halfway), Occupancy::kFree) << "B still clears its open space";
  return map.is_occupied({2.85, kFaceY, kZ}) && map.is_occupied({2.95, kFaceY, kZ});
}

TEST(OccupancyMap, FreeSpaceMarginKeepsAFaceThatRaysGraze) {
  EXPECT_FALSE(slanted_rays_keep_the_face(0.0)) << "octomap's rule erodes the face";
  EXPECT_TRUE(slanted_rays_keep_the_face(0.3));
}

TEST(OccupancyMap, FloorRaysClearSpaceButMarkNoObstacle) {
  OccupancyMapConfig config;
  config.free_space_margin_m = 0.3;  // as the mapper: the floor rays run to their end anyway
  OccupancyMap map(config);
  const Eigen::Vector3d sensor(0.0, 0.0, 1.0);
  // A noise return just above the floor, hit twice: occupied.
  const PointList noise{{2.05f, 0.05f, 0.15f}};
  map.insert_cloud(noise, sensor);
  map.insert_cloud(noise, sensor);
  map.insert_cloud(noise, sensor);
  ASSERT_TRUE(map.is_occupied({2.05, 0.05, 0.15}));
  // Floor returns just behind it: their rays pass through its voxel and clear it, and the
  // voxel a floor ray ends in gets no update from it (the farthest one, crossed by no other
  // ray, stays unknown: never occupied).
  const PointList floor{{2.45f, 0.05f, 0.0f}, {2.35f, 0.05f, 0.0f}, {2.55f, 0.05f, 0.0f}};
  for (int i = 0; i < 6; ++i) map.clear_rays(floor, sensor);
  EXPECT_EQ(map.query({2.05, 0.05, 0.15}), Occupancy::kFree);
  EXPECT_EQ(map.query({2.55, 0.05, 0.0}), Occupancy::kUnknown);
  EXPECT_EQ(map.query({1.0, 0.02, 0.6}), Occupancy::kFree) << "the open space on the way";
  const uint64_t version = map.version();
  map.clear_rays({}, sensor);
  EXPECT_EQ(map.version(), version) << "nothing to clear changes nothing";
  EXPECT_THROW(map.clear_rays(floor, Eigen::Vector3d(NAN, 0.0, 1.0)), std::invalid_argument);
}

TEST(OccupancyMap, LongRaysAreTruncatedAtMaxRange) {
  OccupancyMap map;  // max range 4.5 m
  map.insert_cloud({Eigen::Vector3f(6.05f, 0.05f, 1.05f)}, {0.05, 0.05, 1.05});
  EXPECT_EQ(map.query({6.05, 0.05, 1.05}), Occupancy::kUnknown);
  EXPECT_EQ(map.query({5.05, 0.05, 1.05}), Occupancy::kUnknown);
  EXPECT_EQ(map.query({4.05, 0.05, 1.05}), Occupancy::kFree);
  EXPECT_LE(map.last_update_box().max_m.x(), 4.7);
}

TEST(OccupancyMap, VersionBumpsOnEveryChangeAndBoxCoversTheUpdate) {
  OccupancyMap map;
  EXPECT_EQ(map.version(), 0u);
  EXPECT_TRUE(map.last_update_box().empty());
  map.insert_cloud({}, Eigen::Vector3d::Zero());
  map.insert_obstacles({});
  map.insert_obstacles({Eigen::Vector3f(NAN, 0.0f, 0.0f)});
  EXPECT_EQ(map.version(), 0u);  // nothing changed

  map.insert_obstacles({Eigen::Vector3f(1.0f, 2.0f, 0.5f), Eigen::Vector3f(-1.0f, 0.5f, 1.5f)});
  EXPECT_EQ(map.version(), 1u);
  Aabb box = map.last_update_box();
  EXPECT_TRUE(box.contains({1.0, 2.0, 0.5}));
  EXPECT_TRUE(box.contains({-1.0, 0.5, 1.5}));
  EXPECT_FALSE(box.contains({0.0, 0.0, 0.0}));

  const Eigen::Vector3d sensor(-2.0, -2.0, 1.0);
  map.insert_cloud({Eigen::Vector3f(0.0f, -2.0f, 1.0f), Eigen::Vector3f(NAN, 1.0f, 1.0f)}, sensor);
  EXPECT_EQ(map.version(), 2u);
  box = map.last_update_box();
  EXPECT_TRUE(box.contains(sensor));
  EXPECT_TRUE(box.contains({0.0, -2.0, 1.0}));
  EXPECT_FALSE(box.contains({1.0, 2.0, 0.5}));
  EXPECT_LE(box.max_m.x() - box.min_m.x(), 2.2 + 1e-9);

  map.clear();
  EXPECT_EQ(map.version(), 3u);
  EXPECT_EQ(map.occupied_leaf_count(), 0u);
  EXPECT_TRUE(map.last_update_box().contains({1.0, 2.0, 0.5}));
  EXPECT_THROW(map.insert_cloud({}, Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
}

TEST(OccupancyMap, SerializeDeserializeRoundTrip) {
  OccupancyMap map;
  map.insert_obstacles(random_points(3, 2000));
  map.insert_cloud(random_points(4, 300), {0.0, 0.0, 1.0});
  const auto bytes = map.serialize();
  ASSERT_GT(bytes.size(), 100u);

  OccupancyMapConfig other_res;
  other_res.resolution_m = 0.25;
  OccupancyMap copy(other_res);
  copy.deserialize(bytes);
  EXPECT_DOUBLE_EQ(copy.resolution_m(), 0.1);
  EXPECT_EQ(copy.version(), 1u);
  EXPECT_EQ(voxel_set(copy), voxel_set(map));
  EXPECT_GT(voxel_set(copy).size(), 1000u);
  // Free space survives too.
  EXPECT_EQ(copy.query({0.05, 0.05, 1.05}), map.query({0.05, 0.05, 1.05}));
  // Byte-identical on a second trip.
  EXPECT_EQ(copy.serialize(), bytes);
  // The update box covers the new map.
  for (const auto& c : copy.occupied_voxel_centers()) {
    ASSERT_TRUE(copy.last_update_box().contains(c.cast<double>())) << c.transpose();
  }
}

TEST(OccupancyMap, SerializedBytesMatchOctomapsOwnBinaryFormat) {
  OccupancyMap map;
  map.insert_obstacles(random_points(8, 1500));
  map.insert_cloud(random_points(9, 200), {0.0, 0.0, 1.0});
  const std::vector<uint8_t> ours = map.serialize();
  std::ostringstream theirs_stream;
  ASSERT_TRUE(map.octree().writeBinaryConst(theirs_stream));
  const std::string theirs = theirs_stream.str();
  // Same node data after the header.
  const std::string marker = "\ndata\n";
  const std::string ours_s(ours.begin(), ours.end());
  ASSERT_NE(ours_s.find(marker), std::string::npos);
  EXPECT_EQ(ours_s.substr(ours_s.find(marker)), theirs.substr(theirs.find(marker)));
  // And OctoMap's reader accepts our stream.
  octomap::OcTree tree(0.5);
  std::istringstream in(ours_s);
  ASSERT_TRUE(tree.readBinary(in));
  EXPECT_EQ(tree.size(), map.octree().size());
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.1);
}

TEST(OccupancyMap, DeserializeRejectsCorruptBytesAndKeepsTheMap) {
  OccupancyMap map;
  map.insert_obstacles(random_points(5, 500));
  const auto good = map.serialize();
  const auto before = voxel_set(map);
  const uint64_t version = map.version();

  auto expect_rejected = [&](const std::vector<uint8_t>& bytes, const std::string& reason) {
    try {
      map.deserialize(bytes, "dds:map");
      ADD_FAILURE() << "accepted: " << reason;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("dds:map"), std::string::npos) << e.what();
    }
    EXPECT_EQ(map.version(), version);
    EXPECT_EQ(voxel_set(map), before);
  };
  expect_rejected({}, "empty");
  const std::string garbage = "this is not an octree\nat all\n";
  expect_rejected({garbage.begin(), garbage.end()}, "garbage");
  expect_rejected({good.begin(), good.end() - 10}, "truncated");
  std::string wrong_size(good.begin(), good.end());
  const auto pos = wrong_size.find("size ");
  ASSERT_NE(pos, std::string::npos);
  wrong_size.insert(pos + 5, "1");
  expect_rejected({wrong_size.begin(), wrong_size.end()}, "size mismatch");
  std::string color(good.begin(), good.end());
  color.replace(color.find("id OcTree"), 9, "id ColorOcTree");
  expect_rejected({color.begin(), color.end()}, "other tree type");
}

TEST(OccupancyMap, BtFileRoundTripAndErrorsNameTheFile) {
  const fs::path dir = temp_dir();
  OccupancyMap map;
  map.insert_obstacles(random_points(6, 800));
  const std::string path = (dir / "map.bt").string();
  map.save_bt(path);
  OccupancyMap loaded;
  loaded.load_bt(path);
  EXPECT_EQ(voxel_set(loaded), voxel_set(map));

  auto expect_error = [](OccupancyMap& m, const std::string& p, const std::string& reason) {
    try {
      m.load_bt(p);
      ADD_FAILURE() << "no exception for " << p;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(p), std::string::npos) << what;
      EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
  };
  expect_error(loaded, (dir / "missing.bt").string(), "does not exist");
  const std::string empty = (dir / "empty.bt").string();
  std::ofstream(empty).close();
  expect_error(loaded, empty, "empty");
  const std::string corrupt = (dir / "corrupt.bt").string();
  std::ofstream(corrupt) << "# Octomap OcTree binary file\nid OcTree\nsize 99\nres 0.1\ndata\nxx";
  expect_error(loaded, corrupt, "truncated");
  EXPECT_EQ(voxel_set(loaded), voxel_set(map));  // failed loads leave the map alone
  EXPECT_THROW(map.save_bt((dir / "no_such_dir" / "x.bt").string()), std::runtime_error);
  fs::remove_all(dir);
}

TEST(OccupancyMap, RejectsInvalidConfig) {
  OccupancyMapConfig c;
  c.resolution_m = -0.1;
  EXPECT_THROW(OccupancyMap{c}, std::invalid_argument);
  c = {};
  c.prob_hit = 0.4;
  EXPECT_THROW(OccupancyMap{c}, std::invalid_argument);
  c = {};
  c.clamp_max = 0.7;  // below the occupancy threshold: nothing could ever be occupied
  EXPECT_THROW(OccupancyMap{c}, std::invalid_argument);
}

}  // namespace
}  // namespace hyfcq::map
