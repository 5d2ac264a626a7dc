#include "hyfcq/viz/voxel_boxes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>
#include <utility>

namespace hyfcq::viz {

namespace {

using Key = std::array<long long, 3>;  // grid index x, y, z

/// [x0, x1] x [y0, y1] x [z0, z1], inclusive grid indices.
struct GridBox {
  long long x0, x1, y0, y1, z0, z1;
};

/// Merges boxes that agree in `same` extents and touch along the next axis. `items` must be
/// sorted by (outer key, position along the merge axis); `outer` groups items that may merge.
template <typename Outer, typename Extent, typename Pos, typename Extend>
std::vector<GridBox> merge_along(const std::vector<GridBox>& items, Outer outer, Extent extent, Pos pos,
                                 Extend extend) {
  std::vector<GridBox> out;
  std::map<decltype(extent(items[0])), GridBox> open;  // extent -> box still growing
  bool have_group = false;
  decltype(outer(items[0])) group{};
  for (const GridBox& b : items) {
    if (!have_group || outer(b) != group) {
      for (auto& [k, box] : open) out.push_back(box);
      open.clear();
      group = outer(b);
      have_group = true;
    }
    auto it = open.find(extent(b));
    if (it != open.end() && pos(it->second) + 1 == pos(b, true)) {
      extend(it->second, b);
      continue;
    }
    if (it != open.end()) {
      out.push_back(it->second);
      it->second = b;
    } else {
      open.emplace(extent(b), b);
    }
  }
  for (auto& [k, box] : open) out.push_back(box);
  return out;
}

}  // namespace

std::vector<VoxelBox> merge_voxels(const std::vector<Eigen::Vector3d>& centers_m, double resolution_m) {
  if (!(resolution_m > 0) || centers_m.empty()) return {};
  std::vector<Key> keys;
  keys.reserve(centers_m.size());
  for (const auto& c : centers_m) {
    if (!c.allFinite()) continue;
    keys.push_back({std::llround(c.x() / resolution_m - 0.5), std::llround(c.y() / resolution_m - 0.5),
                    std::llround(c.z() / resolution_m - 0.5)});
  }
  // z, y, x order.
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return std::tie(a[2], a[1], a[0]) < std::tie(b[2], b[1], b[0]);
  });
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  if (keys.empty()) return {};

  // 1. Runs along x within each (z, y) row.
  std::vector<GridBox> runs;
  for (const Key& k : keys) {
    GridBox* last = runs.empty() ? nullptr : &runs.back();
    if (last && last->z0 == k[2] && last->y0 == k[1] && last->x1 + 1 == k[0]) {
      last->x1 = k[0];
    } else {
      runs.push_back({k[0], k[0], k[1], k[1], k[2], k[2]});
    }
  }
  // 2. Rectangles: runs with the same [x0, x1] in consecutive rows of one z layer. Runs are
  //    in (z, y, x) order, so within a layer a rectangle's last row is the latest y seen.
  std::vector<GridBox> rects = merge_along(
      runs, [](const GridBox& b) { return b.z0; }, [](const GridBox& b) { return std::make_pair(b.x0, b.x1); },
      [](const GridBox& b, bool first = false) { return first ? b.y0 : b.y1; },
      [](GridBox& into, const GridBox& b) { into.y1 = b.y1; });
  // 3. Boxes: rectangles with the same x-y extent in consecutive layers.
  std::sort(rects.begin(), rects.end(), [](const GridBox& a, const GridBox& b) {
    return std::tie(a.z0, a.y0, a.x0) < std::tie(b.z0, b.y0, b.x0);
  });
  std::vector<GridBox> boxes = merge_along(
      rects, [](const GridBox&) { return 0; },
      [](const GridBox& b) { return std::make_tuple(b.x0, b.x1, b.y0, b.y1); },
      [](const GridBox& b, bool first = false) { return first ? b.z0 : b.z1; },
      [](GridBox& into, const GridBox& b) { into.z1 = b.z1; });
  std::sort(boxes.begin(), boxes.end(), [](const GridBox& a, const GridBox& b) {
    return std::tie(a.z0, a.y0, a.x0) < std::tie(b.z0, b.y0, b.x0);
  });

  std::vector<VoxelBox> out;
  out.reserve(boxes.size());
  for (const GridBox& b : boxes) {
    const Eigen::Vector3d lo(static_cast<double>(b.x0), static_cast<double>(b.y0), static_cast<double>(b.z0));
    const Eigen::Vector3d n(static_cast<double>(b.x1 - b.x0 + 1), static_cast<double>(b.y1 - b.y0 + 1),
                            static_cast<double>(b.z1 - b.z0 + 1));
    VoxelBox v;
    v.size_m = n * resolution_m;
    v.center_m = (lo + 0.5 * n) * resolution_m;
    v.voxel_count = static_cast<std::size_t>((b.x1 - b.x0 + 1) * (b.y1 - b.y0 + 1) * (b.z1 - b.z0 + 1));
    out.push_back(v);
  }
  return out;
}

std::vector<VoxelBox> largest_boxes(const std::vector<VoxelBox>& boxes, std::size_t max_boxes) {
  if (boxes.size() <= max_boxes) return boxes;
  std::vector<std::size_t> order(boxes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return boxes[a].voxel_count > boxes[b].voxel_count; });
  order.resize(max_boxes);
  std::sort(order.begin(), order.end());
  std::vector<VoxelBox> out;
  out.reserve(max_boxes);
  for (std::size_t i : order) out.push_back(boxes[i]);
  return out;
}

}  // namespace hyfcq::viz
