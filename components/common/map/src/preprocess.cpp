// One of the two translation units that include PCL (the other is pcd_io.cpp).
#include "hyfcq/map/preprocess.hpp"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace hyfcq::map {

void validate(const PreprocessConfig& c) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("PreprocessConfig: " + what);
  };
  if (!std::isfinite(c.min_range_m) || c.min_range_m < 0.0) bad("min_range_m must be ≥ 0");
  if (!std::isfinite(c.max_range_m) || c.max_range_m <= c.min_range_m) {
    bad("max_range_m must be > min_range_m");
  }
  if (!std::isfinite(c.leaf_size_m) || c.leaf_size_m < 0.0) bad("leaf_size_m must be ≥ 0");
}

PreprocessResult preprocess_cloud(const PointList& points_m, const Eigen::Vector3d& sensor_origin_m,
                                  const PreprocessConfig& config) {
  validate(config);
  if (!sensor_origin_m.allFinite()) {
    throw std::invalid_argument("preprocess_cloud: sensor origin is not finite");
  }
  PreprocessResult result;
  result.input_count = points_m.size();
  const Eigen::Vector3f origin = sensor_origin_m.cast<float>();
  const double min_sq = config.min_range_m * config.min_range_m;
  const double max_sq = config.max_range_m * config.max_range_m;

  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points_m.size());
  for (const auto& p : points_m) {
    if (!p.allFinite()) {
      ++result.non_finite_count;
      continue;
    }
    const double range_sq = (p - origin).cast<double>().squaredNorm();
    if (range_sq < min_sq) {
      ++result.too_close_count;
      continue;
    }
    if (range_sq > max_sq) {
      ++result.too_far_count;
      continue;
    }
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  result.in_range_count = cloud->size();

  if (config.leaf_size_m <= 0.0 || cloud->empty()) {
    result.points_m.reserve(cloud->size());
    for (const auto& q : *cloud) result.points_m.emplace_back(q.x, q.y, q.z);
    return result;
  }
  pcl::PointCloud<pcl::PointXYZ> filtered;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const auto leaf = static_cast<float>(config.leaf_size_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setInputCloud(cloud);
  grid.filter(filtered);
  result.points_m.reserve(filtered.size());
  for (const auto& q : filtered) result.points_m.emplace_back(q.x, q.y, q.z);
  return result;
}

}  // namespace hyfcq::map
