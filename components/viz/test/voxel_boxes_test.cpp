// merge_voxels: the boxes cover exactly the input voxels (no voxel missed, none invented,
// none covered twice) and solid blocks collapse to one box.
#include "hyfcq/viz/voxel_boxes.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>

namespace hyfcq::viz {
namespace {

constexpr double kRes = 0.1;

using Key = std::array<long long, 3>;

Eigen::Vector3d center(long long x, long long y, long long z) {
  return Eigen::Vector3d((x + 0.5) * kRes, (y + 0.5) * kRes, (z + 0.5) * kRes);
}

/// Grid cells covered by each box, counted.
std::map<Key, int> covered(const std::vector<VoxelBox>& boxes) {
  std::map<Key, int> out;
  for (const auto& b : boxes) {
    const Eigen::Vector3d lo = b.center_m - 0.5 * b.size_m;
    const Eigen::Vector3d n = b.size_m / kRes;
    size_t cells = 0;
    for (long long i = 0; i < std::llround(n.x()); ++i) {
      for (long long j = 0; j < std::llround(n.y()); ++j) {
        for (long long k = 0; k < std::llround(n.z()); ++k) {
          ++out[{std::llround(lo.x() / kRes) + i, std::llround(lo.y() / kRes) + j, std::llround(lo.z() / kRes) + k}];
          ++cells;
        }
      }
    }
    EXPECT_EQ(cells, b.voxel_count);
  }
  return out;
}

TEST(VoxelBoxes, SolidBlockIsOneBox) {
  std::vector<Eigen::Vector3d> pts;
  for (int x = 20; x < 25; ++x)
    for (int y = -5; y < 5; ++y)
      for (int z = 0; z < 10; ++z) pts.push_back(center(x, y, z));
  const auto boxes = merge_voxels(pts, kRes);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].voxel_count, 500u);
  EXPECT_NEAR(boxes[0].center_m.x(), 2.25, 1e-9);
  EXPECT_NEAR(boxes[0].center_m.y(), 0.0, 1e-9);
  EXPECT_NEAR(boxes[0].center_m.z(), 0.5, 1e-9);
  EXPECT_NEAR(boxes[0].size_m.x(), 0.5, 1e-9);
  EXPECT_NEAR(boxes[0].size_m.y(), 1.0, 1e-9);
  EXPECT_NEAR(boxes[0].size_m.z(), 1.0, 1e-9);
}

TEST(VoxelBoxes, TwoSeparateBlocksAndAnLShape) {
  std::vector<Eigen::Vector3d> pts;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y) pts.push_back(center(x, y, 0));  // 3x3 plate
  for (int z = 5; z < 8; ++z) pts.push_back(center(10, 10, z));  // a column
  for (int x = 0; x < 4; ++x) pts.push_back(center(x, 20, 2));   // L: a row ...
  for (int y = 21; y < 24; ++y) pts.push_back(center(0, y, 2));  // ... and a leg
  const auto boxes = merge_voxels(pts, kRes);
  EXPECT_EQ(boxes.size(), 4u);  // plate, column, row, leg
  const auto cover = covered(boxes);
  EXPECT_EQ(cover.size(), pts.size());
  for (const auto& [k, n] : cover) EXPECT_EQ(n, 1);
}

TEST(VoxelBoxes, RandomVoxelsAreCoveredExactlyOnce) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> d(-6, 6);
  std::set<Key> truth;
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 1500; ++i) {
    const Key k{d(rng), d(rng), d(rng) + 3};
    truth.insert(k);
    pts.push_back(center(k[0], k[1], k[2]));
    if (i % 7 == 0) pts.push_back(center(k[0], k[1], k[2]));  // duplicates are ignored
  }
  pts.push_back(Eigen::Vector3d(NAN, 0, 0));  // ignored
  const auto boxes = merge_voxels(pts, kRes);
  const auto cover = covered(boxes);
  ASSERT_EQ(cover.size(), truth.size());
  for (const auto& [k, n] : cover) {
    EXPECT_TRUE(truth.count(k)) << "box covers a free cell " << k[0] << "," << k[1] << "," << k[2];
    EXPECT_EQ(n, 1) << "cell covered twice";
  }
  EXPECT_LT(boxes.size(), truth.size());  // some merging happened
  size_t voxels = 0;
  for (const auto& b : boxes) voxels += b.voxel_count;
  EXPECT_EQ(voxels, truth.size());
}

TEST(VoxelBoxes, EmptyBadResolutionAndBudget) {
  EXPECT_TRUE(merge_voxels({}, kRes).empty());
  EXPECT_TRUE(merge_voxels({center(0, 0, 0)}, 0.0).empty());
  std::vector<VoxelBox> boxes(5);
  for (size_t i = 0; i < boxes.size(); ++i) boxes[i].voxel_count = (i * 7) % 5 + 1;  // 1 3 5 2 4
  const auto top = largest_boxes(boxes, 2);
  ASSERT_EQ(top.size(), 2u);
  EXPECT_EQ(top[0].voxel_count, 5u);  // input order kept
  EXPECT_EQ(top[1].voxel_count, 4u);
  EXPECT_EQ(largest_boxes(boxes, 10).size(), 5u);
}

}  // namespace
}  // namespace hyfcq::viz
