#include "hyfcq/map/occupancy_map.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "octomap_binary.hpp"

namespace hyfcq::map {
namespace {

bool in_open_unit(double p) { return std::isfinite(p) && p > 0.0 && p < 1.0; }

octomap::point3d to_octo(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}
/// `end_m`, or the point max_range_m along the ray towards it when it lies farther.
Eigen::Vector3d truncated_end(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& end_m,
                              double max_range_m) {
  const Eigen::Vector3d ray = end_m - origin_m;
  const double length_m = ray.norm();
  return length_m > max_range_m ? Eigen::Vector3d(origin_m + ray * (max_range_m / length_m))
                                : end_m;
}
Eigen::Vector3d from_octo(const octomap::point3d& p) { return {p.x(), p.y(), p.z()}; }

// Rounds a box outward to voxel boundaries (OctoMap voxels are [k·res, (k+1)·res)).
Aabb voxel_aligned(const Aabb& box, double res_m) {
  if (box.empty()) return box;
  Aabb out;
  for (int a = 0; a < 3; ++a) {
    out.min_m[a] = std::floor(box.min_m[a] / res_m) * res_m;
    out.max_m[a] = (std::floor(box.max_m[a] / res_m) + 1.0) * res_m;
  }
  return out;
}

/// Set of octree keys that remembers the insertion order: open addressing on the packed key, with
/// clear() costing O(size) so that one set serves every scan.
class OrderedKeySet {
 public:
  OrderedKeySet() : slots_(std::size_t{1} << slot_bits_, kEmptySlot) {}

  /// Adds `key`; false if it was already there.
  bool insert(const octomap::OcTreeKey& key) {
    const uint64_t packed = pack(key);
    std::size_t s = find(packed);
    if (slots_[s] == packed) return false;
    if (2 * (keys_.size() + 1) > slots_.size()) {
      grow();
      s = find(packed);
    }
    slots_[s] = packed;
    used_slots_.push_back(s);
    keys_.push_back(key);
    return true;
  }
  bool contains(const octomap::OcTreeKey& key) const {
    const uint64_t packed = pack(key);
    return slots_[find(packed)] == packed;
  }
  /// The keys in insertion order.
  const std::vector<octomap::OcTreeKey>& keys() const { return keys_; }
  void clear() {
    for (const std::size_t s : used_slots_) slots_[s] = kEmptySlot;
    used_slots_.clear();
    keys_.clear();
  }

 private:
  static constexpr uint64_t kEmptySlot = ~uint64_t{0};  // packed keys use 48 bits
  static uint64_t pack(const octomap::OcTreeKey& key) {
    return static_cast<uint64_t>(key[0]) | static_cast<uint64_t>(key[1]) << 16 |
           static_cast<uint64_t>(key[2]) << 32;
  }
  /// The slot holding `packed`, or the empty slot where it would go (linear probing).
  std::size_t find(uint64_t packed) const {
    const std::size_t mask = slots_.size() - 1;
    std::size_t s = static_cast<std::size_t>((packed * 0x9E3779B97F4A7C15ULL) >> (64 - slot_bits_));
    while (slots_[s] != kEmptySlot && slots_[s] != packed) s = (s + 1) & mask;
    return s;
  }
  void grow() {
    ++slot_bits_;
    slots_.assign(std::size_t{1} << slot_bits_, kEmptySlot);
    used_slots_.clear();
    for (const octomap::OcTreeKey& key : keys_) {
      const std::size_t s = find(pack(key));
      slots_[s] = pack(key);
      used_slots_.push_back(s);
    }
  }

  int slot_bits_{12};
  std::vector<uint64_t> slots_;
  std::vector<std::size_t> used_slots_;
  std::vector<octomap::OcTreeKey> keys_;
};

}  // namespace

/// Reused by insert_cloud: octomap's KeyRay allocates and fills 100 000 keys when constructed.
struct OccupancyMap::InsertBuffers {
  OrderedKeySet endpoints;
  OrderedKeySet free_cells;
  OrderedKeySet occupied_cells;
  octomap::KeyRay ray;
};

OccupancyMap::InsertBuffers& OccupancyMap::reused_buffers() {
  if (!insert_buffers_) insert_buffers_ = std::make_unique<InsertBuffers>();
  return *insert_buffers_;
}

void validate(const OccupancyMapConfig& c) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("OccupancyMapConfig: " + what);
  };
  if (!std::isfinite(c.resolution_m) || c.resolution_m <= 0.0) bad("resolution_m must be > 0");
  if (!in_open_unit(c.prob_hit) || c.prob_hit <= 0.5) bad("prob_hit must be in (0.5, 1)");
  if (!in_open_unit(c.prob_miss) || c.prob_miss >= 0.5) bad("prob_miss must be in (0, 0.5)");
  if (!in_open_unit(c.occupancy_threshold)) bad("occupancy_threshold must be in (0, 1)");
  if (!in_open_unit(c.clamp_min) || c.clamp_min >= c.occupancy_threshold) {
    bad("clamp_min must be in (0, occupancy_threshold)");
  }
  if (!in_open_unit(c.clamp_max) || c.clamp_max <= c.occupancy_threshold) {
    bad("clamp_max must be in (occupancy_threshold, 1)");
  }
  if (!std::isfinite(c.max_range_m) || c.max_range_m <= 0.0) bad("max_range_m must be > 0");
  if (!std::isfinite(c.free_space_margin_m) || c.free_space_margin_m < 0.0) {
    bad("free_space_margin_m must be >= 0");
  }
}

OccupancyMap::OccupancyMap(const OccupancyMapConfig& config) : config_(config) {
  validate(config_);
  tree_ = std::make_unique<octomap::OcTree>(config_.resolution_m);
  apply_probabilities();
}

OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&& other) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&& other) noexcept = default;

void OccupancyMap::apply_probabilities() {
  tree_->setProbHit(config_.prob_hit);
  tree_->setProbMiss(config_.prob_miss);
  tree_->setClampingThresMin(config_.clamp_min);
  tree_->setClampingThresMax(config_.clamp_max);
  tree_->setOccupancyThres(config_.occupancy_threshold);
}

void OccupancyMap::bump(const Aabb& touched_m) {
  ++version_;
  last_update_box_ = voxel_aligned(touched_m, config_.resolution_m);
}

void OccupancyMap::insert_cloud(const PointList& points_m, const Eigen::Vector3d& sensor_origin_m) {
  if (!sensor_origin_m.allFinite()) {
    throw std::invalid_argument("OccupancyMap::insert_cloud: sensor origin is not finite");
  }
  InsertBuffers& buffers = reused_buffers();
  buffers.endpoints.clear();
  buffers.free_cells.clear();
  buffers.occupied_cells.clear();
  // The updates of octomap's insertPointCloud(discretize = true): the points are reduced to the
  // centers of their voxels (first occurrence of each); a center within max_range_m is a hit and
  // its ray's voxels are misses; a farther one gives the misses of its ray cut at max_range_m;
  // a voxel that is both is a hit. Each voxel gets one update, non-lazy (inner nodes and pruning
  // current), so the order of the updates does not change the tree.
  Aabb touched;
  touched.extend(sensor_origin_m);
  bool any_finite = false;
  for (const auto& p : points_m) {
    if (!p.allFinite()) continue;
    any_finite = true;
    touched.extend(truncated_end(sensor_origin_m, p.cast<double>(), config_.max_range_m));
    octomap::OcTreeKey key;
    if (tree_->coordToKeyChecked(octomap::point3d(p.x(), p.y(), p.z()), key)) {
      buffers.endpoints.insert(key);
    }
  }
  if (!any_finite) return;
  const octomap::point3d origin = to_octo(sensor_origin_m);
  const double max_range_m = config_.max_range_m;
  for (const octomap::OcTreeKey& endpoint : buffers.endpoints.keys()) {
    const octomap::point3d p = tree_->keyToCoord(endpoint);
    octomap::point3d ray_end = p;
    const double length_m = (p - origin).norm();
    const bool hit = length_m <= max_range_m;
    if (!hit) ray_end = origin + (p - origin).normalized() * static_cast<float>(max_range_m);
    const double margin_m = config_.free_space_margin_m;
    bool clears = true;
    if (hit && margin_m > 0.0) {
      clears = length_m > margin_m;  // otherwise all of the ray is near the hit
      ray_end = origin + (p - origin) * static_cast<float>((length_m - margin_m) / length_m);
    }
    if (clears && tree_->computeRayKeys(origin, ray_end, buffers.ray)) {
      for (const octomap::OcTreeKey& k : buffers.ray) buffers.free_cells.insert(k);
    }
    octomap::OcTreeKey key;
    if (hit && tree_->coordToKeyChecked(p, key)) buffers.occupied_cells.insert(key);
  }
  for (const octomap::OcTreeKey& k : buffers.free_cells.keys()) {
    if (!buffers.occupied_cells.contains(k)) tree_->updateNode(k, false, /*lazy_eval=*/false);
  }
  for (const octomap::OcTreeKey& k : buffers.occupied_cells.keys()) {
    tree_->updateNode(k, true, /*lazy_eval=*/false);
  }
  bump(touched);
}

void OccupancyMap::clear_rays(const PointList& ray_ends_m, const Eigen::Vector3d& sensor_origin_m) {
  if (!sensor_origin_m.allFinite()) {
    throw std::invalid_argument("OccupancyMap::clear_rays: sensor origin is not finite");
  }
  const octomap::point3d origin = to_octo(sensor_origin_m);
  InsertBuffers& buffers = reused_buffers();
  OrderedKeySet& crossed = buffers.free_cells;
  crossed.clear();
  Aabb touched;
  for (const auto& p : ray_ends_m) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d end =
        truncated_end(sensor_origin_m, p.cast<double>(), config_.max_range_m);
    if (!tree_->computeRayKeys(origin, to_octo(end), buffers.ray)) continue;  // leaves the tree
    for (const octomap::OcTreeKey& k : buffers.ray) crossed.insert(k);
    touched.extend(end);
  }
  if (crossed.keys().empty()) return;
  for (const octomap::OcTreeKey& key : crossed.keys()) {
    tree_->updateNode(key, false, /*lazy_eval=*/true);
  }
  tree_->updateInnerOccupancy();
  touched.extend(sensor_origin_m);
  bump(touched);
}

size_t OccupancyMap::extend_obstacles_upward(double height_m) {
  if (!(height_m > 0.0)) return 0;
  const double step_m = resolution_m();
  PointList added;
  for (const Eigen::Vector3f& c : occupied_voxel_centers()) {
    for (double dz = step_m; dz <= height_m + 1e-9; dz += step_m) {
      const Eigen::Vector3d above(c.x(), c.y(), c.z() + dz);
      const Occupancy o = query(above);
      if (o == Occupancy::kOccupied) continue;
      // Below even odds a ray has passed: the obstacle ends here. Unknown, or hit but not yet
      // above the threshold: taken as part of the obstacle.
      if (o == Occupancy::kFree && probability(above) < 0.5) break;
      added.push_back(above.cast<float>());
    }
  }
  insert_obstacles(added);
  return added.size();
}

void OccupancyMap::insert_obstacles(const PointList& points_m) {
  const float hit_log_odds = tree_->getClampingThresMaxLog();
  Aabb touched;
  for (const auto& p : points_m) {
    if (!p.allFinite()) continue;
    octomap::OcTreeKey key;
    if (!tree_->coordToKeyChecked(octomap::point3d(p.x(), p.y(), p.z()), key)) continue;
    tree_->setNodeValue(key, hit_log_odds, /*lazy_eval=*/true);
    touched.extend(p.cast<double>());
  }
  if (touched.empty()) return;
  tree_->updateInnerOccupancy();
  tree_->prune();
  bump(touched);
}

void OccupancyMap::load_bt(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw std::runtime_error(path + ": cannot load OctoMap file: file does not exist");
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error(path + ": cannot load OctoMap file: not a regular file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot load OctoMap file: cannot open for reading");
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  if (bytes.empty()) throw std::runtime_error(path + ": cannot load OctoMap file: file is empty");
  replace_from_bytes(bytes, path);
}

void OccupancyMap::save_bt(const std::string& path) const {
  const std::vector<uint8_t> bytes = serialize();
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot write OctoMap file: cannot open for writing");
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write OctoMap file (close failed)");
}

std::vector<uint8_t> OccupancyMap::serialize() const {
  return detail::write_octomap_binary(*tree_);
}

void OccupancyMap::deserialize(const std::vector<uint8_t>& bytes, const std::string& origin) {
  replace_from_bytes(bytes, origin);
}

void OccupancyMap::replace_from_bytes(const std::vector<uint8_t>& bytes, const std::string& origin) {
  const detail::BinaryHeader header = detail::validate_octomap_binary(bytes, origin);
  auto tree = std::make_unique<octomap::OcTree>(header.resolution_m);
  std::swap(tree, tree_);  // apply_probabilities works on tree_
  OccupancyMapConfig new_config = config_;
  new_config.resolution_m = header.resolution_m;
  std::swap(new_config, config_);
  apply_probabilities();
  // The header is already parsed; read the node data directly (readBinary would parse the
  // header again and print debug output).
  if (header.node_count > 0) {
    std::istringstream in(std::string(bytes.begin() + static_cast<std::ptrdiff_t>(header.data_offset),
                                      bytes.end()),
                          std::ios::binary);
    tree_->readBinaryData(in);
    if (!in || tree_->size() != header.node_count) {
      std::swap(tree, tree_);
      std::swap(new_config, config_);
      throw std::runtime_error(origin + ": OctoMap rejected the node data");
    }
  }
  // `tree` now holds the old map.
  Aabb touched;
  if (tree->size() > 0) {
    double x0, y0, z0, x1, y1, z1;
    tree->getMetricMin(x0, y0, z0);
    tree->getMetricMax(x1, y1, z1);
    touched.extend(Eigen::Vector3d(x0, y0, z0));
    touched.extend(Eigen::Vector3d(x1, y1, z1));
  }
  touched.extend(known_bounds());
  bump(touched);
}

void OccupancyMap::clear() {
  const Aabb old = known_bounds();
  tree_->clear();
  bump(old);
}

Occupancy OccupancyMap::query(const Eigen::Vector3d& p_m) const {
  if (!p_m.allFinite()) return Occupancy::kUnknown;
  const octomap::OcTreeNode* node = tree_->search(to_octo(p_m));
  if (node == nullptr) return Occupancy::kUnknown;
  return tree_->isNodeOccupied(node) ? Occupancy::kOccupied : Occupancy::kFree;
}

double OccupancyMap::probability(const Eigen::Vector3d& p_m) const {
  if (!p_m.allFinite()) return std::nan("");
  const octomap::OcTreeNode* node = tree_->search(to_octo(p_m));
  return node == nullptr ? std::nan("") : node->getOccupancy();
}

void OccupancyMap::for_each_occupied_leaf(
    const Aabb& box_m, const std::function<void(const Eigen::Vector3d&, double)>& fn) const {
  if (box_m.empty() || tree_->size() == 0) return;
  for (auto it = tree_->begin_leafs_bbx(to_octo(box_m.min_m), to_octo(box_m.max_m)),
            end = tree_->end_leafs_bbx();
       it != end; ++it) {
    if (tree_->isNodeOccupied(*it)) fn(from_octo(it.getCoordinate()), it.getSize());
  }
}

void OccupancyMap::for_each_occupied_leaf(
    const std::function<void(const Eigen::Vector3d&, double)>& fn) const {
  if (tree_->size() == 0) return;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (tree_->isNodeOccupied(*it)) fn(from_octo(it.getCoordinate()), it.getSize());
  }
}

PointList OccupancyMap::occupied_voxel_centers() const {
  PointList out;
  const double res = config_.resolution_m;
  for_each_occupied_leaf([&](const Eigen::Vector3d& c, double edge) {
    const int n = std::max(1, static_cast<int>(std::lround(edge / res)));
    const Eigen::Vector3d lo = c.array() - 0.5 * edge;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) {
          out.emplace_back((lo + res * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5)).cast<float>());
        }
      }
    }
  });
  return out;
}

std::size_t OccupancyMap::occupied_leaf_count() const {
  std::size_t n = 0;
  for_each_occupied_leaf([&](const Eigen::Vector3d&, double) { ++n; });
  return n;
}

Aabb OccupancyMap::known_bounds() const {
  Aabb box;
  if (tree_->size() == 0) return box;
  double x0, y0, z0, x1, y1, z1;
  tree_->getMetricMin(x0, y0, z0);
  tree_->getMetricMax(x1, y1, z1);
  box.extend(Eigen::Vector3d(x0, y0, z0));
  box.extend(Eigen::Vector3d(x1, y1, z1));
  return box;
}

}  // namespace hyfcq::map
