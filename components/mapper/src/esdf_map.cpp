#include "hyfcq/map/esdf_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hyfcq/map/occupancy_map.hpp"

namespace hyfcq::map {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kGroundEpsilonM = 1e-9;   // absorbs rounding of voxel-center heights
constexpr double kDimsEpsilon = 1e-9;      // size/res that is an integer up to rounding
constexpr std::size_t kMaxVoxels = 400'000'000;

/// Scratch space for one 1-D transform.
struct LineScratch {
  std::vector<float> f;
  std::vector<float> d;
  std::vector<int> v;
  std::vector<double> z;
  explicit LineScratch(int n) : f(n), d(n), v(n), z(n + 1) {}
};

/// Felzenszwalb & Huttenlocher 1-D squared distance transform (lower envelope of parabolas),
/// d[q] = min_p (q − p)² + f[p]. Infinite samples are not sites; a line without sites stays
/// infinite.
void edt_1d(LineScratch& s, int n) {
  const float* f = s.f.data();
  int* v = s.v.data();
  double* z = s.z.data();
  auto intersect = [&](int q, int p) {
    return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) /
           (2.0 * (q - p));
  };
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!(f[q] < kInf)) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -std::numeric_limits<double>::infinity();
      z[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    double x = intersect(q, v[k]);
    while (x <= z[k]) {  // z[0] = −inf stops this at k = 0
      --k;
      x = intersect(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = x;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    std::fill(s.d.begin(), s.d.begin() + n, kInf);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    s.d[q] = static_cast<float>(dq * dq + f[v[k]]);
  }
}

/// In-place 3-D squared EDT of a box buffer laid out x fastest, passes along x, y, z.
void edt_3d(std::vector<float>& grid, int sx, int sy, int sz) {
  LineScratch s(std::max({sx, sy, sz}));
  const std::size_t stride_y = static_cast<std::size_t>(sx);
  const std::size_t stride_z = stride_y * static_cast<std::size_t>(sy);
  auto run = [&](std::size_t start, std::size_t stride, int n) {
    for (int i = 0; i < n; ++i) s.f[i] = grid[start + stride * i];
    edt_1d(s, n);
    for (int i = 0; i < n; ++i) grid[start + stride * i] = s.d[i];
  };
  for (int z = 0; z < sz; ++z) {
    for (int y = 0; y < sy; ++y) run(z * stride_z + y * stride_y, 1, sx);
  }
  for (int z = 0; z < sz; ++z) {
    for (int x = 0; x < sx; ++x) run(z * stride_z + x, stride_y, sy);
  }
  for (int y = 0; y < sy; ++y) {
    for (int x = 0; x < sx; ++x) run(y * stride_y + x, stride_z, sz);
  }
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

void EsdfMap::compute(const VoxelIndex& lo, const VoxelIndex& hi, const VoxelIndex& write_lo,
                      const VoxelIndex& write_hi) {
  const VoxelIndex size = hi - lo;
  const std::size_t n = static_cast<std::size_t>(size.x()) * size.y() * size.z();
  std::vector<float> pos(n);
  std::vector<float> neg(n);
  auto local = [&](int x, int y, int z) {
    return static_cast<std::size_t>(x - lo.x()) +
           static_cast<std::size_t>(size.x()) *
               (static_cast<std::size_t>(y - lo.y()) +
                static_cast<std::size_t>(size.y()) * static_cast<std::size_t>(z - lo.z()));
  };
  for (int z = lo.z(); z < hi.z(); ++z) {
    for (int y = lo.y(); y < hi.y(); ++y) {
      for (int x = lo.x(); x < hi.x(); ++x) {
        const bool occ = obstacle_[linear(VoxelIndex(x, y, z))] != 0;
        const std::size_t i = local(x, y, z);
        pos[i] = occ ? 0.0f : kInf;
        neg[i] = occ ? kInf : 0.0f;
      }
    }
  }
  edt_3d(pos, size.x(), size.y(), size.z());
  edt_3d(neg, size.x(), size.y(), size.z());

  const double res = config_.resolution_m;
  const double max_d = config_.max_distance_m;
  // Squared radius in voxel units; the slack keeps "exactly at the radius" inflated despite
  // rounding (squared center distances are integers).
  constexpr double kRadiusSlack = 1e-6;
  const double radius_sq_vox =
      (config_.robot_radius_m / res) * (config_.robot_radius_m / res) + kRadiusSlack;
  for (int z = write_lo.z(); z < write_hi.z(); ++z) {
    for (int y = write_lo.y(); y < write_hi.y(); ++y) {
      for (int x = write_lo.x(); x < write_hi.x(); ++x) {
        const std::size_t g = linear(VoxelIndex(x, y, z));
        const std::size_t i = local(x, y, z);
        double d;
        if (obstacle_[g] != 0) {
          d = std::isfinite(neg[i]) ? -(std::sqrt(static_cast<double>(neg[i])) - 1.0) * res : -max_d;
          inflated_[g] = 1;
        } else {
          d = std::isfinite(pos[i]) ? std::sqrt(static_cast<double>(pos[i])) * res : max_d;
          inflated_[g] = pos[i] <= radius_sq_vox ? 1 : 0;
        }
        distance_[g] = static_cast<float>(std::clamp(d, -max_d, max_d));
      }
    }
  }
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
