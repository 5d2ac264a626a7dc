#include "hyfcq/map/preprocess.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <tuple>

namespace hyfcq::map {
namespace {

TEST(Preprocess, DropsAndCountsNonFinitePoints) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const PointList in{{1.0f, 0.0f, 1.0f}, {nan, 0.0f, 1.0f}, {2.0f, inf, 1.0f},
                     {0.0f, 2.0f, -inf}, {0.0f, 2.5f, 1.0f}};
  PreprocessConfig cfg;
  cfg.leaf_size_m = 0.0;
  const PreprocessResult r = preprocess_cloud(in, Eigen::Vector3d(0.0, 0.0, 1.0), cfg);
  EXPECT_EQ(r.input_count, 5u);
  EXPECT_EQ(r.non_finite_count, 3u);
  EXPECT_EQ(r.in_range_count, 2u);
  ASSERT_EQ(r.points_m.size(), 2u);
  for (const auto& p : r.points_m) EXPECT_TRUE(p.allFinite());
}

TEST(Preprocess, RangeFilterIsAroundTheSensorOrigin) {
  const Eigen::Vector3d origin(10.0, -5.0, 1.0);
  const Eigen::Vector3f o = origin.cast<float>();
  const PointList in{o + Eigen::Vector3f(0.3f, 0.0f, 0.0f), o + Eigen::Vector3f(0.0f, 1.0f, 0.0f),
                     o + Eigen::Vector3f(0.0f, 0.0f, -0.9f), o + Eigen::Vector3f(4.0f, 0.0f, 0.5f),
                     o + Eigen::Vector3f(5.0f, 0.0f, 0.0f)};
  PreprocessConfig cfg;  // 0.5 .. 4.5 m
  cfg.leaf_size_m = 0.0;
  const PreprocessResult r = preprocess_cloud(in, origin, cfg);
  EXPECT_EQ(r.too_close_count, 1u);
  EXPECT_EQ(r.too_far_count, 1u);
  EXPECT_EQ(r.in_range_count, 3u);
  EXPECT_EQ(r.points_m.size(), 3u);
  for (const auto& p : r.points_m) {
    const double range = (p - o).norm();
    EXPECT_GE(range, 0.5);
    EXPECT_LE(range, 4.5);
  }
}

TEST(Preprocess, VoxelGridDownSamplesToOnePointPerLeaf) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.01f, 0.09f);
  PointList in;
  for (int i = 0; i < 500; ++i) in.emplace_back(2.0f + u(rng), u(rng), 1.0f + u(rng));   // leaf A
  for (int i = 0; i < 300; ++i) in.emplace_back(2.0f + u(rng), 1.0f + u(rng), u(rng));   // leaf B
  PreprocessConfig cfg;
  cfg.leaf_size_m = 0.1;
  const PreprocessResult r = preprocess_cloud(in, Eigen::Vector3d::Zero(), cfg);
  EXPECT_EQ(r.in_range_count, 800u);
  ASSERT_EQ(r.points_m.size(), 2u);
  // Centroids stay inside their leaves.
  for (const auto& p : r.points_m) {
    EXPECT_GT(p.x(), 2.0f);
    EXPECT_LT(p.x(), 2.1f);
  }
  // A coarser leaf merges everything in one 2 m cube.
  cfg.leaf_size_m = 2.0;
  EXPECT_EQ(preprocess_cloud(in, Eigen::Vector3d::Zero(), cfg).points_m.size(), 1u);
}

// The voxel grid's rule (PCL VoxelGrid's, which it replaced): a point belongs to the leaf
// ⌊coordinate · (1 / leaf)⌋ computed in float; each leaf gives the centroid of its points; the
// output is ordered by leaf z, then y, then x. Checked against a direct implementation of that
// rule on clouds with negative coordinates, points exactly on leaf borders and a far origin.
TEST(Preprocess, VoxelGridGivesLeafCentroidsInLeafOrder) {
  std::mt19937 rng(11);
  for (const double leaf_m : {0.1, 0.05, 0.37}) {
    for (const Eigen::Vector3d& origin :
         {Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d(-120.5, 55.1, 0.8)}) {
      const Eigen::Vector3f o = origin.cast<float>();
      std::uniform_real_distribution<float> offset(-3.0f, 3.0f);
      std::uniform_int_distribution<int> border(-30, 30);
      PointList in;
      for (int i = 0; i < 20000; ++i)
        in.push_back(o + Eigen::Vector3f(offset(rng), offset(rng), offset(rng)));
      for (int i = 0; i < 2000; ++i) {  // on leaf borders
        in.push_back(o + static_cast<float>(leaf_m) *
                             Eigen::Vector3f(border(rng), border(rng), border(rng)));
      }
      PreprocessConfig cfg;
      cfg.leaf_size_m = leaf_m;
      const PreprocessResult r = preprocess_cloud(in, origin, cfg);

      const float inverse_leaf = 1.0f / static_cast<float>(leaf_m);
      std::map<std::tuple<int, int, int>, std::pair<Eigen::Vector3d, int>> leaves;  // (z, y, x)
      for (const Eigen::Vector3f& p : in) {
        const double range_sq = (p - o).cast<double>().squaredNorm();
        if (range_sq < cfg.min_range_m * cfg.min_range_m ||
            range_sq > cfg.max_range_m * cfg.max_range_m) {
          continue;
        }
        auto key = std::make_tuple(static_cast<int>(std::floor(p.z() * inverse_leaf)),
                                   static_cast<int>(std::floor(p.y() * inverse_leaf)),
                                   static_cast<int>(std::floor(p.x() * inverse_leaf)));
        auto& sum = leaves.try_emplace(key, Eigen::Vector3d::Zero(), 0).first->second;
        sum.first += p.cast<double>();
        ++sum.second;
      }
      ASSERT_EQ(r.points_m.size(), leaves.size()) << "leaf " << leaf_m;
      std::size_t i = 0;
      for (const auto& [key, sum] : leaves) {
        const Eigen::Vector3d centroid = sum.first / sum.second;
        EXPECT_LT((r.points_m[i++].cast<double>() - centroid).cwiseAbs().maxCoeff(), 1e-4)
            << "leaf " << leaf_m << " index " << i - 1;
      }
    }
  }
}

TEST(Preprocess, FloorReturnsAreSplitOffInOrder) {
  PreprocessConfig config;
  config.leaf_size_m = 0.0;
  const PointList cloud{{1.0f, 0.0f, 0.0f},
                        {1.2f, 0.0f, 0.5f},
                        {1.4f, 0.0f, 0.05f},
                        {1.6f, 0.0f, 0.11f},
                        {1.8f, 0.0f, -0.02f}};
  const Eigen::Vector3d origin(0.0, 0.0, 0.3);
  const PreprocessResult none = preprocess_cloud(cloud, origin, config);
  EXPECT_EQ(none.points_m.size(), 5u) << "no floor by default";
  EXPECT_TRUE(none.floor_points_m.empty());
  config.floor_height_m = 0.1;
  const PreprocessResult r = preprocess_cloud(cloud, origin, config);
  ASSERT_EQ(r.floor_points_m.size(), 3u);
  EXPECT_FLOAT_EQ(r.floor_points_m[0].x(), 1.0f);
  EXPECT_FLOAT_EQ(r.floor_points_m[1].x(), 1.4f);
  EXPECT_FLOAT_EQ(r.floor_points_m[2].x(), 1.8f);
  ASSERT_EQ(r.points_m.size(), 2u);
  EXPECT_FLOAT_EQ(r.points_m[0].x(), 1.2f);
  EXPECT_FLOAT_EQ(r.points_m[1].x(), 1.6f);
  config.floor_height_m = std::nan("");
  EXPECT_THROW(preprocess_cloud(cloud, origin, config), std::invalid_argument);
}

TEST(Preprocess, RejectsBadConfigAndOrigin) {
  PreprocessConfig cfg;
  cfg.max_range_m = 0.2;  // below min range
  EXPECT_THROW(preprocess_cloud({}, Eigen::Vector3d::Zero(), cfg), std::invalid_argument);
  cfg = {};
  cfg.leaf_size_m = -1.0;
  EXPECT_THROW(preprocess_cloud({}, Eigen::Vector3d::Zero(), cfg), std::invalid_argument);
  EXPECT_THROW(preprocess_cloud({}, Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
}

TEST(Preprocess, EmptyCloudGivesEmptyResult) {
  const PreprocessResult r = preprocess_cloud({}, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.input_count, 0u);
  EXPECT_TRUE(r.points_m.empty());
}

}  // namespace
}  // namespace hyfcq::map
