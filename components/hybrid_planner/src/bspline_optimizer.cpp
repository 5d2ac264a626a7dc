#include "hyfcq/hybrid_planner/bspline_optimizer.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hyfcq::hybrid_planner {
namespace {

constexpr int kFixedControlPoints = 3;  ///< start (and end) control points fixed by the state
constexpr double kXtolRel = 1e-5;
constexpr double kMinSegmentM = 1e-3;   ///< curvature: skip degenerate control-polygon legs
constexpr double kMaxStretchPerIteration = 1.5;
constexpr double kStretchSlack = 0.01;

/// Everything the NLopt callback needs.
struct CostContext {
  const OptimizerConfig* config{nullptr};
  const EnvironmentQuery* env{nullptr};
  const OptimizationProblem* problem{nullptr};
  double dt{0.1};
  double v_limit{1.0};
  double a_limit{1.0};
  double kappa_max{2.0};
  double clearance_weight{1.0};
  std::vector<Eigen::Vector3d> q;         ///< full control points (fixed + variables)
  std::vector<Eigen::Vector3d> gradient;  ///< d cost / d q
  std::vector<std::pair<int, int>> variables;  ///< (control point, axis) per variable
  int first_free{0};
  int end_free{0};  ///< one past the last free control point
  int evaluations{0};
  double best_cost{std::numeric_limits<double>::infinity()};
  std::vector<double> best_x;
};

/// 2-D turning angle between legs a and b and its gradients.
double turn_angle(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Eigen::Vector2d* da,
                  Eigen::Vector2d* db) {
  const double cross = a.x() * b.y() - a.y() * b.x();
  const double dot = a.dot(b);
  const double theta = std::atan2(cross, dot);
  const double denom = cross * cross + dot * dot;
  const double sign = theta >= 0.0 ? 1.0 : -1.0;
  // d theta = (dot * d cross - cross * d dot) / (cross^2 + dot^2)
  *da = sign * (dot * Eigen::Vector2d(b.y(), -b.x()) - cross * b) / denom;
  *db = sign * (dot * Eigen::Vector2d(-a.y(), a.x()) - cross * a) / denom;
  return std::abs(theta);
}

double evaluate_cost(CostContext& ctx) {
  const auto& cfg = *ctx.config;
  const auto& prob = *ctx.problem;
  auto& q = ctx.q;
  auto& g = ctx.gradient;
  const int n = static_cast<int>(q.size());
  for (auto& gi : g) gi.setZero();
  double cost = 0.0;

  // Smoothness: jerk finite differences.
  for (int i = 0; i + 3 < n; ++i) {
    const Eigen::Vector3d jerk = q[i + 3] - 3.0 * q[i + 2] + 3.0 * q[i + 1] - q[i];
    cost += cfg.smoothness_weight * jerk.squaredNorm();
    const Eigen::Vector3d gj = 2.0 * cfg.smoothness_weight * jerk;
    g[i + 3] += gj;
    g[i + 2] -= 3.0 * gj;
    g[i + 1] += 3.0 * gj;
    g[i] -= gj;
  }
  // Clearance: ESDF distance below d0.
  Eigen::Vector3d grad;
  for (int i = ctx.first_free; i < ctx.end_free; ++i) {
    const double d = ctx.env->distance_and_gradient(q[i], grad);
    if (d < cfg.clearance_m) {
      const double e = d - cfg.clearance_m;
      cost += ctx.clearance_weight * e * e;
      g[i] += 2.0 * ctx.clearance_weight * e * grad;
    }
  }
  // Feasibility: velocity and acceleration control points over the limit, squared excess
  // normalized by the limit (quadratic, so large initial violations stay well conditioned).
  const double dt = ctx.dt;
  for (int i = 0; i + 1 < n; ++i) {
    const Eigen::Vector3d v = (q[i + 1] - q[i]) / dt;
    const double speed = v.norm();
    const double excess = (speed - ctx.v_limit) / ctx.v_limit;
    if (excess > 0.0) {
      cost += cfg.feasibility_weight * excess * excess;
      const Eigen::Vector3d gv =
          cfg.feasibility_weight * 2.0 * excess / ctx.v_limit * (v / speed) / dt;
      g[i + 1] += gv;
      g[i] -= gv;
    }
  }
  for (int i = 0; i + 2 < n; ++i) {
    const Eigen::Vector3d a = (q[i + 2] - 2.0 * q[i + 1] + q[i]) / (dt * dt);
    const double norm = a.norm();
    const double excess = (norm - ctx.a_limit) / ctx.a_limit;
    if (excess > 0.0) {
      cost += cfg.feasibility_weight * excess * excess;
      const Eigen::Vector3d ga =
          cfg.feasibility_weight * 2.0 * excess / ctx.a_limit * (a / norm) / (dt * dt);
      g[i + 2] += ga;
      g[i + 1] -= 2.0 * ga;
      g[i] += ga;
    }
  }
  // End point (only when the last control points are free).
  if (!cfg.fix_end_control_points) {
    const Eigen::Vector3d e = (q[n - 3] + 4.0 * q[n - 2] + q[n - 1]) / 6.0 - prob.end_position_m;
    cost += cfg.endpoint_weight * e.squaredNorm();
    const Eigen::Vector3d ge = 2.0 * cfg.endpoint_weight * e / 6.0;
    g[n - 3] += ge;
    g[n - 2] += 4.0 * ge;
    g[n - 1] += ge;
  }
  // Ground: curvature of the control polygon <= kappa_max.
  for (int i = 0; i + 2 < n; ++i) {
    // Every leg pair touching the ground, including the ramps to and from the air (they are
    // still driven up to z_threshold).
    if (!(prob.ground[i] || prob.ground[i + 1] || prob.ground[i + 2] || prob.crawled[i + 1])) {
      continue;
    }
    const Eigen::Vector2d a = (q[i + 1] - q[i]).head<2>();
    const Eigen::Vector2d b = (q[i + 2] - q[i + 1]).head<2>();
    const double la = a.norm();
    const double lb = b.norm();
    if (la < kMinSegmentM || lb < kMinSegmentM) continue;
    Eigen::Vector2d dth_a;
    Eigen::Vector2d dth_b;
    const double theta = turn_angle(a, b, &dth_a, &dth_b);
    const double len = 0.5 * (la + lb);
    const double kappa = theta / len;
    if (kappa <= ctx.kappa_max) continue;
    const double e = kappa - ctx.kappa_max;
    cost += cfg.curvature_weight * e * e;
    const double w = 2.0 * cfg.curvature_weight * e;
    const Eigen::Vector2d dk_a = dth_a / len - theta / (len * len) * 0.5 * a / la;
    const Eigen::Vector2d dk_b = dth_b / len - theta / (len * len) * 0.5 * b / lb;
    g[i].head<2>() -= w * dk_a;
    g[i + 1].head<2>() += w * (dk_a - dk_b);
    g[i + 2].head<2>() += w * dk_b;
  }
  // Start tangent along the robot's yaw (first free leg: no lateral, no backward motion).
  if (prob.align_start_heading && ctx.first_free < n) {
    const int i = ctx.first_free;
    const Eigen::Vector2d fwd(std::cos(prob.start.yaw_rad), std::sin(prob.start.yaw_rad));
    const Eigen::Vector2d lat(-fwd.y(), fwd.x());
    const Eigen::Vector2d d = (q[i] - q[i - 1]).head<2>();
    const double e_lat = lat.dot(d);
    const double e_back = std::min(0.0, fwd.dot(d));
    cost += cfg.start_heading_weight * (e_lat * e_lat + e_back * e_back);
    g[i].head<2>() += 2.0 * cfg.start_heading_weight * (e_lat * lat + e_back * fwd);
  }
  return cost;
}

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  auto& ctx = *static_cast<CostContext*>(data);
  for (unsigned k = 0; k < n; ++k) ctx.q[ctx.variables[k].first][ctx.variables[k].second] = x[k];
  const double cost = evaluate_cost(ctx);
  ++ctx.evaluations;
  if (grad != nullptr) {
    for (unsigned k = 0; k < n; ++k) grad[k] = ctx.gradient[ctx.variables[k].first][ctx.variables[k].second];
  }
  if (cost < ctx.best_cost && std::isfinite(cost)) {
    ctx.best_cost = cost;
    ctx.best_x.assign(x, x + n);
  }
  return cost;
}

void control_limits(const std::vector<Eigen::Vector3d>& q, double dt, double* v_max, double* a_max) {
  *v_max = 0.0;
  *a_max = 0.0;
  for (size_t i = 0; i + 1 < q.size(); ++i) *v_max = std::max(*v_max, (q[i + 1] - q[i]).norm() / dt);
  for (size_t i = 0; i + 2 < q.size(); ++i) {
    *a_max = std::max(*a_max, (q[i + 2] - 2.0 * q[i + 1] + q[i]).norm() / (dt * dt));
  }
}

}  // namespace

BsplineOptimizer::BsplineOptimizer(const OptimizerConfig& config, const SearchConfig& limits)
    : config_(config), limits_(limits) {}

double BsplineOptimizer::cost(const OptimizationProblem& problem, const EnvironmentQuery& env,
                              const std::vector<Eigen::Vector3d>& q, double dt,
                              std::vector<Eigen::Vector3d>* gradient,
                              double clearance_scale) const {
  CostContext ctx;
  ctx.config = &config_;
  ctx.env = &env;
  ctx.problem = &problem;
  ctx.dt = dt;
  ctx.v_limit = limits_.max_velocity_mps * config_.feasibility_margin;
  ctx.a_limit = limits_.max_acceleration_mps2 * config_.feasibility_margin;
  ctx.kappa_max = config_.curvature_margin / limits_.min_turning_radius_m;
  ctx.clearance_weight = config_.clearance_weight * clearance_scale;
  ctx.q = q;
  const int n = static_cast<int>(q.size());
  ctx.gradient.assign(n, Eigen::Vector3d::Zero());
  ctx.first_free = kFixedControlPoints;
  ctx.end_free = config_.fix_end_control_points ? n - kFixedControlPoints : n;
  const double value = evaluate_cost(ctx);
  if (gradient != nullptr) *gradient = ctx.gradient;
  return value;
}

void BsplineOptimizer::set_start_control_points(const StartState& start, double dt,
                                                std::vector<Eigen::Vector3d>& q) {
  // p(0) = (q0 + 4 q1 + q2)/6, v(0) = (q2 - q0)/(2 dt), a(0) = (q0 - 2 q1 + q2)/dt^2.
  const Eigen::Vector3d q1 = start.position_m - start.acceleration_mps2 * dt * dt / 6.0;
  q[0] = q1 + 0.5 * start.acceleration_mps2 * dt * dt - start.velocity_mps * dt;
  q[1] = q1;
  q[2] = q1 + 0.5 * start.acceleration_mps2 * dt * dt + start.velocity_mps * dt;
}

OptimizerResult BsplineOptimizer::optimize(const OptimizationProblem& problem,
                                           const EnvironmentQuery& env,
                                           double clearance_scale) const {
  CostContext ctx;
  ctx.config = &config_;
  ctx.env = &env;
  ctx.problem = &problem;
  ctx.dt = problem.knot_span_s;
  ctx.v_limit = limits_.max_velocity_mps * config_.feasibility_margin;
  ctx.a_limit = limits_.max_acceleration_mps2 * config_.feasibility_margin;
  ctx.kappa_max = config_.curvature_margin / limits_.min_turning_radius_m;
  ctx.clearance_weight = config_.clearance_weight * clearance_scale;
  ctx.q = problem.control_points;
  const int n = static_cast<int>(ctx.q.size());
  ctx.gradient.assign(n, Eigen::Vector3d::Zero());
  ctx.first_free = kFixedControlPoints;
  ctx.end_free = config_.fix_end_control_points ? n - kFixedControlPoints : n;
  for (int i = 0; i < n; ++i) {
    if (problem.ground[i]) ctx.q[i].z() = problem.ground_height_m;
  }
  if (config_.fix_end_control_points) {
    for (int i = n - kFixedControlPoints; i < n; ++i) ctx.q[i] = problem.end_position_m;
  }
  for (int i = ctx.first_free; i < ctx.end_free; ++i) {
    ctx.variables.emplace_back(i, 0);
    ctx.variables.emplace_back(i, 1);
    if (!problem.ground[i]) ctx.variables.emplace_back(i, 2);
  }

  OptimizerResult result;
  const double v_lim = limits_.max_velocity_mps;
  const double a_lim = limits_.max_acceleration_mps2;
  const double tol = 1.0 + config_.limit_tolerance;
  for (int iteration = 0;; ++iteration) {
    set_start_control_points(problem.start, ctx.dt, ctx.q);
    if (!ctx.variables.empty()) {
      std::vector<double> x(ctx.variables.size());
      for (size_t k = 0; k < x.size(); ++k) x[k] = ctx.q[ctx.variables[k].first][ctx.variables[k].second];
      ctx.best_cost = std::numeric_limits<double>::infinity();
      ctx.best_x = x;
      nlopt_opt opt = nlopt_create(NLOPT_LD_LBFGS, static_cast<unsigned>(x.size()));
      nlopt_set_min_objective(opt, nlopt_objective, &ctx);
      // Control points stay inside the map and airborne ones above the ground (bound
      // constraints, so the convex hull and thus the whole spline does too).
      const Eigen::Vector3d lo = env.bounds_min_m();
      const Eigen::Vector3d hi = env.bounds_max_m();
      std::vector<double> lower(x.size());
      std::vector<double> upper(x.size());
      for (size_t k = 0; k < x.size(); ++k) {
        const int axis = ctx.variables[k].second;
        const int point = ctx.variables[k].first;
        const double floor_m = problem.airborne[point]
                                   ? std::max(problem.ground_height_m, problem.z_threshold_m)
                                   : problem.ground_height_m;
        lower[k] = axis == 2 ? std::max(lo.z(), floor_m) : lo[axis];
        upper[k] = std::max(hi[axis], lower[k]);
        x[k] = std::clamp(x[k], lower[k], upper[k]);
      }
      nlopt_set_lower_bounds(opt, lower.data());
      nlopt_set_upper_bounds(opt, upper.data());
      nlopt_set_maxeval(opt, config_.max_evaluations);
      nlopt_set_xtol_rel(opt, kXtolRel);
      if (config_.max_wall_time_s > 0.0) nlopt_set_maxtime(opt, config_.max_wall_time_s);
      double final_cost = 0.0;
      const nlopt_result code = nlopt_optimize(opt, x.data(), &final_cost);  // keep the best x
      (void)code;
      nlopt_destroy(opt);
      for (size_t k = 0; k < x.size(); ++k) {
        ctx.q[ctx.variables[k].first][ctx.variables[k].second] = ctx.best_x[k];
      }
      result.final_cost = ctx.best_cost;
    }
    double v_max = 0.0;
    double a_max = 0.0;
    control_limits(ctx.q, ctx.dt, &v_max, &a_max);
    const double ratio = std::max(v_max / v_lim, std::sqrt(a_max / a_lim));
    const bool feasible = v_max <= v_lim * tol && a_max <= a_lim * tol;
    if (feasible || iteration >= config_.max_reallocation_iterations) break;
    // Time reallocation: stretch the (uniform) knot span and re-optimize from the stretched
    // geometry; the start control points are recomputed for the new span.
    ctx.dt *= std::min(ratio + kStretchSlack, kMaxStretchPerIteration);
    ++result.reallocations;
  }
  // Last resort: a pure time stretch (geometry kept, start control points recomputed).
  for (int extra = 0; extra < config_.max_reallocation_iterations; ++extra) {
    double v_max = 0.0;
    double a_max = 0.0;
    control_limits(ctx.q, ctx.dt, &v_max, &a_max);
    const double ratio = std::max(v_max / v_lim, std::sqrt(a_max / a_lim));
    if (v_max <= v_lim * tol && a_max <= a_lim * tol) break;
    ctx.dt *= std::min(ratio + kStretchSlack, kMaxStretchPerIteration);
    set_start_control_points(problem.start, ctx.dt, ctx.q);
    ++result.reallocations;
  }
  control_limits(ctx.q, ctx.dt, &result.max_control_speed_mps, &result.max_control_acceleration_mps2);
  result.limits_ok = result.max_control_speed_mps <= v_lim * tol &&
                     result.max_control_acceleration_mps2 <= a_lim * tol;
  result.evaluations = ctx.evaluations;
  result.spline = UniformBspline(ctx.q, ctx.dt);
  return result;
}

}  // namespace hyfcq::hybrid_planner
