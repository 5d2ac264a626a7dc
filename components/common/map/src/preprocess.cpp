// Range filter and voxel-grid down-sampling in one pass over the cloud. The voxel grid is a hash
// grid of leaf sums: each point costs one key computation and, unless it falls in one of the two
// leaves seen last, one hash probe.
#include "hyfcq/map/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace hyfcq::map {
namespace {

/// Integer leaf coordinates of a point.
struct LeafKey {
  int32_t x;
  int32_t y;
  int32_t z;
  bool operator==(const LeafKey& other) const {
    return x == other.x && y == other.y && z == other.z;
  }
};

/// ⌊coordinate · inverse_leaf⌋, the product taken in float like PCL's VoxelGrid (so a point on a
/// leaf border lands in the same leaf as there); clamped so that absurd coordinates stay an int32.
int32_t leaf_index(float coordinate_m, float inverse_leaf_per_m) {
  constexpr float kIndexLimit = 1 << 30;
  const float u = std::clamp(coordinate_m * inverse_leaf_per_m, -kIndexLimit, kIndexLimit);
  // Truncation, minus one below zero unless already integral: ⌊u⌋ without a libm call (floats
  // beyond 2^24 are integral, so the comparison is exact over the whole range).
  const auto truncated = static_cast<int32_t>(u);
  return truncated - (u < static_cast<float>(truncated) ? 1 : 0);
}

/// Sums the points of each voxel-grid leaf and gives their centroids.
class LeafAccumulator {
 public:
  explicit LeafAccumulator(double leaf_size_m)
      : inverse_leaf_per_m_(1.0f / static_cast<float>(leaf_size_m)) {
    slots_.assign(std::size_t{1} << slot_bits_, kEmptySlot);
  }

  /// The leaf of a finite point.
  LeafKey key_of(const Eigen::Vector3f& p_m) const {
    return {leaf_index(p_m.x(), inverse_leaf_per_m_), leaf_index(p_m.y(), inverse_leaf_per_m_),
            leaf_index(p_m.z(), inverse_leaf_per_m_)};
  }

  /// Adds `count` points of leaf `key` whose coordinates sum to `sum_m`.
  void add(LeafKey key, Eigen::Vector3d sum_m, uint32_t count) {
    Leaf& leaf = leaves_[find_or_add(key)];
    leaf.sum_m += sum_m;
    leaf.count += count;
  }

  /// One point per leaf, the centroid of its points, ordered by leaf (z, then y, then x; the
  /// order of PCL's VoxelGrid output).
  PointList centroids() {
    std::sort(leaves_.begin(), leaves_.end(), [](const Leaf& a, const Leaf& b) {
      return std::tie(a.key.z, a.key.y, a.key.x) < std::tie(b.key.z, b.key.y, b.key.x);
    });
    PointList out;
    out.reserve(leaves_.size());
    for (const Leaf& leaf : leaves_) out.push_back((leaf.sum_m / leaf.count).cast<float>());
    return out;
  }

 private:
  struct Leaf {
    LeafKey key;
    uint32_t count{0};
    Eigen::Vector3d sum_m{Eigen::Vector3d::Zero()};
  };
  static constexpr uint32_t kEmptySlot = UINT32_MAX;

  std::size_t slot_of(const LeafKey& key) const {
    const uint64_t h = static_cast<uint64_t>(static_cast<uint32_t>(key.x)) * 0x9E3779B97F4A7C15ULL ^
                       static_cast<uint64_t>(static_cast<uint32_t>(key.y)) * 0xC2B2AE3D27D4EB4FULL ^
                       static_cast<uint64_t>(static_cast<uint32_t>(key.z)) * 0x165667B19E3779F9ULL;
    return static_cast<std::size_t>(h >> (64 - slot_bits_));
  }

  /// Index of the leaf with `key` in leaves_, added if new (linear probing; the table is kept
  /// at most half full).
  uint32_t find_or_add(const LeafKey& key) {
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t s = slot_of(key);; s = (s + 1) & mask) {
      const uint32_t index = slots_[s];
      if (index == kEmptySlot) break;
      if (leaves_[index].key == key) return index;
    }
    const auto index = static_cast<uint32_t>(leaves_.size());
    leaves_.push_back(Leaf{key});
    if (2 * leaves_.size() > slots_.size()) {
      ++slot_bits_;
      slots_.assign(std::size_t{1} << slot_bits_, kEmptySlot);
      for (uint32_t i = 0; i < leaves_.size(); ++i) place(i);
    } else {
      place(index);
    }
    return index;
  }

  void place(uint32_t index) {
    const std::size_t mask = slots_.size() - 1;
    std::size_t s = slot_of(leaves_[index].key);
    while (slots_[s] != kEmptySlot) s = (s + 1) & mask;
    slots_[s] = index;
  }

  float inverse_leaf_per_m_;
  int slot_bits_{12};
  std::vector<uint32_t> slots_;
  std::vector<Leaf> leaves_;
};

}  // namespace

void validate(const PreprocessConfig& c) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("PreprocessConfig: " + what);
  };
  if (!std::isfinite(c.min_range_m) || c.min_range_m < 0.0) bad("min_range_m must be ≥ 0");
  if (!std::isfinite(c.max_range_m) || c.max_range_m <= c.min_range_m) {
    bad("max_range_m must be > min_range_m");
  }
  if (!std::isfinite(c.leaf_size_m) || c.leaf_size_m < 0.0) bad("leaf_size_m must be ≥ 0");
  if (std::isnan(c.floor_height_m)) bad("floor_height_m must be a number (-inf = no floor)");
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
  const bool down_sample = config.leaf_size_m > 0.0;
  LeafAccumulator leaves(down_sample ? config.leaf_size_m : 1.0);
  if (!down_sample) result.points_m.reserve(points_m.size());

  // Points of the two most recently seen leaves are summed here, in registers, and go to the hash
  // grid only when a third leaf evicts one of them: along a depth image's rows consecutive points
  // mostly share a leaf or alternate between two (a surface on a leaf border).
  constexpr int32_t kNoLeaf = INT32_MIN;  // leaf_index never returns it
  LeafKey key_a{kNoLeaf, 0, 0};
  LeafKey key_b{kNoLeaf, 0, 0};
  Eigen::Vector3d sum_a_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_b_m = Eigen::Vector3d::Zero();
  uint32_t count_a = 0;
  uint32_t count_b = 0;
  bool a_is_newer = true;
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
    ++result.in_range_count;
    if (!down_sample) {
      result.points_m.push_back(p);
      continue;
    }
    const LeafKey key = leaves.key_of(p);
    const Eigen::Vector3d q_m = p.cast<double>();
    const bool in_a = key == key_a;
    const bool in_b = key == key_b;
    if (in_a || in_b) {  // without a branch on which one: the two alternate unpredictably
      sum_a_m += (in_a ? 1.0 : 0.0) * q_m;
      sum_b_m += (in_b ? 1.0 : 0.0) * q_m;
      count_a += in_a ? 1 : 0;
      count_b += in_b ? 1 : 0;
      a_is_newer = in_a;
    } else if (a_is_newer) {  // evict b
      if (count_b > 0) leaves.add(key_b, sum_b_m, count_b);
      key_b = key;
      sum_b_m = q_m;
      count_b = 1;
      a_is_newer = false;
    } else {
      if (count_a > 0) leaves.add(key_a, sum_a_m, count_a);
      key_a = key;
      sum_a_m = q_m;
      count_a = 1;
      a_is_newer = true;
    }
  }
  if (count_a > 0) leaves.add(key_a, sum_a_m, count_a);
  if (count_b > 0) leaves.add(key_b, sum_b_m, count_b);
  if (down_sample) result.points_m = leaves.centroids();
  if (config.floor_height_m > -std::numeric_limits<double>::infinity()) {
    PointList above_m;
    above_m.reserve(result.points_m.size());
    for (const Eigen::Vector3f& q : result.points_m) {
      (q.z() <= config.floor_height_m ? result.floor_points_m : above_m).push_back(q);
    }
    result.points_m = std::move(above_m);
  }
  return result;
}

}  // namespace hyfcq::map
