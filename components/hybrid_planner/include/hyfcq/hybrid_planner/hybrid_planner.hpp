#pragma once
/// @file Facade: kinodynamic terrestrial-aerial search (Alg. 1) -> B-spline fit -> LBFGS
/// refinement -> time reallocation -> validation, returning a HybridTrajectory. Deterministic:
/// the same inputs give bit-identical control points (wall-clock budgets are off by default).
#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "hyfcq/common/bspline.hpp"
#include "hyfcq/hybrid_planner/bspline_optimizer.hpp"
#include "hyfcq/hybrid_planner/environment.hpp"
#include "hyfcq/hybrid_planner/kinodynamic_search.hpp"
#include "hyfcq/hybrid_planner/planner_config.hpp"
#include "hyfcq/hybrid_planner/trajectory_checks.hpp"

namespace hyfcq::hybrid_planner {

/// Outcome of HybridPlanner::plan(): the search statuses plus back-end failure.
enum class PlanStatus : uint8_t {
  kSolved = 0,
  kNoPath = 1,
  kStartInvalid = 2,
  kGoalInvalid = 3,
  kTimeout = 4,
  kOptimizationFailed = 5,  ///< result collides, violates v/a limits or (kHyfcq) the crawl limit
};
const char* to_string(PlanStatus status);

/// Everything a caller (the DDS component, tests, the benchmark) needs from one query.
struct PlanResult {
  PlanStatus status{PlanStatus::kNoPath};
  SearchStatus search_status{SearchStatus::kNoPath};
  std::string reason;
  HybridTrajectory trajectory;  ///< valid when status == kSolved
  SearchPath path;              ///< the searched path (front end output)
  int expansions{0};
  int nodes_generated{0};
  int optimizer_evaluations{0};
  int reallocations{0};
  int safety_retries{0};
  double search_time_ms{0.0};
  double optimize_time_ms{0.0};
  double total_time_ms{0.0};
  TrajectoryMetrics metrics;  ///< of the returned trajectory (validation_step_m sampling)

  bool ok() const { return status == PlanStatus::kSolved; }
};

/// A start below z_threshold is a crawler on the ground: its velocity and acceleration are
/// projected on its heading (no lateral or backward motion, no vertical), and its height is
/// lifted to the ground (odometry noise can put it slightly below the map).
StartState project_ground_start(const StartState& start, const SearchConfig& config,
                                double ground_height_m);

/// The hybrid planner. plan() is const and keeps no state between calls.
class HybridPlanner {
 public:
  /// @throws std::invalid_argument for an inconsistent configuration.
  explicit HybridPlanner(const PlannerConfig& config = {});

  /// Plans from `start` to `goal_m` (world frame; a goal below z_threshold is a ground goal).
  /// `start_time_ns` becomes trajectory.start_time_ns.
  PlanResult plan(const StartState& start, const Eigen::Vector3d& goal_m,
                  const EnvironmentQuery& env, int64_t start_time_ns) const;

  const PlannerConfig& config() const { return config_; }

  /// The initial back-end problem built from a searched path (exposed for tests).
  OptimizationProblem make_problem(const SearchPath& path, const StartState& start,
                                   const Eigen::Vector3d& goal_m) const;

 private:
  PlannerConfig config_;
  KinodynamicHybridSearch search_;
  BsplineOptimizer optimizer_;
};

}  // namespace hyfcq::hybrid_planner
