#include "hyfcq/hybrid_planner/environment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hyfcq::hybrid_planner {
namespace {

constexpr double kBoundsEpsilonM = 1e-9;

/// Signed distance to a box and (optionally) its gradient.
double box_distance(const BoxObstacle& box, const Eigen::Vector3d& p, Eigen::Vector3d* gradient) {
  const Eigen::Vector3d center = 0.5 * (box.min_corner_m + box.max_corner_m);
  const Eigen::Vector3d half = 0.5 * (box.max_corner_m - box.min_corner_m);
  const Eigen::Vector3d rel = p - center;
  const Eigen::Vector3d q = rel.cwiseAbs() - half;
  const Eigen::Vector3d outside = q.cwiseMax(0.0);
  const double outside_norm = outside.norm();
  if (outside_norm > 0.0) {
    if (gradient != nullptr) {
      for (int i = 0; i < 3; ++i) (*gradient)[i] = std::copysign(outside[i], rel[i]) / outside_norm;
    }
    return outside_norm;
  }
  int axis = 0;
  q.maxCoeff(&axis);
  if (gradient != nullptr) {
    gradient->setZero();
    (*gradient)[axis] = rel[axis] >= 0.0 ? 1.0 : -1.0;
  }
  return q[axis];
}

/// Signed distance to a finite vertical cylinder and (optionally) its gradient.
double cylinder_distance(const CylinderObstacle& cyl, const Eigen::Vector3d& p,
                         Eigen::Vector3d* gradient) {
  const Eigen::Vector2d rel_xy = p.head<2>() - cyl.center_xy_m;
  const double rho = rel_xy.norm();
  const Eigen::Vector2d radial = rho > 1e-12 ? Eigen::Vector2d(rel_xy / rho) : Eigen::Vector2d(1, 0);
  const double z_center = 0.5 * (cyl.z_min_m + cyl.z_max_m);
  const double z_half = 0.5 * (cyl.z_max_m - cyl.z_min_m);
  const double dz_signed = p.z() - z_center;
  const double qr = rho - cyl.radius_m;
  const double qz = std::abs(dz_signed) - z_half;
  const double zr = std::max(qr, 0.0);
  const double zz = std::max(qz, 0.0);
  const double outside_norm = std::hypot(zr, zz);
  const double z_sign = dz_signed >= 0.0 ? 1.0 : -1.0;
  if (outside_norm > 0.0) {
    if (gradient != nullptr) {
      *gradient << radial.x() * zr / outside_norm, radial.y() * zr / outside_norm,
          z_sign * zz / outside_norm;
    }
    return outside_norm;
  }
  if (gradient != nullptr) {
    if (qr >= qz) {
      *gradient << radial.x(), radial.y(), 0.0;
    } else {
      *gradient << 0.0, 0.0, z_sign;
    }
  }
  return std::max(qr, qz);
}

bool finite_box(const BoxObstacle& b) {
  return b.min_corner_m.allFinite() && b.max_corner_m.allFinite() &&
         (b.max_corner_m.array() >= b.min_corner_m.array()).all();
}

}  // namespace

AnalyticBoxEnvironment::AnalyticBoxEnvironment(std::vector<BoxObstacle> boxes,
                                               const AnalyticEnvironmentConfig& config,
                                               std::vector<CylinderObstacle> cylinders)
    : config_(config), boxes_(std::move(boxes)), cylinders_(std::move(cylinders)) {
  if (!config_.bounds_min_m.allFinite() || !config_.bounds_max_m.allFinite() ||
      !(config_.bounds_max_m.array() > config_.bounds_min_m.array()).all()) {
    throw std::invalid_argument("AnalyticBoxEnvironment: bounds must be finite and max > min");
  }
  if (!(config_.inflation_m >= 0.0) || !(config_.resolution_m > 0.0) ||
      !(config_.truncation_m > config_.inflation_m) || !(config_.bucket_size_m > 0.0)) {
    throw std::invalid_argument(
        "AnalyticBoxEnvironment: need inflation >= 0, resolution > 0, bucket > 0, "
        "truncation > inflation");
  }
  for (const auto& b : boxes_) {
    if (!finite_box(b)) throw std::invalid_argument("AnalyticBoxEnvironment: invalid box");
  }
  for (const auto& c : cylinders_) {
    if (!c.center_xy_m.allFinite() || !(c.radius_m > 0.0) || !(c.z_max_m >= c.z_min_m)) {
      throw std::invalid_argument("AnalyticBoxEnvironment: invalid cylinder");
    }
  }
  const Eigen::Vector2d extent = (config_.bounds_max_m - config_.bounds_min_m).head<2>();
  bucket_nx_ = std::max(1, static_cast<int>(std::ceil(extent.x() / config_.bucket_size_m)));
  bucket_ny_ = std::max(1, static_cast<int>(std::ceil(extent.y() / config_.bucket_size_m)));
  buckets_.assign(static_cast<size_t>(bucket_nx_) * bucket_ny_, {});
  const int total = static_cast<int>(boxes_.size() + cylinders_.size());
  for (int32_t id = 0; id < total; ++id) {
    all_ids_.push_back(id);
    Eigen::Vector2d lo;
    Eigen::Vector2d hi;
    if (id < static_cast<int32_t>(boxes_.size())) {
      lo = boxes_[id].min_corner_m.head<2>();
      hi = boxes_[id].max_corner_m.head<2>();
    } else {
      const auto& c = cylinders_[id - boxes_.size()];
      lo = c.center_xy_m.array() - c.radius_m;
      hi = c.center_xy_m.array() + c.radius_m;
    }
    lo.array() -= config_.truncation_m;
    hi.array() += config_.truncation_m;
    const Eigen::Vector2d origin = config_.bounds_min_m.head<2>();
    const int ix0 = std::clamp(static_cast<int>(std::floor((lo.x() - origin.x()) / config_.bucket_size_m)), 0, bucket_nx_ - 1);
    const int ix1 = std::clamp(static_cast<int>(std::floor((hi.x() - origin.x()) / config_.bucket_size_m)), 0, bucket_nx_ - 1);
    const int iy0 = std::clamp(static_cast<int>(std::floor((lo.y() - origin.y()) / config_.bucket_size_m)), 0, bucket_ny_ - 1);
    const int iy1 = std::clamp(static_cast<int>(std::floor((hi.y() - origin.y()) / config_.bucket_size_m)), 0, bucket_ny_ - 1);
    for (int ix = ix0; ix <= ix1; ++ix) {
      for (int iy = iy0; iy <= iy1; ++iy) buckets_[static_cast<size_t>(ix) * bucket_ny_ + iy].push_back(id);
    }
  }
}

const std::vector<int32_t>& AnalyticBoxEnvironment::candidates(const Eigen::Vector3d& p) const {
  const Eigen::Vector2d rel = p.head<2>() - config_.bounds_min_m.head<2>();
  const double fx = std::floor(rel.x() / config_.bucket_size_m);
  const double fy = std::floor(rel.y() / config_.bucket_size_m);
  if (!(fx >= 0.0 && fx < bucket_nx_ && fy >= 0.0 && fy < bucket_ny_)) return all_ids_;
  return buckets_[static_cast<size_t>(fx) * bucket_ny_ + static_cast<size_t>(fy)];
}

double AnalyticBoxEnvironment::obstacle_distance(int32_t id, const Eigen::Vector3d& p,
                                                 Eigen::Vector3d* gradient) const {
  if (id < static_cast<int32_t>(boxes_.size())) return box_distance(boxes_[id], p, gradient);
  return cylinder_distance(cylinders_[id - boxes_.size()], p, gradient);
}

double AnalyticBoxEnvironment::distance_m(const Eigen::Vector3d& p_m) const {
  if (!p_m.allFinite()) return -std::numeric_limits<double>::infinity();
  double best = config_.truncation_m;
  for (const int32_t id : candidates(p_m)) best = std::min(best, obstacle_distance(id, p_m, nullptr));
  return best;
}

double AnalyticBoxEnvironment::distance_and_gradient(const Eigen::Vector3d& p_m,
                                                     Eigen::Vector3d& gradient) const {
  gradient.setZero();
  if (!p_m.allFinite()) return -std::numeric_limits<double>::infinity();
  double best = config_.truncation_m;
  Eigen::Vector3d g;
  for (const int32_t id : candidates(p_m)) {
    const double d = obstacle_distance(id, p_m, &g);
    if (d < best) {
      best = d;
      gradient = g;
    }
  }
  return best;
}

bool AnalyticBoxEnvironment::inside(const Eigen::Vector3d& p_m) const {
  if (!p_m.allFinite()) return false;
  return (p_m.array() >= config_.bounds_min_m.array() - kBoundsEpsilonM).all() &&
         (p_m.array() <= config_.bounds_max_m.array() + kBoundsEpsilonM).all();
}

bool AnalyticBoxEnvironment::is_occupied(const Eigen::Vector3d& p_m) const {
  if (!inside(p_m)) return true;
  for (const int32_t id : candidates(p_m)) {
    if (obstacle_distance(id, p_m, nullptr) < config_.inflation_m) return true;
  }
  return false;
}

namespace {
AnalyticEnvironmentConfig config_from_scenario(const Scenario& s, double inflation_m,
                                               double resolution_m) {
  AnalyticEnvironmentConfig c;
  c.bounds_min_m = s.bounds_min_m;
  c.bounds_max_m = s.bounds_max_m;
  c.inflation_m = inflation_m;
  c.resolution_m = resolution_m;
  c.truncation_m = std::max(c.truncation_m, inflation_m + 0.5);
  return c;
}
}  // namespace

ScenarioEnvironment::ScenarioEnvironment(const Scenario& scenario, double inflation_m,
                                         double resolution_m)
    : AnalyticBoxEnvironment(scenario.boxes, config_from_scenario(scenario, inflation_m, resolution_m),
                             scenario.cylinders) {}

}  // namespace hyfcq::hybrid_planner
