#pragma once
/// @file Back end: gradient-based refinement of a uniform cubic B-spline (Fast-Planner / TAN
/// costs) with NLopt LD_LBFGS, followed by uniform time reallocation until the velocity and
/// acceleration limits hold. Ground control points keep z pinned to the ground; ground parts get
/// a curvature penalty (<= 1/R_min) and the start tangent is pulled onto the robot's yaw.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "hyfcq/common/bspline.hpp"
#include "hyfcq/hybrid_planner/environment.hpp"
#include "hyfcq/hybrid_planner/kinodynamic_search.hpp"
#include "hyfcq/hybrid_planner/planner_config.hpp"

namespace hyfcq::hybrid_planner {

/// What to optimize: an initial spline (from the searched path) and per-control-point modes.
struct OptimizationProblem {
  std::vector<Eigen::Vector3d> control_points;
  double knot_span_s{0.1};
  std::vector<bool> ground;  ///< per control point: z pinned to ground_height_m
  /// per control point: crawled (below z_threshold in the initial spline) -> curvature limit
  std::vector<bool> crawled;
  /// per control point: airborne in the searched path -> z stays >= z_threshold_m, so the
  /// optimizer cannot flatten a (low) flight into a ground segment with a crawl-infeasible turn
  std::vector<bool> airborne;
  double z_threshold_m{0.2};
  double ground_height_m{0.0};
  StartState start;          ///< the first 3 control points reproduce p, v, a exactly
  bool align_start_heading{false};
  Eigen::Vector3d end_position_m{Eigen::Vector3d::Zero()};  ///< last 3 control points: rest here
};

/// Outcome of BsplineOptimizer::optimize().
struct OptimizerResult {
  UniformBspline spline;
  int evaluations{0};
  int reallocations{0};     ///< time stretches applied
  bool limits_ok{false};    ///< control-point velocity/acceleration within limits * (1 + tol)
  double final_cost{0.0};
  double max_control_speed_mps{0.0};
  double max_control_acceleration_mps2{0.0};
};

/// Stateless; optimize() is const.
class BsplineOptimizer {
 public:
  BsplineOptimizer(const OptimizerConfig& config, const SearchConfig& limits);

  /// @param clearance_scale multiplies the clearance weight (safety retries).
  OptimizerResult optimize(const OptimizationProblem& problem, const EnvironmentQuery& env,
                           double clearance_scale = 1.0) const;

  /// The total cost at control points q with knot span dt and its gradient with respect to every
  /// control point (fixed ones included); exposed for gradient checks.
  double cost(const OptimizationProblem& problem, const EnvironmentQuery& env,
              const std::vector<Eigen::Vector3d>& q, double dt,
              std::vector<Eigen::Vector3d>* gradient, double clearance_scale = 1.0) const;

  /// Sets control points 0..2 so the spline starts at (p, v, a) with knot span dt.
  static void set_start_control_points(const StartState& start, double dt,
                                       std::vector<Eigen::Vector3d>& q);

 private:
  OptimizerConfig config_;
  SearchConfig limits_;
};

}  // namespace hyfcq::hybrid_planner
