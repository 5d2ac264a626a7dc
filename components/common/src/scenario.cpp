#include "hyfcq/common/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/ray_primitives.hpp"

namespace hyfcq {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Tolerance when checking that obstacles, start and goals lie inside the map bounds [m].
constexpr double kBoundsTolerance_m = 1e-9;

// ---------------------------------------------------------------------------------------------
// Geometry primitives
// ---------------------------------------------------------------------------------------------

/// Exact signed distance to an axis-aligned box (negative inside).
double box_signed_distance(const BoxObstacle& box, const Eigen::Vector3d& p) {
  const Eigen::Vector3d center = 0.5 * (box.min_corner_m + box.max_corner_m);
  const Eigen::Vector3d half = 0.5 * (box.max_corner_m - box.min_corner_m);
  const Eigen::Vector3d q = (p - center).cwiseAbs() - half;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

/// Exact signed distance to a finite vertical cylinder (negative inside).
double cylinder_signed_distance(const CylinderObstacle& cyl, const Eigen::Vector3d& p) {
  const double radial = (p.head<2>() - cyl.center_xy_m).norm() - cyl.radius_m;
  const double z_center = 0.5 * (cyl.z_min_m + cyl.z_max_m);
  const double half_height = 0.5 * (cyl.z_max_m - cyl.z_min_m);
  const double axial = std::abs(p.z() - z_center) - half_height;
  const double outside = std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
  const double inside = std::min(std::max(radial, axial), 0.0);
  return outside + inside;
}

/// Ray/box entry distance (ray_primitives.hpp; 0 when the origin is inside, +inf on a miss).
double ray_box(const BoxObstacle& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
               const Eigen::Vector3d& inv_d, double max_range) {
  return ray_box_entry(box.min_corner_m - o, box.max_corner_m - o, d, inv_d, max_range);
}

/// Ray/finite-cylinder entry distance (side surface and both caps). Same convention as ray_box.
double ray_cylinder(const CylinderObstacle& cyl, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                    double max_range) {
  const Eigen::Vector2d m = o.head<2>() - cyl.center_xy_m;
  const double r2 = cyl.radius_m * cyl.radius_m;
  const double c = m.squaredNorm() - r2;
  if (c <= 0.0 && o.z() >= cyl.z_min_m && o.z() <= cyl.z_max_m) return 0.0;  // inside
  return ray_cylinder_entry(m, r2, c, cyl.z_min_m, cyl.z_max_m, o.z(), d, max_range);
}

/// Portable uniform double in [0, 1) from the raw 64-bit engine output (std distributions are
/// implementation defined; this keeps a seed reproducible across standard libraries).
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * uniform01(rng);
}

/// 2-D distance from point q to the footprint of an obstacle (0 if inside the footprint).
double footprint_distance(const BoxObstacle& box, const Eigen::Vector2d& q) {
  const Eigen::Vector2d lo = box.min_corner_m.head<2>();
  const Eigen::Vector2d hi = box.max_corner_m.head<2>();
  const Eigen::Vector2d clamped = q.cwiseMax(lo).cwiseMin(hi);
  return (q - clamped).norm();
}
double footprint_distance(const CylinderObstacle& cyl, const Eigen::Vector2d& q) {
  return std::max((q - cyl.center_xy_m).norm() - cyl.radius_m, 0.0);
}

// ---------------------------------------------------------------------------------------------
// YAML parsing
// ---------------------------------------------------------------------------------------------

/// Reads typed values out of YAML nodes; every error names the origin and the key path.
class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw std::runtime_error(origin_ + ": key '" + key + "': " + what);
  }
  [[noreturn]] void fail_general(const std::string& what) const {
    throw std::runtime_error(origin_ + ": " + what);
  }

  void require_map(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) fail(key, "must be a mapping");
  }

  /// Rejects keys of `node` (a map) that are not in `allowed`.
  void check_keys(const YAML::Node& node, const std::string& path,
                  std::initializer_list<const char*> allowed) const {
    require_map(node, path.empty() ? "<root>" : path);
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        const std::string full = path.empty() ? key : path + "." + key;
        throw std::runtime_error(origin_ + ": unknown key '" + full + "' (allowed here: " + list +
                                 ")");
      }
    }
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "must be a number");
    double value = 0.0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "must be a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(value)) fail(key, "must be finite");
    return value;
  }

  int64_t integer(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "must be an integer");
    try {
      return node.as<int64_t>();
    } catch (const YAML::Exception&) {
      fail(key, "must be an integer, got '" + node.Scalar() + "'");
    }
  }

  uint64_t unsigned_integer(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "must be a non-negative integer");
    if (!node.Scalar().empty() && node.Scalar()[0] == '-') fail(key, "must be non-negative");
    try {
      return node.as<uint64_t>();
    } catch (const YAML::Exception&) {
      fail(key, "must be a non-negative integer, got '" + node.Scalar() + "'");
    }
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "must be a string");
    return node.as<std::string>();
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vector(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != static_cast<size_t>(N)) {
      fail(key, "must be a sequence of " + std::to_string(N) + " numbers");
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = number(node[i], key + "[" + std::to_string(i) + "]");
    return v;
  }

 private:
  std::string origin_;
};

std::string indexed(const std::string& key, size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

BoxObstacle parse_box(const Reader& r, const YAML::Node& node, const std::string& path) {
  r.check_keys(node, path, {"min_m", "max_m", "center_m", "size_m"});
  const bool corners = node["min_m"] || node["max_m"];
  const bool centered = node["center_m"] || node["size_m"];
  if (corners == centered) {
    r.fail(path, "give either min_m + max_m or center_m + size_m");
  }
  BoxObstacle box;
  if (corners) {
    if (!node["min_m"] || !node["max_m"]) r.fail(path, "needs both min_m and max_m");
    box.min_corner_m = r.vector<3>(node["min_m"], path + ".min_m");
    box.max_corner_m = r.vector<3>(node["max_m"], path + ".max_m");
  } else {
    if (!node["center_m"] || !node["size_m"]) r.fail(path, "needs both center_m and size_m");
    const Eigen::Vector3d center = r.vector<3>(node["center_m"], path + ".center_m");
    const Eigen::Vector3d size = r.vector<3>(node["size_m"], path + ".size_m");
    if ((size.array() <= 0.0).any()) r.fail(path + ".size_m", "all sizes must be > 0");
    box.min_corner_m = center - 0.5 * size;
    box.max_corner_m = center + 0.5 * size;
  }
  if ((box.max_corner_m.array() <= box.min_corner_m.array()).any()) {
    r.fail(path, "max_m must exceed min_m on every axis");
  }
  return box;
}

CylinderObstacle parse_cylinder(const Reader& r, const YAML::Node& node, const std::string& path) {
  r.check_keys(node, path, {"center_xy_m", "radius_m", "z_min_m", "z_max_m"});
  for (const char* required : {"center_xy_m", "radius_m", "z_max_m"}) {
    if (!node[required]) r.fail(path + "." + required, "is required");
  }
  CylinderObstacle cyl;
  cyl.center_xy_m = r.vector<2>(node["center_xy_m"], path + ".center_xy_m");
  cyl.radius_m = r.number(node["radius_m"], path + ".radius_m");
  cyl.z_min_m = node["z_min_m"] ? r.number(node["z_min_m"], path + ".z_min_m") : 0.0;
  cyl.z_max_m = r.number(node["z_max_m"], path + ".z_max_m");
  if (!(cyl.radius_m > 0.0)) r.fail(path + ".radius_m", "must be > 0");
  if (!(cyl.z_max_m > cyl.z_min_m)) r.fail(path + ".z_max_m", "must exceed z_min_m");
  return cyl;
}

RandomFieldOptions parse_random_field(const Reader& r, const YAML::Node& node) {
  const std::string path = "random_field";
  r.check_keys(node, path,
               {"seed", "size_xy_m", "low_obstacle_count", "tall_obstacle_count", "low_height_m",
                "tall_height_m", "keep_clear_radius_m"});
  RandomFieldOptions o;
  if (node["seed"]) o.seed = r.unsigned_integer(node["seed"], path + ".seed");
  if (node["size_xy_m"]) o.size_xy_m = r.number(node["size_xy_m"], path + ".size_xy_m");
  const auto count = [&](const char* key, int& out) {
    if (!node[key]) return;
    const int64_t v = r.integer(node[key], path + "." + key);
    if (v < 0 || v > 100000) r.fail(path + "." + key, "must be in [0, 100000]");
    out = static_cast<int>(v);
  };
  count("low_obstacle_count", o.low_obstacle_count);
  count("tall_obstacle_count", o.tall_obstacle_count);
  if (node["low_height_m"]) o.low_height_m = r.number(node["low_height_m"], path + ".low_height_m");
  if (node["tall_height_m"]) {
    o.tall_height_m = r.number(node["tall_height_m"], path + ".tall_height_m");
  }
  if (node["keep_clear_radius_m"]) {
    o.keep_clear_radius_m = r.number(node["keep_clear_radius_m"], path + ".keep_clear_radius_m");
  }
  return o;
}

bool box_inside(const BoxObstacle& b, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (b.min_corner_m.array() >= lo.array() - kBoundsTolerance_m).all() &&
         (b.max_corner_m.array() <= hi.array() + kBoundsTolerance_m).all();
}
bool cylinder_inside(const CylinderObstacle& c, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi) {
  const Eigen::Vector3d cmin(c.center_xy_m.x() - c.radius_m, c.center_xy_m.y() - c.radius_m,
                             c.z_min_m);
  const Eigen::Vector3d cmax(c.center_xy_m.x() + c.radius_m, c.center_xy_m.y() + c.radius_m,
                             c.z_max_m);
  return (cmin.array() >= lo.array() - kBoundsTolerance_m).all() &&
         (cmax.array() <= hi.array() + kBoundsTolerance_m).all();
}

/// Checks that the map bounds cover everything and the start is free.
void validate(const Reader& r, const Scenario& s) {
  if ((s.bounds_max_m.array() <= s.bounds_min_m.array()).any()) {
    r.fail("bounds", "max_m must exceed min_m on every axis");
  }
  for (size_t i = 0; i < s.boxes.size(); ++i) {
    if (!box_inside(s.boxes[i], s.bounds_min_m, s.bounds_max_m)) {
      r.fail(indexed("boxes", i), "lies outside the map bounds");
    }
  }
  for (size_t i = 0; i < s.cylinders.size(); ++i) {
    if (!cylinder_inside(s.cylinders[i], s.bounds_min_m, s.bounds_max_m)) {
      r.fail(indexed("cylinders", i), "lies outside the map bounds");
    }
  }
  for (size_t i = 0; i < s.appearing_boxes.size(); ++i) {
    if (!box_inside(s.appearing_boxes[i].box, s.bounds_min_m, s.bounds_max_m)) {
      r.fail(indexed("appearing_boxes", i), "lies outside the map bounds");
    }
  }
  if (!s.inside_bounds(s.start.position_m)) r.fail("start.position_m", "lies outside the bounds");
  if (s.obstacle_distance(s.start.position_m) <= 0.0) {
    r.fail("start.position_m", "lies inside an obstacle");
  }
  for (size_t i = 0; i < s.goals_m.size(); ++i) {
    if (!s.inside_bounds(s.goals_m[i])) r.fail(indexed("goals_m", i), "lies outside the bounds");
    if (s.obstacle_distance(s.goals_m[i]) <= 0.0) {
      r.fail(indexed("goals_m", i), "lies inside an obstacle");
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Scenario queries
// ---------------------------------------------------------------------------------------------

double Scenario::obstacle_distance(const Eigen::Vector3d& p_m) const {
  double best = kInf;
  for (const auto& b : boxes) best = std::min(best, box_signed_distance(b, p_m));
  for (const auto& c : cylinders) best = std::min(best, cylinder_signed_distance(c, p_m));
  return best;
}

bool Scenario::collides(const Eigen::Vector3d& p_m, double radius_m) const {
  for (const auto& b : boxes) {
    if (box_signed_distance(b, p_m) <= radius_m) return true;
  }
  for (const auto& c : cylinders) {
    if (cylinder_signed_distance(c, p_m) <= radius_m) return true;
  }
  return false;
}

std::optional<double> Scenario::ray_cast(const Eigen::Vector3d& origin_m,
                                         const Eigen::Vector3d& unit_dir,
                                         double max_range_m) const {
  if (!origin_m.allFinite() || !unit_dir.allFinite() || !(max_range_m >= 0.0)) return std::nullopt;
  double best = kInf;
  // Ground plane z = 0 (solid below).
  if (origin_m.z() < 0.0) {
    best = 0.0;
  } else if (unit_dir.z() < -kRayParallelEps) {
    best = -origin_m.z() / unit_dir.z();
  }
  const Eigen::Vector3d inv_dir = unit_dir.cwiseInverse();
  for (const auto& b : boxes) {
    best = std::min(best, ray_box(b, origin_m, unit_dir, inv_dir, std::min(best, max_range_m)));
  }
  for (const auto& c : cylinders) {
    best = std::min(best, ray_cylinder(c, origin_m, unit_dir, std::min(best, max_range_m)));
  }
  if (best <= max_range_m) return best;
  return std::nullopt;
}

std::vector<Eigen::Vector3f> Scenario::solid_points(double spacing_m) const {
  std::vector<Eigen::Vector3f> points = surface_points(spacing_m);
  const auto fill = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, auto&& keep) {
    for (double x = lo.x() + spacing_m / 2; x < hi.x(); x += spacing_m) {
      for (double y = lo.y() + spacing_m / 2; y < hi.y(); y += spacing_m) {
        for (double z = lo.z() + spacing_m / 2; z < hi.z(); z += spacing_m) {
          const Eigen::Vector3d p(x, y, z);
          if (keep(p)) points.push_back(p.cast<float>());
        }
      }
    }
  };
  for (const auto& b : boxes) {
    fill(b.min_corner_m, b.max_corner_m, [](const Eigen::Vector3d&) { return true; });
  }
  for (const auto& c : cylinders) {
    const Eigen::Vector3d lo(c.center_xy_m.x() - c.radius_m, c.center_xy_m.y() - c.radius_m, c.z_min_m);
    const Eigen::Vector3d hi(c.center_xy_m.x() + c.radius_m, c.center_xy_m.y() + c.radius_m, c.z_max_m);
    fill(lo, hi, [&c](const Eigen::Vector3d& p) { return (p.head<2>() - c.center_xy_m).norm() <= c.radius_m; });
  }
  return points;
}

std::vector<Eigen::Vector3f> Scenario::surface_points(double spacing_m) const {
  std::vector<Eigen::Vector3f> points;
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) {
    throw std::invalid_argument("Scenario::surface_points: spacing must be finite and > 0");
  }
  const auto steps = [spacing_m](double length) {
    return std::max(1, static_cast<int>(std::ceil(length / spacing_m - 1e-9)));
  };
  for (const auto& b : boxes) {
    const Eigen::Vector3d lo = b.min_corner_m;
    const Eigen::Vector3d size = b.max_corner_m - b.min_corner_m;
    const Eigen::Vector3i n(steps(size.x()), steps(size.y()), steps(size.z()));
    // Each pair of opposite faces normal to `axis`, sampled on a grid including the edges.
    for (int axis = 0; axis < 3; ++axis) {
      const int u_axis = (axis + 1) % 3;
      const int v_axis = (axis + 2) % 3;
      for (int side = 0; side < 2; ++side) {
        for (int i = 0; i <= n[u_axis]; ++i) {
          for (int j = 0; j <= n[v_axis]; ++j) {
            Eigen::Vector3d p;
            p[axis] = side == 0 ? lo[axis] : lo[axis] + size[axis];
            p[u_axis] = lo[u_axis] + size[u_axis] * i / n[u_axis];
            p[v_axis] = lo[v_axis] + size[v_axis] * j / n[v_axis];
            points.push_back(p.cast<float>());
          }
        }
      }
    }
  }
  for (const auto& c : cylinders) {
    const int n_around = std::max(8, steps(2.0 * kPi * c.radius_m));
    const int n_z = steps(c.z_max_m - c.z_min_m);
    // Side surface.
    for (int k = 0; k < n_around; ++k) {
      const double a = 2.0 * kPi * k / n_around;
      const Eigen::Vector2d xy =
          c.center_xy_m + c.radius_m * Eigen::Vector2d(std::cos(a), std::sin(a));
      for (int j = 0; j <= n_z; ++j) {
        const double z = c.z_min_m + (c.z_max_m - c.z_min_m) * j / n_z;
        points.emplace_back(static_cast<float>(xy.x()), static_cast<float>(xy.y()),
                            static_cast<float>(z));
      }
    }
    // Caps: concentric rings inside the rim, each sampled at about the spacing.
    const int n_rings = steps(c.radius_m);
    for (int ring = 0; ring < n_rings; ++ring) {
      const double rr = c.radius_m * ring / n_rings;
      const int n_ring = ring == 0 ? 1 : std::max(6, steps(2.0 * kPi * rr));
      for (int k = 0; k < n_ring; ++k) {
        const double a = 2.0 * kPi * k / n_ring;
        const Eigen::Vector2d xy = c.center_xy_m + rr * Eigen::Vector2d(std::cos(a), std::sin(a));
        for (const double z : {c.z_min_m, c.z_max_m}) {
          points.emplace_back(static_cast<float>(xy.x()), static_cast<float>(xy.y()),
                              static_cast<float>(z));
        }
      }
    }
  }
  return points;
}

bool Scenario::inside_bounds(const Eigen::Vector3d& p_m) const {
  return (p_m.array() >= bounds_min_m.array()).all() && (p_m.array() <= bounds_max_m.array()).all();
}

// ---------------------------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------------------------

Scenario parse_scenario(const std::string& yaml_text, const std::string& origin) {
  const Reader r(origin);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    r.fail_general(std::string("YAML syntax error: ") + e.what());
  }
  if (!root || root.IsNull()) r.fail_general("empty scenario");
  r.check_keys(root, "",
               {"name", "description", "bounds", "start", "goals_m", "boxes", "cylinders",
                "appearing_boxes", "generator", "random_field"});

  Scenario s;
  // Generated base first: explicit keys below override or extend it.
  if (root["generator"]) {
    const std::string generator = r.string(root["generator"], "generator");
    if (generator != "random_field") {
      r.fail("generator", "unknown generator '" + generator + "' (known: random_field)");
    }
    RandomFieldOptions options;
    if (root["random_field"]) options = parse_random_field(r, root["random_field"]);
    try {
      s = generate_random_field(options);
    } catch (const std::invalid_argument& e) {
      r.fail("random_field", e.what());
    }
  } else if (root["random_field"]) {
    r.fail("random_field", "needs 'generator: random_field'");
  }

  if (root["name"]) s.name = r.string(root["name"], "name");
  if (s.name.empty()) r.fail("name", "is required");
  if (root["description"]) s.description = r.string(root["description"], "description");

  if (const YAML::Node bounds = root["bounds"]) {
    r.check_keys(bounds, "bounds", {"min_m", "max_m"});
    if (!bounds["min_m"] || !bounds["max_m"]) r.fail("bounds", "needs min_m and max_m");
    s.bounds_min_m = r.vector<3>(bounds["min_m"], "bounds.min_m");
    s.bounds_max_m = r.vector<3>(bounds["max_m"], "bounds.max_m");
  } else if (!root["generator"]) {
    r.fail("bounds", "is required");
  }

  if (const YAML::Node start = root["start"]) {
    r.check_keys(start, "start", {"position_m", "yaw_rad"});
    if (!start["position_m"]) r.fail("start.position_m", "is required");
    if (!start["yaw_rad"]) r.fail("start.yaw_rad", "is required");
    s.start.position_m = r.vector<3>(start["position_m"], "start.position_m");
    s.start.yaw_rad = r.number(start["yaw_rad"], "start.yaw_rad");
  } else if (!root["generator"]) {
    r.fail("start", "is required");
  }

  if (const YAML::Node goals = root["goals_m"]) {
    if (!goals.IsSequence()) r.fail("goals_m", "must be a sequence of [x, y, z]");
    s.goals_m.clear();
    for (size_t i = 0; i < goals.size(); ++i) {
      s.goals_m.push_back(r.vector<3>(goals[i], indexed("goals_m", i)));
    }
  }

  if (const YAML::Node boxes = root["boxes"]) {
    if (!boxes.IsSequence()) r.fail("boxes", "must be a sequence");
    for (size_t i = 0; i < boxes.size(); ++i) {
      s.boxes.push_back(parse_box(r, boxes[i], indexed("boxes", i)));
    }
  }
  if (const YAML::Node cylinders = root["cylinders"]) {
    if (!cylinders.IsSequence()) r.fail("cylinders", "must be a sequence");
    for (size_t i = 0; i < cylinders.size(); ++i) {
      s.cylinders.push_back(parse_cylinder(r, cylinders[i], indexed("cylinders", i)));
    }
  }
  if (const YAML::Node appearing = root["appearing_boxes"]) {
    if (!appearing.IsSequence()) r.fail("appearing_boxes", "must be a sequence");
    for (size_t i = 0; i < appearing.size(); ++i) {
      const std::string path = indexed("appearing_boxes", i);
      YAML::Node shape = YAML::Clone(appearing[i]);
      if (!shape.IsMap() || !shape["at_s"]) r.fail(path, "needs at_s (when it appears) and a box");
      AppearingBox a;
      a.at_s = r.number(shape["at_s"], path + ".at_s");
      if (!(a.at_s >= 0.0)) r.fail(path + ".at_s", "must be >= 0 (simulated seconds)");
      shape.remove("at_s");
      a.box = parse_box(r, shape, path);
      s.appearing_boxes.push_back(a);
    }
  }
  validate(r, s);
  return s;
}

Scenario Scenario::at_time(double t_s) const {
  Scenario now = *this;
  now.appearing_boxes.clear();
  for (const AppearingBox& a : appearing_boxes) {
    if (a.at_s <= t_s) {
      now.boxes.push_back(a.box);
    } else {
      now.appearing_boxes.push_back(a);
    }
  }
  return now;
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open scenario file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_scenario(buffer.str(), path);
}

// ---------------------------------------------------------------------------------------------
// Random field
// ---------------------------------------------------------------------------------------------

Scenario generate_random_field(const RandomFieldOptions& o) {
  constexpr double kMinLowSide_m = 0.4;
  constexpr double kMaxLowSide_m = 1.2;
  constexpr double kMinTallRadius_m = 0.15;
  constexpr double kMaxTallRadius_m = 0.4;
  constexpr double kStartGoalInset_m = 1.0;  ///< start / goal distance from the x edges
  constexpr double kCeilingMargin_m = 0.5;   ///< ceiling above the tall obstacles
  constexpr double kMinCeiling_m = 3.0;
  constexpr int kMaxAttemptsPerObstacle = 1000;

  if (!(o.size_xy_m >= 2.0 * kStartGoalInset_m + 2.0 * kMaxLowSide_m) ||
      !std::isfinite(o.size_xy_m)) {
    throw std::invalid_argument("generate_random_field: size_xy_m must be >= 4.4 m");
  }
  if (o.low_obstacle_count < 0 || o.tall_obstacle_count < 0) {
    throw std::invalid_argument("generate_random_field: obstacle counts must be >= 0");
  }
  if (!(o.low_height_m > 0.0) || !(o.tall_height_m > 0.0) || !std::isfinite(o.low_height_m) ||
      !std::isfinite(o.tall_height_m)) {
    throw std::invalid_argument("generate_random_field: heights must be finite and > 0");
  }
  if (!(o.keep_clear_radius_m >= 0.0) || !std::isfinite(o.keep_clear_radius_m)) {
    throw std::invalid_argument("generate_random_field: keep_clear_radius_m must be >= 0");
  }

  const double size = o.size_xy_m;
  const double half = 0.5 * size;
  Scenario s;
  s.name = "random_field_seed_" + std::to_string(o.seed);
  s.description = "Seeded random field: " + std::to_string(o.low_obstacle_count) +
                  " low boxes (crawl around or fly over) and " +
                  std::to_string(o.tall_obstacle_count) + " tall cylinders.";
  s.bounds_min_m = Eigen::Vector3d(0.0, -half, 0.0);
  s.bounds_max_m =
      Eigen::Vector3d(size, half, std::max(kMinCeiling_m, o.tall_height_m + kCeilingMargin_m));
  s.start.position_m = Eigen::Vector3d(kStartGoalInset_m, 0.0, 0.0);
  s.start.yaw_rad = 0.0;
  s.goals_m = {Eigen::Vector3d(size - kStartGoalInset_m, 0.0, 0.0)};

  const Eigen::Vector2d start_xy = s.start.position_m.head<2>();
  const Eigen::Vector2d goal_xy = s.goals_m.front().head<2>();
  const auto clear_of_start_goal = [&](const auto& obstacle) {
    return footprint_distance(obstacle, start_xy) > o.keep_clear_radius_m &&
           footprint_distance(obstacle, goal_xy) > o.keep_clear_radius_m;
  };

  std::mt19937_64 rng(o.seed);
  for (int k = 0; k < o.low_obstacle_count; ++k) {
    for (int attempt = 0; attempt < kMaxAttemptsPerObstacle; ++attempt) {
      const double sx = uniform(rng, kMinLowSide_m, kMaxLowSide_m);
      const double sy = uniform(rng, kMinLowSide_m, kMaxLowSide_m);
      const double cx = uniform(rng, 0.5 * sx, size - 0.5 * sx);
      const double cy = uniform(rng, -half + 0.5 * sy, half - 0.5 * sy);
      BoxObstacle box;
      box.min_corner_m = Eigen::Vector3d(cx - 0.5 * sx, cy - 0.5 * sy, 0.0);
      box.max_corner_m = Eigen::Vector3d(cx + 0.5 * sx, cy + 0.5 * sy, o.low_height_m);
      if (clear_of_start_goal(box)) {
        s.boxes.push_back(box);
        break;
      }
    }
  }
  for (int k = 0; k < o.tall_obstacle_count; ++k) {
    for (int attempt = 0; attempt < kMaxAttemptsPerObstacle; ++attempt) {
      CylinderObstacle cyl;
      cyl.radius_m = uniform(rng, kMinTallRadius_m, kMaxTallRadius_m);
      cyl.center_xy_m = Eigen::Vector2d(uniform(rng, cyl.radius_m, size - cyl.radius_m),
                                        uniform(rng, -half + cyl.radius_m, half - cyl.radius_m));
      cyl.z_min_m = 0.0;
      cyl.z_max_m = o.tall_height_m;
      if (clear_of_start_goal(cyl)) {
        s.cylinders.push_back(cyl);
        break;
      }
    }
  }
  return s;
}

}  // namespace hyfcq
