#include "hyfcq/map/esdf_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "hyfcq/map/occupancy_map.hpp"

namespace hyfcq::map {
namespace {

constexpr double kGroundEpsilonM = 1e-9;   // absorbs rounding of voxel-center heights
constexpr double kDimsEpsilon = 1e-9;      // size/res that is an integer up to rounding
constexpr std::size_t kMaxVoxels = 400'000'000;
constexpr std::int64_t kMaxLut = 1 << 20;  // largest squared-distance → metres lookup table
// Squared radius in voxel units; the slack keeps "exactly at the radius" inflated despite
// rounding (squared center distances are integers).
constexpr double kRadiusSlack = 1e-6;

__extension__ typedef __int128 Int128;

/// Half-open integer box [lo, hi).
struct Box {
  VoxelIndex lo;
  VoxelIndex hi;
  bool empty() const { return (lo.array() >= hi.array()).any(); }
  VoxelIndex size() const { return hi - lo; }
};

/// ⌊a / b⌋ for b > 0.
template <typename W>
W floor_div(W a, W b) {
  W q = a / b;
  if (a % b != 0 && a < 0) --q;
  return q;
}

/// Exact squared Euclidean distance transform of a binary voxel box (sites: obstacle voxels or
/// free voxels), Felzenszwalb & Huttenlocher 1-D passes along x, y and z on integer squared
/// distances. Squared distances ≥ `cap` are stored as "infinite": every later pass only adds, so
/// such a voxel ends ≥ cap whatever its exact value, and callers map all values ≥ cap to the
/// truncated distance. Values below cap are exact.
///
/// `T` stores squared distances; `W` is wide enough for the envelope's cross products.
template <typename T, typename W>
class SquaredEdt {
 public:
  static constexpr T kInfSq = std::numeric_limits<T>::max();

  SquaredEdt(T cap, int max_len) : cap_(cap), reach_(max_len + 1), v_(max_len), fv_(max_len) {
    // reach: the smallest r with r² ≥ cap (samples that far from every site stay infinite).
    const auto c = static_cast<std::int64_t>(cap);
    auto r = static_cast<std::int64_t>(std::sqrt(static_cast<double>(c)));
    while (r * r < c) ++r;
    while (r > 1 && (r - 1) * (r - 1) >= c) --r;
    if (r < reach_) reach_ = static_cast<int>(std::max<std::int64_t>(r, 1));
  }

  /// Pass along x: row of `n` occupancy bytes → squared distance to the nearest site in the row.
  void row(const uint8_t* occ, T* out, int n, bool site_is_obstacle) {
    if (std::memchr(occ, 1, static_cast<std::size_t>(n)) == nullptr) {  // all free
      std::fill(out, out + n, site_is_obstacle ? kInfSq : T{0});
      return;
    }
    const uint8_t site = site_is_obstacle ? 1 : 0;
    constexpr int kNone = -1;
    int* prev = v_.data();  // last site at or before x
    int last = kNone;
    for (int x = 0; x < n; ++x) {
      if (occ[x] == site) last = x;
      prev[x] = last;
    }
    int next = kNone;
    for (int x = n - 1; x >= 0; --x) {
      if (occ[x] == site) next = x;
      std::int64_t best = -1;
      if (prev[x] != kNone) best = x - prev[x];
      if (next != kNone && (best < 0 || next - x < best)) best = next - x;
      out[x] = best < 0 || best * best >= static_cast<std::int64_t>(cap_)
                   ? kInfSq
                   : static_cast<T>(best * best);
    }
  }

  /// Passes along y or z: `count` lines starting at base[j] (j < count, contiguous), each of
  /// `n` samples `stride` apart. Lines without sites or all zero are left as they are.
  void lines(T* base, std::size_t stride, int n, int count) {
    constexpr int kChunk = static_cast<int>(64 / sizeof(T));  // one cache line per strided step
    in_.resize(static_cast<std::size_t>(kChunk) * n);
    out_.resize(static_cast<std::size_t>(kChunk) * n);
    int changed[kChunk];
    for (int j0 = 0; j0 < count; j0 += kChunk) {
      const int m = std::min(kChunk, count - j0);
      T* p = base + j0;
      for (int i = 0; i < n; ++i) {
        const T* src = p + stride * static_cast<std::size_t>(i);
        for (int j = 0; j < m; ++j) in_[static_cast<std::size_t>(j) * n + i] = src[j];
      }
      // Only [first, last] of a line can change: left of the first nonzero sample the line is
      // zero (those sites are all represented by the zero just before it), and samples `reach`
      // or more from every site stay infinite. The envelope runs on that sub-line.
      int n_changed = 0;
      int first[kChunk];
      int last[kChunk];
      for (int j = 0; j < m; ++j) {
        const T* f = &in_[static_cast<std::size_t>(j) * n];
        int site_lo = 0;
        while (site_lo < n && f[site_lo] >= cap_) ++site_lo;
        if (site_lo == n) continue;  // no site: stays all infinite
        int nonzero_lo = 0;
        while (nonzero_lo < n && f[nonzero_lo] == 0) ++nonzero_lo;
        if (nonzero_lo == n) continue;  // all zero: stays all zero
        int site_hi = n - 1;
        while (f[site_hi] >= cap_) --site_hi;
        int nonzero_hi = n - 1;
        while (f[nonzero_hi] == 0) --nonzero_hi;
        const int lo = std::max({nonzero_lo - 1, site_lo - (reach_ - 1), 0});
        const int hi = std::min({nonzero_hi + 1, site_hi + (reach_ - 1), n - 1});
        if (lo > hi) continue;
        envelope(f + lo, &out_[static_cast<std::size_t>(j) * n + lo], hi - lo + 1);
        first[n_changed] = lo;
        last[n_changed] = hi;
        changed[n_changed++] = j;
      }
      for (int c = 0; c < n_changed; ++c) {
        const T* src = &out_[static_cast<std::size_t>(changed[c]) * n];
        T* dst = p + changed[c];
        for (int i = first[c]; i <= last[c]; ++i) {
          dst[stride * static_cast<std::size_t>(i)] = src[i];
        }
      }
    }
  }

 private:
  /// d[q] = min_p (q − p)² + f[p] over sites (f[p] < cap), lower envelope of parabolas with
  /// exact integer breakpoint comparisons. @pre the line has a site.
  void envelope(const T* f, T* d, int n) {
    int* v = v_.data();
    W* fv = fv_.data();  // f[v[k]] + v[k]²
    int k = -1;
    for (int q = 0; q < n; ++q) {
      if (f[q] >= cap_) continue;
      const W fq = static_cast<W>(f[q]) + static_cast<W>(q) * q;
      // Pop v[k] while the new parabola's breakpoint with it lies left of (or at) v[k]'s
      // breakpoint with v[k−1]: (fq − fa)/(2(q − a)) ≤ (fa − fb)/(2(a − b)).
      while (k > 0) {
        const int a = v[k];
        const int b = v[k - 1];
        if ((fq - fv[k]) * static_cast<W>(a - b) <= (fv[k] - fv[k - 1]) * static_cast<W>(q - a)) {
          --k;
        } else {
          break;
        }
      }
      ++k;
      v[k] = q;
      fv[k] = fq;
    }
    // v[j] serves the samples up to its breakpoint with v[j + 1]: q ≤ ⌊(fv[j+1] − fv[j]) /
    // (2(v[j+1] − v[j]))⌋. Breakpoints of the kept parabolas increase strictly.
    const W cap = static_cast<W>(cap_);
    int q = 0;
    for (int j = 0; j <= k && q < n; ++j) {
      int last = n - 1;
      if (j < k) {
        const W bound = floor_div(fv[j + 1] - fv[j], static_cast<W>(2) * (v[j + 1] - v[j]));
        if (bound < static_cast<W>(last)) {
          last = bound < static_cast<W>(q) ? q - 1 : static_cast<int>(bound);
        }
      }
      const W p = v[j];
      const W fp = fv[j] - p * p;
      for (; q <= last; ++q) {
        const W dq = q - p;
        const W val = dq * dq + fp;
        d[q] = val >= cap ? kInfSq : static_cast<T>(val);
      }
    }
  }

  T cap_;
  int reach_;
  std::vector<int> v_;
  std::vector<W> fv_;
  std::vector<T> in_;
  std::vector<T> out_;
};

/// Runs the 3-D transform of `box` (within the grid `dims`) in `grid` (box-local, x fastest)
/// and calls row_done(y, z, row) for every finished x row of `out` (a sub-box of `box` whose
/// values are wanted; grid coordinates; `row` starts at box.lo.x() and holds final values over
/// out's x range). Only the x pass covers all of `box`: the y pass runs on out's x columns and
/// the z pass on out's x-y columns, since a value depends only on the earlier passes' values in
/// its own column. Passes x and y run slice by slice and z plane by plane, so each slice or
/// plane is still in cache for the next pass and for `row_done`.
template <typename T, typename W, typename RowDone>
void squared_edt(const std::vector<uint8_t>& obstacle, const VoxelIndex& dims, const Box& box,
                 const Box& out, bool site_is_obstacle, T cap, T* grid, RowDone&& row_done) {
  if (out.empty()) return;
  const VoxelIndex s = box.size();
  const VoxelIndex out_lo = out.lo - box.lo;  // box-local
  const int out_nx = out.hi.x() - out.lo.x();
  SquaredEdt<T, W> edt(cap, s.maxCoeff());
  const std::size_t sy = static_cast<std::size_t>(s.x());
  const std::size_t sz = sy * static_cast<std::size_t>(s.y());
  const std::size_t gy = static_cast<std::size_t>(dims.x());
  const std::size_t gz = gy * static_cast<std::size_t>(dims.y());
  for (int z = 0; z < s.z(); ++z) {
    T* slice = grid + sz * z;
    for (int y = 0; y < s.y(); ++y) {
      const std::size_t g = static_cast<std::size_t>(box.lo.x()) +
                            gy * static_cast<std::size_t>(box.lo.y() + y) +
                            gz * static_cast<std::size_t>(box.lo.z() + z);
      edt.row(obstacle.data() + g, slice + sy * y, s.x(), site_is_obstacle);
    }
    edt.lines(slice + out_lo.x(), sy, s.y(), out_nx);
  }
  for (int y = out_lo.y(); y < out.hi.y() - box.lo.y(); ++y) {
    edt.lines(grid + sy * y + out_lo.x(), sz, s.z(), out_nx);
    for (int z = out_lo.z(); z < out.hi.z() - box.lo.z(); ++z) {
      row_done(box.lo.y() + y, box.lo.z() + z, static_cast<const T*>(grid + sz * z + sy * y));
    }
  }
}

/// The cap for a transform whose values are below `limit` (the largest squared distance in the
/// box, plus one): the smallest v in [lower, limit) with to_metres(v) ≥ max_d, else `limit`.
/// `to_metres` is monotone (sqrt, subtraction and multiplication round monotonically).
template <typename F>
std::int64_t truncation_cap(double max_d, std::int64_t lower, std::int64_t limit, F to_metres) {
  std::int64_t lo = std::max<std::int64_t>(lower, 0);
  std::int64_t hi = limit;
  if (lo >= hi) return limit;
  while (lo < hi) {
    const std::int64_t mid = lo + (hi - lo) / 2;
    if (to_metres(mid) >= max_d) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  return lo;
}

/// lut[v] below the table's end, `truncated` from the cap on, else exact(v).
template <typename Exact>
float lookup(const std::vector<float>& lut, std::int64_t cap, std::int64_t v, float truncated,
             Exact exact) {
  if (v >= cap) return truncated;
  if (v < static_cast<std::int64_t>(lut.size())) return lut[static_cast<std::size_t>(v)];
  return exact(v);
}

}  // namespace

void validate(const EsdfConfig& c) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("EsdfConfig: " + what); };
  if (!c.origin_m.allFinite()) bad("origin_m must be finite");
  if (!std::isfinite(c.resolution_m) || c.resolution_m <= 0.0) bad("resolution_m must be > 0");
  if (!c.size_m.allFinite() || (c.size_m.array() < 2.0 * c.resolution_m).any()) {
    bad("size_m must span at least 2 voxels on every axis");
  }
  const Eigen::Array3d cells = (c.size_m / c.resolution_m).array().ceil();
  if (cells.prod() > static_cast<double>(kMaxVoxels)) {
    bad("region has more than " + std::to_string(kMaxVoxels) + " voxels");
  }
  if (!std::isfinite(c.max_distance_m) || c.max_distance_m <= 0.0) bad("max_distance_m must be > 0");
  if (!std::isfinite(c.robot_radius_m) || c.robot_radius_m < 0.0 ||
      c.robot_radius_m > c.max_distance_m) {
    bad("robot_radius_m must be in [0, max_distance_m]");
  }
  if (!std::isfinite(c.ground_height_m) || !std::isfinite(c.ground_tolerance_m)) {
    bad("ground_height_m and ground_tolerance_m must be finite");
  }
}

EsdfMap::EsdfMap(const EsdfConfig& config) : config_(config) {
  validate(config_);
  for (int a = 0; a < 3; ++a) {
    dims_[a] = static_cast<int>(std::ceil(config_.size_m[a] / config_.resolution_m - kDimsEpsilon));
  }
  const std::size_t n = static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  obstacle_.assign(n, 0);
  inflated_.assign(n, 0);
  distance_.assign(n, static_cast<float>(config_.max_distance_m));
}

bool EsdfMap::is_ground_layer(int z_index) const {
  const double center_z = config_.origin_m.z() + (z_index + 0.5) * config_.resolution_m;
  return center_z <= config_.ground_height_m + config_.ground_tolerance_m + kGroundEpsilonM;
}

VoxelIndex EsdfMap::voxel_of(const Eigen::Vector3d& p_m) const {
  constexpr double kIndexLimit = 1 << 30;  // keeps far-away points representable as int
  const Eigen::Array3d u = ((p_m - config_.origin_m) / config_.resolution_m).array();
  return u.floor().max(-kIndexLimit).min(kIndexLimit).cast<int>();
}

Eigen::Vector3d EsdfMap::voxel_center(const VoxelIndex& v) const {
  return config_.origin_m + (v.cast<double>().array() + 0.5).matrix() * config_.resolution_m;
}

bool EsdfMap::inside(const Eigen::Vector3d& p_m) const {
  if (!p_m.allFinite()) return false;
  const Eigen::Array3d rel = (p_m - config_.origin_m).array();
  const Eigen::Array3d extent = dims_.cast<double>().array() * config_.resolution_m;
  return (rel >= 0.0).all() && (rel < extent).all();
}

bool EsdfMap::is_occupied(const Eigen::Vector3d& p_m) const {
  if (!inside(p_m)) return true;
  const VoxelIndex v = voxel_of(p_m).cwiseMax(VoxelIndex::Zero()).cwiseMin(dims_ - VoxelIndex::Ones());
  return inflated_[linear(v)] != 0;
}

double EsdfMap::distance(const Eigen::Vector3d& p_m) const {
  Eigen::Vector3d unused;
  return distance_and_gradient(p_m, unused);
}

double EsdfMap::distance_and_gradient(const Eigen::Vector3d& p_m, Eigen::Vector3d& gradient) const {
  if (!p_m.allFinite()) {
    gradient.setZero();
    return -config_.max_distance_m;
  }
  const double res = config_.resolution_m;
  Eigen::Vector3d u = (p_m - config_.origin_m) / res - Eigen::Vector3d::Constant(0.5);
  VoxelIndex i0;
  Eigen::Vector3d t;
  for (int a = 0; a < 3; ++a) {
    u[a] = std::clamp(u[a], 0.0, static_cast<double>(dims_[a] - 1));
    i0[a] = std::min(static_cast<int>(std::floor(u[a])), dims_[a] - 2);
    t[a] = u[a] - i0[a];
  }
  double c[2][2][2];
  for (int dx = 0; dx < 2; ++dx) {
    for (int dy = 0; dy < 2; ++dy) {
      for (int dz = 0; dz < 2; ++dz) {
        c[dx][dy][dz] = distance_[linear(i0 + VoxelIndex(dx, dy, dz))];
      }
    }
  }
  // Interpolate along z, then y, then x, keeping the partial derivatives.
  double cz[2][2];
  double dcz[2][2];
  for (int dx = 0; dx < 2; ++dx) {
    for (int dy = 0; dy < 2; ++dy) {
      cz[dx][dy] = (1.0 - t.z()) * c[dx][dy][0] + t.z() * c[dx][dy][1];
      dcz[dx][dy] = c[dx][dy][1] - c[dx][dy][0];
    }
  }
  double cy[2];
  double dcy_dy[2];
  double dcy_dz[2];
  for (int dx = 0; dx < 2; ++dx) {
    cy[dx] = (1.0 - t.y()) * cz[dx][0] + t.y() * cz[dx][1];
    dcy_dy[dx] = cz[dx][1] - cz[dx][0];
    dcy_dz[dx] = (1.0 - t.y()) * dcz[dx][0] + t.y() * dcz[dx][1];
  }
  const double value = (1.0 - t.x()) * cy[0] + t.x() * cy[1];
  gradient.x() = (cy[1] - cy[0]) / res;
  gradient.y() = ((1.0 - t.x()) * dcy_dy[0] + t.x() * dcy_dy[1]) / res;
  gradient.z() = ((1.0 - t.x()) * dcy_dz[0] + t.x() * dcy_dz[1]) / res;
  return value;
}

std::size_t EsdfMap::obstacle_count() const {
  return static_cast<std::size_t>(std::count(obstacle_.begin(), obstacle_.end(), uint8_t{1}));
}

void EsdfMap::mark_from_map(const OccupancyMap& map, const VoxelIndex& lo, const VoxelIndex& hi) {
  for (int z = lo.z(); z < hi.z(); ++z) {
    for (int y = lo.y(); y < hi.y(); ++y) {
      const std::size_t row = linear(VoxelIndex(lo.x(), y, z));
      std::fill(obstacle_.begin() + row, obstacle_.begin() + row + (hi.x() - lo.x()), 0);
    }
  }
  const double res = config_.resolution_m;
  Aabb box;
  box.extend(voxel_center(lo));
  box.extend(voxel_center(hi - VoxelIndex::Ones()));
  auto mark_leaf = [&](const Eigen::Vector3d& center_m, double edge_m) {
    // Voxels whose centers lie in the leaf cube [center − edge/2, center + edge/2).
    VoxelIndex first;
    VoxelIndex last;  // exclusive
    for (int a = 0; a < 3; ++a) {
      const double lo_u = (center_m[a] - 0.5 * edge_m - config_.origin_m[a]) / res - 0.5;
      const double hi_u = (center_m[a] + 0.5 * edge_m - config_.origin_m[a]) / res - 0.5;
      first[a] = std::max(lo[a], static_cast<int>(std::ceil(lo_u)));
      last[a] = std::min(hi[a], static_cast<int>(std::ceil(hi_u)));
    }
    for (int z = first.z(); z < last.z(); ++z) {
      if (is_ground_layer(z)) continue;
      for (int y = first.y(); y < last.y(); ++y) {
        for (int x = first.x(); x < last.x(); ++x) obstacle_[linear(VoxelIndex(x, y, z))] = 1;
      }
    }
  };
  map.for_each_occupied_leaf(box, mark_leaf);
}

/// One compute() call: from the obstacles in [lo, hi), the signed truncated distances and the
/// inflation of the voxels in `write`. Steps: the obstacle box, the truncation caps and lookup
/// tables, the free-space transform, the inside-obstacle transform.
class EsdfMap::FieldUpdate {
 public:
  FieldUpdate(EsdfMap& map, const VoxelIndex& lo, const VoxelIndex& hi, const Box& write)
      : map_(map),
        lo_(lo),
        hi_(hi),
        write_(write),
        res_(map.config_.resolution_m),
        max_d_(map.config_.max_distance_m),
        max_f_(static_cast<float>(max_d_)) {
    const double radius_sq_vox =
        (map.config_.robot_radius_m / res_) * (map.config_.robot_radius_m / res_) + kRadiusSlack;
    // Squared center distances are integers: inflated iff v ≤ floor(radius²).
    inflate_max_ = static_cast<std::int64_t>(std::floor(radius_sq_vox));
  }

  /// Bounding box of the obstacles in [lo, hi); false if there are none.
  bool find_obstacles();
  /// No sites: every voxel of the write box reads max_distance_m and is not inflated.
  void fill_write_box_free() {
    for (int z = write_.lo.z(); z < write_.hi.z(); ++z) {
      for (int y = write_.lo.y(); y < write_.hi.y(); ++y) {
        fill_free(map_.linear(VoxelIndex(write_.lo.x(), y, z)), write_.hi.x() - write_.lo.x());
      }
    }
  }
  /// Truncation caps and squared-distance → metres tables of both transforms.
  void make_tables();
  /// Free space: distance to the nearest obstacle voxel center, and the inflation.
  void free_space();
  /// Inside obstacles: distance to the nearest free voxel center.
  void inside_obstacles();

 private:
  double pos_metres(std::int64_t v) const { return std::sqrt(static_cast<double>(v)) * res_; }
  double neg_metres(std::int64_t v) const {
    return (std::sqrt(static_cast<double>(v)) - 1.0) * res_;
  }
  /// Stored (negative) distance of an obstacle voxel at squared distance v from free space.
  float inside_value(std::int64_t v) const {
    return lookup(neg_lut_, neg_cap_, v, -max_f_, [&](std::int64_t w) {
      return static_cast<float>(std::clamp(-neg_metres(w), -max_d_, max_d_));
    });
  }
  /// reach − 1, reach the smallest r with r² ≥ cap: a voxel farther than this from every site
  /// along some axis reads truncated.
  int reach_margin(std::int64_t cap) const {
    std::int64_t reach = static_cast<std::int64_t>(std::sqrt(static_cast<double>(cap)));
    while (reach * reach < cap) ++reach;
    while (reach > 0 && (reach - 1) * (reach - 1) >= cap) --reach;
    return static_cast<int>(
        std::min<std::int64_t>(std::max<std::int64_t>(reach - 1, 0), map_.dims_.maxCoeff()));
  }
  /// True if obstacle voxel `v` (inside [lo, hi)) has a free 6-neighbour inside [lo, hi).
  bool touches_free_space(const VoxelIndex& v) const {
    for (int a = 0; a < 3; ++a) {
      for (const int step : {-1, 1}) {
        VoxelIndex n = v;
        n[a] += step;
        if (n[a] >= lo_[a] && n[a] < hi_[a] && map_.obstacle_[map_.linear(n)] == 0) return true;
      }
    }
    return false;
  }
  void fill_free(std::size_t g, int n) {
    if (n <= 0) return;
    std::fill_n(map_.distance_.begin() + static_cast<std::ptrdiff_t>(g), n, max_f_);
    std::fill_n(map_.inflated_.begin() + static_cast<std::ptrdiff_t>(g), n, uint8_t{0});
  }
  /// Squared distance → stored metres. With a small cap the table covers [0, cap], entry cap
  /// standing for every truncated (or infinite) value; otherwise it covers [0, kMaxLut).
  template <typename Metres>
  std::vector<float> make_lut(std::int64_t cap, Metres metres, double sign) const {
    const bool full = cap <= kMaxLut;
    std::vector<float> lut(static_cast<std::size_t>(full ? cap + 1 : kMaxLut));
    for (std::size_t v = 0; v < lut.size(); ++v) {
      const double d = sign * metres(static_cast<std::int64_t>(v));
      lut[v] = static_cast<float>(std::clamp(d, -max_d_, max_d_));
    }
    if (full) lut.back() = static_cast<float>(sign * max_d_);
    return lut;
  }
  /// Runs the squared EDT of `box`, handing each finished row of `out` (⊆ box) to `row_done` (a
  /// generic lambda over the storage type: 16 bits when the cap allows, else 32 or 64).
  template <typename RowDone>
  void transform(const Box& box, const Box& out, bool site_is_obstacle, std::int64_t cap,
                 RowDone&& row_done) {
    const VoxelIndex s = box.size();
    const std::size_t n = static_cast<std::size_t>(s.x()) * s.y() * s.z();
    const bool short_lines = s.maxCoeff() <= (1 << 20);
    if (short_lines && cap < std::numeric_limits<uint16_t>::max()) {
      if (map_.scratch16_.size() < n) map_.scratch16_.resize(n);
      squared_edt<uint16_t, std::int64_t>(map_.obstacle_, map_.dims_, box, out, site_is_obstacle,
                                          static_cast<uint16_t>(cap), map_.scratch16_.data(),
                                          row_done);
    } else if (short_lines && cap < std::numeric_limits<int32_t>::max()) {
      if (map_.scratch32_.size() < n) map_.scratch32_.resize(n);
      squared_edt<int32_t, std::int64_t>(map_.obstacle_, map_.dims_, box, out, site_is_obstacle,
                                         static_cast<int32_t>(cap), map_.scratch32_.data(),
                                         row_done);
    } else {
      std::vector<std::int64_t> wide(n);
      squared_edt<std::int64_t, Int128>(map_.obstacle_, map_.dims_, box, out, site_is_obstacle, cap,
                                        wide.data(), row_done);
    }
  }

  EsdfMap& map_;
  const VoxelIndex lo_;
  const VoxelIndex hi_;
  const Box write_;
  const double res_;
  const double max_d_;
  const float max_f_;
  std::int64_t inflate_max_{0};
  Box obst_;
  std::int64_t pos_cap_{0};
  std::int64_t neg_cap_{0};
  std::vector<float> pos_lut_;
  std::vector<float> neg_lut_;
};

bool EsdfMap::FieldUpdate::find_obstacles() {
  obst_ = Box{hi_, lo_};
  const int row_len = hi_.x() - lo_.x();
  for (int z = lo_.z(); z < hi_.z(); ++z) {
    for (int y = lo_.y(); y < hi_.y(); ++y) {
      const uint8_t* row = map_.obstacle_.data() + map_.linear(VoxelIndex(lo_.x(), y, z));
      const void* first = std::memchr(row, 1, static_cast<std::size_t>(row_len));
      if (first == nullptr) continue;
      int x0 = static_cast<int>(static_cast<const uint8_t*>(first) - row);
      int x1 = row_len - 1;
      while (row[x1] == 0) --x1;
      obst_.lo = obst_.lo.cwiseMin(VoxelIndex(lo_.x() + x0, y, z));
      obst_.hi = obst_.hi.cwiseMax(VoxelIndex(lo_.x() + x1 + 1, y + 1, z + 1));
    }
  }
  return !obst_.empty();
}

void EsdfMap::FieldUpdate::make_tables() {
  // Values in [lo, hi) are below `limit`; values ≥ a transform's cap all read as truncated.
  const VoxelIndex span = hi_ - lo_ - VoxelIndex::Ones();
  const std::int64_t limit = static_cast<std::int64_t>(span.x()) * span.x() +
                             static_cast<std::int64_t>(span.y()) * span.y() +
                             static_cast<std::int64_t>(span.z()) * span.z() + 1;
  auto pos = [this](std::int64_t v) { return pos_metres(v); };
  auto neg = [this](std::int64_t v) { return neg_metres(v); };
  pos_cap_ = truncation_cap(max_d_, inflate_max_ + 1, limit, pos);
  neg_cap_ = truncation_cap(max_d_, 0, limit, neg);
  pos_lut_ = make_lut(pos_cap_, pos, 1.0);
  neg_lut_ = make_lut(neg_cap_, neg, -1.0);
}

void EsdfMap::FieldUpdate::free_space() {
  // With reach the smallest r with r² ≥ pos_cap, a voxel more than reach − 1 voxels outside the
  // obstacle box along any axis reads truncated (and is not inflated: pos_cap > radius²), so the
  // transform runs only over the obstacle box grown by reach − 1.
  const std::int64_t pos_cap = pos_cap_;
  const int grow = reach_margin(pos_cap);
  const Box pos_box{(obst_.lo - VoxelIndex::Constant(grow)).cwiseMax(lo_),
                    (obst_.hi + VoxelIndex::Constant(grow)).cwiseMin(hi_)};
  const Box& write = write_;
  const Box pos_out{pos_box.lo.cwiseMax(write.lo), pos_box.hi.cwiseMin(write.hi)};
  // Rows the transform does not reach: outside pos_box in y or z, or every row when pos_box
  // misses the written region along x (then the transform writes nothing).
  const bool transform_writes = !pos_out.empty();
  for (int z = write.lo.z(); z < write.hi.z(); ++z) {
    for (int y = write.lo.y(); y < write.hi.y(); ++y) {
      if (!transform_writes || y < pos_box.lo.y() || y >= pos_box.hi.y() || z < pos_box.lo.z() ||
          z >= pos_box.hi.z()) {
        fill_free(map_.linear(VoxelIndex(write.lo.x(), y, z)), write.hi.x() - write.lo.x());
      }
    }
  }
  transform(pos_box, pos_out, true, pos_cap, [&](int y, int z, const auto* grid_row) {
    const std::size_t row = map_.linear(VoxelIndex(write.lo.x(), y, z));
    const int x0 = std::clamp(pos_box.lo.x(), write.lo.x(), write.hi.x());
    const int x1 = std::clamp(pos_box.hi.x(), x0, write.hi.x());
    fill_free(row, x0 - write.lo.x());
    fill_free(row + static_cast<std::size_t>(x1 - write.lo.x()), write.hi.x() - x1);
    const std::size_t g0 = map_.linear(VoxelIndex(x0, y, z));
    const auto* src = grid_row + (x0 - pos_box.lo.x());
    const int n = x1 - x0;
    float* dist = map_.distance_.data() + g0;
    uint8_t* infl = map_.inflated_.data() + g0;
    // Obstacle voxels read 0 here (inflated); the inside transform overwrites their distance.
    if (pos_lut_.size() == static_cast<std::size_t>(pos_cap) + 1) {
      const float* lut = pos_lut_.data();
      for (int k = 0; k < n; ++k) {
        const std::int64_t v = src[k];
        dist[k] = lut[std::min(v, pos_cap)];
        infl[k] = v <= inflate_max_ ? 1 : 0;
      }
    } else {
      for (int k = 0; k < n; ++k) {
        const std::int64_t v = src[k];
        dist[k] = lookup(pos_lut_, pos_cap, v, max_f_, [&](std::int64_t w) {
          return static_cast<float>(std::clamp(pos_metres(w), -max_d_, max_d_));
        });
        infl[k] = v <= inflate_max_ ? 1 : 0;
      }
    }
  });
}

void EsdfMap::FieldUpdate::inside_obstacles() {
  // Restricting the transform to the obstacle box grown by one voxel (within [lo, hi)) is exact:
  // clamping any free voxel onto that box moves it closer to every obstacle and leaves it
  // outside the obstacle box, i.e. free.
  const Box neg_box{(obst_.lo - VoxelIndex::Ones()).cwiseMax(lo_),
                    (obst_.hi + VoxelIndex::Ones()).cwiseMin(hi_)};
  const Box inner{obst_.lo.cwiseMax(write_.lo), obst_.hi.cwiseMin(write_.hi)};
  if (inner.empty()) return;
  // An obstacle voxel with a free 6-neighbour is at squared distance 1 from free space (the
  // least there is). Only the others, the interior voxels, need the transform, and only over
  // their box grown by the reach of the cap (farther free voxels give truncated values).
  const float surface_value = inside_value(1);
  Box interior{inner.hi, inner.lo};
  const int n = inner.hi.x() - inner.lo.x();
  for (int z = inner.lo.z(); z < inner.hi.z(); ++z) {
    for (int y = inner.lo.y(); y < inner.hi.y(); ++y) {
      const std::size_t g0 = map_.linear(VoxelIndex(inner.lo.x(), y, z));
      if (std::memchr(map_.obstacle_.data() + g0, 1, static_cast<std::size_t>(n)) == nullptr) {
        continue;
      }
      for (int k = 0; k < n; ++k) {
        const std::size_t g = g0 + static_cast<std::size_t>(k);
        if (map_.obstacle_[g] == 0) continue;
        map_.inflated_[g] = 1;
        const VoxelIndex v(inner.lo.x() + k, y, z);
        if (touches_free_space(v)) {
          map_.distance_[g] = surface_value;
        } else {
          interior.lo = interior.lo.cwiseMin(v);
          interior.hi = interior.hi.cwiseMax(v + VoxelIndex::Ones());
        }
      }
    }
  }
  if (interior.empty()) return;
  const VoxelIndex grow = VoxelIndex::Constant(reach_margin(neg_cap_));
  const Box neg_sub{(interior.lo - grow).cwiseMax(neg_box.lo),
                    (interior.hi + grow).cwiseMin(neg_box.hi)};
  // Surface voxels inside `interior` get the transform's value too, which is the same.
  transform(neg_sub, interior, false, neg_cap_, [&](int y, int z, const auto* grid_row) {
    const std::size_t g0 = map_.linear(VoxelIndex(interior.lo.x(), y, z));
    const int m = interior.hi.x() - interior.lo.x();
    const auto* src = grid_row + (interior.lo.x() - neg_sub.lo.x());
    for (int k = 0; k < m; ++k) {
      const std::size_t g = g0 + static_cast<std::size_t>(k);
      if (map_.obstacle_[g] != 0) map_.distance_[g] = inside_value(src[k]);
    }
  });
}

void EsdfMap::compute(const VoxelIndex& lo, const VoxelIndex& hi, const VoxelIndex& write_lo,
                      const VoxelIndex& write_hi) {
  const Box write{write_lo, write_hi};
  if (write.empty()) return;
  FieldUpdate field(*this, lo, hi, write);
  if (!field.find_obstacles()) {  // no sites: everything reads max_distance_m, nothing inflated
    field.fill_write_box_free();
    return;
  }
  field.make_tables();
  field.free_space();
  field.inside_obstacles();
}

void EsdfMap::build(const OccupancyMap& map) {
  mark_from_map(map, VoxelIndex::Zero(), dims_);
  compute(VoxelIndex::Zero(), dims_, VoxelIndex::Zero(), dims_);
  source_version_ = map.version();
  from_map_ = true;
}

void EsdfMap::build(const PointList& obstacle_points_m) {
  std::fill(obstacle_.begin(), obstacle_.end(), 0);
  for (const auto& p : obstacle_points_m) {
    if (!p.allFinite()) continue;
    const VoxelIndex v = voxel_of(p.cast<double>());
    if (!valid(v) || is_ground_layer(v.z())) continue;
    obstacle_[linear(v)] = 1;
  }
  compute(VoxelIndex::Zero(), dims_, VoxelIndex::Zero(), dims_);
  source_version_ = 0;
  from_map_ = false;
}

void EsdfMap::update(const OccupancyMap& map, const Aabb& changed_box_m) {
  source_version_ = map.version();
  from_map_ = true;
  if (changed_box_m.empty()) return;
  // Voxels whose centers may have changed occupancy (one voxel of slack for leaf borders).
  const VoxelIndex changed_lo = voxel_of(changed_box_m.min_m) - VoxelIndex::Ones();
  const VoxelIndex changed_hi = voxel_of(changed_box_m.max_m) + VoxelIndex::Constant(2);
  const VoxelIndex mark_lo = changed_lo.cwiseMax(VoxelIndex::Zero());
  const VoxelIndex mark_hi = changed_hi.cwiseMin(dims_);
  if ((mark_lo.array() >= mark_hi.array()).any()) return;  // change entirely outside the region
  mark_from_map(map, mark_lo, mark_hi);

  // Truncated values can change only within `pad` voxels of a changed voxel, and depend only on
  // sites within `pad` voxels of themselves: write the inner box, compute over twice the pad.
  const int pad = static_cast<int>(std::ceil(config_.max_distance_m / config_.resolution_m)) + 2;
  const VoxelIndex write_lo = (changed_lo - VoxelIndex::Constant(pad)).cwiseMax(VoxelIndex::Zero());
  const VoxelIndex write_hi = (changed_hi + VoxelIndex::Constant(pad)).cwiseMin(dims_);
  const VoxelIndex lo = (changed_lo - VoxelIndex::Constant(2 * pad)).cwiseMax(VoxelIndex::Zero());
  const VoxelIndex hi = (changed_hi + VoxelIndex::Constant(2 * pad)).cwiseMin(dims_);
  compute(lo, hi, write_lo, write_hi);
}

void EsdfMap::update(const OccupancyMap& map) {
  if (from_map_ && map.version() == source_version_) return;
  if (from_map_ && map.version() == source_version_ + 1) {
    update(map, map.last_update_box());
  } else {
    build(map);
  }
}

}  // namespace hyfcq::map
