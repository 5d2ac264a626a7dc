#pragma once
/// @file PCD file I/O for obstacle point clouds (PCL hidden in the .cpp) and map-file loading.
#include <cstddef>
#include <string>

#include "hyfcq/map/types.hpp"

namespace hyfcq::map {

class OccupancyMap;

/// Reads the x, y, z fields of a PCD file (ASCII, binary or compressed). Non-finite points are
/// dropped.
/// @throws std::runtime_error naming the file and the reason: missing, empty (no bytes or no
/// finite points), unreadable header or data, or no x/y/z fields.
PointList load_pcd(const std::string& path);

/// Writes the points as a binary PCD file.
/// @throws std::invalid_argument if `points_m` is empty; std::runtime_error naming the file if
/// it cannot be written.
void save_pcd(const std::string& path, const PointList& points_m);

/// Kind of map file, chosen by extension.
enum class MapFileKind { kPcd, kOctomapBinary };

/// What `load_map_file` read.
struct MapFileInfo {
  MapFileKind kind{MapFileKind::kPcd};
  std::size_t point_count{0};          ///< points read (PCD only)
  std::size_t occupied_leaf_count{0};  ///< occupied leaves in the map afterwards
};

/// Loads a pre-built map into `map`: `.pcd` points are inserted as obstacles (added to what the
/// map holds), a `.bt` file replaces the map. The extension is matched case-insensitively.
/// @throws std::runtime_error naming the file (unknown extension, or any load error above).
MapFileInfo load_map_file(const std::string& path, OccupancyMap& map);

}  // namespace hyfcq::map
