#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

#include "hyfcq/map/occupancy_map.hpp"
#include "hyfcq/map/pcd_io.hpp"

namespace hyfcq::map {

MapFileInfo load_map_file(const std::string& path, OccupancyMap& map) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  MapFileInfo info;
  if (ext == ".pcd") {
    const PointList points = load_pcd(path);
    map.insert_obstacles(points);
    info.kind = MapFileKind::kPcd;
    info.point_count = points.size();
  } else if (ext == ".bt") {
    map.load_bt(path);
    info.kind = MapFileKind::kOctomapBinary;
  } else {
    throw std::runtime_error(path + ": unknown map file type \"" + ext +
                             "\" (expected .pcd or .bt)");
  }
  info.occupied_leaf_count = map.occupied_leaf_count();
  return info;
}

}  // namespace hyfcq::map
