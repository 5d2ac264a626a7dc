#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <unistd.h>

#include "hyfcq/map/occupancy_map.hpp"
#include "hyfcq/map/pcd_io.hpp"

namespace hyfcq::map {
namespace {

namespace fs = std::filesystem;

class MapIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("hyfcq_map_io_" + std::to_string(::getpid()) + "_" + info->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Expects `fn` to throw std::runtime_error mentioning `file` and `reason`.
  template <typename Fn>
  void expect_error(Fn fn, const std::string& file, const std::string& reason) {
    try {
      fn();
      ADD_FAILURE() << "no exception for " << file;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file), std::string::npos) << what;
      EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
  }

  fs::path dir_;
};

PointList random_points(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  PointList pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  return pts;
}

TEST_F(MapIo, PcdSaveLoadRoundTrip) {
  const PointList pts = random_points(1, 1234);
  save_pcd(path("cloud.pcd"), pts);
  const PointList back = load_pcd(path("cloud.pcd"));
  ASSERT_EQ(back.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(back[i], pts[i]) << i;
}

TEST_F(MapIo, LoadPcdReadsAsciiAndDropsNonFinitePoints) {
  std::ofstream(path("ascii.pcd")) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n"
                                      "TYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
                                      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
                                      "1 2 3\nnan nan nan\n4 5 6\n";
  const PointList pts = load_pcd(path("ascii.pcd"));
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[1], Eigen::Vector3f(4.0f, 5.0f, 6.0f));
}

TEST_F(MapIo, BadPcdFilesThrowNamingTheFileAndReason) {
  expect_error([&] { load_pcd(path("missing.pcd")); }, path("missing.pcd"), "does not exist");
  std::ofstream(path("empty.pcd")).close();
  expect_error([&] { load_pcd(path("empty.pcd")); }, path("empty.pcd"), "empty");
  std::ofstream(path("garbage.pcd")) << "\x01\x02 definitely not a point cloud \xff\n";
  expect_error([&] { load_pcd(path("garbage.pcd")); }, path("garbage.pcd"), "corrupt");
  // A valid binary file cut in half.
  save_pcd(path("full.pcd"), random_points(2, 1000));
  {
    std::ifstream in(path("full.pcd"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(path("truncated.pcd"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  expect_error([&] { load_pcd(path("truncated.pcd")); }, path("truncated.pcd"), "corrupt");
  std::ofstream(path("no_xyz.pcd")) << "VERSION 0.7\nFIELDS intensity\nSIZE 4\nTYPE F\nCOUNT 1\n"
                                       "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n0.5\n";
  expect_error([&] { load_pcd(path("no_xyz.pcd")); }, path("no_xyz.pcd"), "no x, y, z");
  std::ofstream(path("all_nan.pcd")) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                        "COUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n"
                                        "nan nan nan\n";
  expect_error([&] { load_pcd(path("all_nan.pcd")); }, path("all_nan.pcd"), "no finite points");
  fs::create_directories(dir_ / "a_dir.pcd");
  expect_error([&] { load_pcd(path("a_dir.pcd")); }, path("a_dir.pcd"), "not a regular file");
}

TEST_F(MapIo, SavePcdErrors) {
  EXPECT_THROW(save_pcd(path("x.pcd"), {}), std::invalid_argument);
  const std::string bad = path("no/such/dir/x.pcd");
  expect_error([&] { save_pcd(bad, random_points(3, 10)); }, bad, "cannot write");
}

TEST_F(MapIo, LoadMapFileDispatchesOnExtension) {
  const PointList pts{Eigen::Vector3f(0.05f, 0.05f, 1.05f), Eigen::Vector3f(1.05f, 0.05f, 1.05f)};
  save_pcd(path("obstacles.PCD"), pts);
  OccupancyMap map;
  MapFileInfo info = load_map_file(path("obstacles.PCD"), map);
  EXPECT_EQ(info.kind, MapFileKind::kPcd);
  EXPECT_EQ(info.point_count, 2u);
  EXPECT_EQ(info.occupied_leaf_count, 2u);
  EXPECT_TRUE(map.is_occupied({1.05, 0.05, 1.05}));

  OccupancyMap other;
  other.insert_obstacles({Eigen::Vector3f(-2.05f, 0.05f, 1.05f)});
  other.save_bt(path("map.bt"));
  info = load_map_file(path("map.bt"), map);  // replaces the map
  EXPECT_EQ(info.kind, MapFileKind::kOctomapBinary);
  EXPECT_EQ(info.occupied_leaf_count, 1u);
  EXPECT_TRUE(map.is_occupied({-2.05, 0.05, 1.05}));
  EXPECT_FALSE(map.is_occupied({1.05, 0.05, 1.05}));

  std::ofstream(path("map.txt")) << "1 2 3\n";
  expect_error([&] { load_map_file(path("map.txt"), map); }, path("map.txt"), "unknown map file");
  expect_error([&] { load_map_file(path("gone.bt"), map); }, path("gone.bt"), "does not exist");
}

}  // namespace
}  // namespace hyfcq::map
