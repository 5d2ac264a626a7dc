#include "hyfcq/hybrid_planner/hybrid_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/enum_names.hpp"

namespace hyfcq::hybrid_planner {
namespace {

constexpr double kGroundHeightM = 0.0;
constexpr double kClearanceRetryScale = 3.0;
constexpr double kEmptyPathS = 1e-6;
constexpr double kGroundPinFraction = 0.5;

PlanStatus from_search(SearchStatus s) {
  switch (s) {
    case SearchStatus::kSolved: return PlanStatus::kSolved;
    case SearchStatus::kNoPath: return PlanStatus::kNoPath;
    case SearchStatus::kStartInvalid: return PlanStatus::kStartInvalid;
    case SearchStatus::kGoalInvalid: return PlanStatus::kGoalInvalid;
    case SearchStatus::kTimeout: return PlanStatus::kTimeout;
  }
  return PlanStatus::kNoPath;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

const char* to_string(PlanStatus status) {
  static constexpr std::array kNames{"solved",       "no_path", "start_invalid",
                                     "goal_invalid", "timeout", "optimization_failed"};
  return enum_name<PlanStatus::kOptimizationFailed>(status, kNames, "unknown");
}

HybridPlanner::HybridPlanner(const PlannerConfig& config)
    : config_(config), search_(config.search), optimizer_(config.optimizer, config.search) {
  const auto& o = config_.optimizer;
  if (!(o.control_point_distance_m > 0.0) || o.min_segments < 4 || o.max_evaluations < 1 ||
      !(o.validation_step_m > 0.0) || o.max_reallocation_iterations < 0 ||
      !(o.feasibility_margin > 0.0) || !(o.curvature_margin > 0.0)) {
    throw std::invalid_argument("OptimizerConfig: a step, count or margin is not positive");
  }
}

OptimizationProblem HybridPlanner::make_problem(const SearchPath& path, const StartState& start,
                                                const Eigen::Vector3d& goal) const {
  const auto& s = config_.search;
  const auto& o = config_.optimizer;
  OptimizationProblem problem;
  problem.start = start;
  problem.end_position_m = goal;
  problem.ground_height_m = kGroundHeightM;
  problem.align_start_heading = s.variant == PlannerVariant::kHyfcq && o.start_heading_term &&
                                start.position_m.z() < s.z_threshold_m;
  const double duration = path.duration_s();
  const double target_span = o.control_point_distance_m / s.max_velocity_mps;
  const int segments = std::max(o.min_segments, static_cast<int>(std::floor(duration / target_span)));
  const double dt = duration > kEmptyPathS ? duration / segments : target_span;
  std::vector<Eigen::Vector3d> points;
  std::vector<bool> sample_ground;
  for (int k = 0; k <= segments; ++k) {
    Eigen::Vector3d p = start.position_m;
    if (duration > kEmptyPathS) path.state_at(dt * k, &p, nullptr, nullptr);
    if (k == segments) p = goal;
    // Samples near the ground are pinned to it (TAN); climbing samples below z_threshold stay
    // free so the take-off ramp does not become a step.
    const bool ground = p.z() < kGroundPinFraction * s.z_threshold_m;
    if (ground && k > 0) p.z() = kGroundHeightM;
    points.push_back(p);
    sample_ground.push_back(ground);
  }
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const UniformBspline fitted =
      UniformBspline::fit(points, dt, start.velocity_mps, zero, start.acceleration_mps2, zero);
  problem.control_points = fitted.control_points();
  problem.knot_span_s = dt;
  const int n = static_cast<int>(problem.control_points.size());
  problem.ground.resize(n);
  problem.crawled.resize(n);
  problem.airborne.resize(n);
  problem.z_threshold_m = s.z_threshold_m;
  for (int i = 0; i < n; ++i) {
    const int sample = std::clamp(i - 1, 0, static_cast<int>(points.size()) - 1);
    problem.ground[i] = sample_ground[sample];
    problem.crawled[i] = points[sample].z() < s.z_threshold_m;
    problem.airborne[i] = !problem.crawled[i];
  }
  return problem;
}

StartState project_ground_start(const StartState& start, const SearchConfig& config,
                                double ground_height_m) {
  if (!(start.position_m.z() < config.z_threshold_m)) return start;
  StartState s = start;
  // A crawler on the ground moves only along its heading: lateral and vertical velocity in
  // the estimate are slip and noise. Keep the forward part (never backwards), drop the rest.
  const Eigen::Vector3d heading(std::cos(start.yaw_rad), std::sin(start.yaw_rad), 0.0);
  const double forward_mps = std::max(0.0, start.velocity_mps.dot(heading));
  s.velocity_mps = forward_mps * heading;
  s.acceleration_mps2 = start.acceleration_mps2.dot(heading) * heading;
  s.position_m.z() = std::max(start.position_m.z(), ground_height_m);
  return s;
}

PlanResult HybridPlanner::plan(const StartState& raw_start, const Eigen::Vector3d& goal,
                               const EnvironmentQuery& env, int64_t start_time_ns) const {
  const auto t0 = std::chrono::steady_clock::now();
  const StartState start = project_ground_start(raw_start, config_.search, env.bounds_min_m().z());
  PlanResult result;
  SearchResult search = search_.search(start, goal, env);
  result.search_time_ms = ms_since(t0);
  result.search_status = search.status;
  result.expansions = search.expansions;
  result.nodes_generated = search.nodes_generated;
  result.reason = search.reason;
  if (search.status != SearchStatus::kSolved) {
    result.status = from_search(search.status);
    result.total_time_ms = ms_since(t0);
    return result;
  }
  result.path = std::move(search.path);

  const auto t1 = std::chrono::steady_clock::now();
  const OptimizationProblem problem = make_problem(result.path, start, goal);
  const double step = config_.optimizer.validation_step_m;
  HybridTrajectory trajectory;
  trajectory.start_time_ns = start_time_ns;
  trajectory.z_threshold_m = config_.search.z_threshold_m;
  double clearance_scale = 1.0;
  OptimizerResult optimized;
  for (int attempt = 0;; ++attempt) {
    optimized = optimizer_.optimize(problem, env, clearance_scale);
    result.optimizer_evaluations += optimized.evaluations;
    result.reallocations += optimized.reallocations;
    trajectory.spline = optimized.spline;
    trajectory.classify_segments();
    result.metrics = evaluate_trajectory(trajectory, env, step);
    if (result.metrics.collision_free || attempt >= config_.optimizer.max_safety_retries) break;
    clearance_scale *= kClearanceRetryScale;
    ++result.safety_retries;
  }
  result.optimize_time_ms = ms_since(t1);
  result.trajectory = std::move(trajectory);
  result.total_time_ms = ms_since(t0);
  if (!result.metrics.collision_free) {
    result.status = PlanStatus::kOptimizationFailed;
    result.reason = "optimized trajectory collides at t = " +
                    std::to_string(result.metrics.first_collision_time_s) + " s";
  } else if (!optimized.limits_ok) {
    result.status = PlanStatus::kOptimizationFailed;
    result.reason = "velocity/acceleration limits not met after time reallocation (v " +
                    std::to_string(optimized.max_control_speed_mps) + " m/s, a " +
                    std::to_string(optimized.max_control_acceleration_mps2) + " m/s^2)";
  } else if (config_.search.variant == PlannerVariant::kHyfcq && config_.optimizer.curvature_retry &&
             result.metrics.max_ground_curvature_1pm >
                 (1.0 + config_.optimizer.curvature_tolerance) /
                     config_.search.min_turning_radius_m) {
    result.status = PlanStatus::kOptimizationFailed;
    result.reason = "ground part violates the crawl limit (curvature " +
                    std::to_string(result.metrics.max_ground_curvature_1pm) + " 1/m)";
  } else {
    result.status = PlanStatus::kSolved;
    result.reason = search.reason;
  }
  return result;
}

}  // namespace hyfcq::hybrid_planner
