#pragma once
/// @file Occupied voxels -> a few axis-aligned boxes for display (pure, no DDS headers).
///
/// A Foxglove SceneUpdate with one cube per voxel is large and slow to build; the boxes here
/// cover exactly the same voxels with far fewer primitives (a solid block of voxels becomes
/// one box). Greedy merge on the voxel grid: consecutive voxels along x form runs, runs with
/// the same x extent in consecutive y rows form rectangles, rectangles with the same x-y
/// extent in consecutive z layers form boxes. The boxes are disjoint and their union is the
/// input voxel set (not minimal in general, exact always).
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace hyfcq::viz {

/// An axis-aligned box in the map frame.
struct VoxelBox {
  Eigen::Vector3d center_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d size_m{Eigen::Vector3d::Zero()};
  std::size_t voxel_count{0};  ///< voxels the box covers
};

/// Merges voxel centres on a grid of edge `resolution_m` (centres at (i + 0.5) * resolution_m,
/// as OctoMap's leaves; duplicates and non-finite points are ignored) into boxes, in
/// z, y, x order of their lowest corner. An empty input or resolution_m <= 0 gives no boxes.
std::vector<VoxelBox> merge_voxels(const std::vector<Eigen::Vector3d>& centers_m, double resolution_m);

/// The `max_boxes` boxes covering the most voxels (all of them if there are not more), in
/// the input order; for a display budget.
std::vector<VoxelBox> largest_boxes(const std::vector<VoxelBox>& boxes, std::size_t max_boxes);

}  // namespace hyfcq::viz
