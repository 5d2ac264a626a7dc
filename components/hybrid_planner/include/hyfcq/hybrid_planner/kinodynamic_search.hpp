#pragma once
/// @file Terrestrial-aerial kinodynamic search, Alg. 1 of "Trajectory Planning and Tracking of
/// Hybrid Flying-Crawling Quadrotors": Fast-Planner's hybrid A* with body-frame terrestrial
/// primitives (eq. 16), omnidirectional aerial primitives (eq. 17), an accumulating aerial cost
/// g_air and the crawl limit. The TAN baseline ("tabv") is selected by SearchConfig::variant.
/// Pure: no DDS, no clocks in the result (except the optional wall-time budget).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hyfcq/hybrid_planner/environment.hpp"
#include "hyfcq/hybrid_planner/obvp.hpp"
#include "hyfcq/hybrid_planner/planner_config.hpp"

namespace hyfcq::hybrid_planner {

/// Outcome of a search.
enum class SearchStatus : uint8_t {
  kSolved = 0,        ///< goal reached (ReachGoal or AnalyticExpand)
  kNoPath = 1,        ///< open set exhausted
  kStartInvalid = 2,  ///< start NaN, outside the map or in an (inflated) obstacle
  kGoalInvalid = 3,   ///< goal NaN, outside the map or in an (inflated) obstacle
  kTimeout = 4,       ///< expansion budget or wall-time budget exhausted
};
const char* to_string(SearchStatus status);

/// Robot state at the start of a plan (world frame).
struct StartState {
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  Eigen::Vector3d acceleration_mps2{Eigen::Vector3d::Zero()};
  double yaw_rad{0.0};
};

/// One motion primitive of the searched path: constant world-frame input for a duration.
struct PathPrimitive {
  Eigen::Vector3d start_position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d start_velocity_mps{Eigen::Vector3d::Zero()};
  Eigen::Vector3d input_mps2{Eigen::Vector3d::Zero()};
  double duration_s{0.0};
};

/// The searched path: primitives from the start, then optionally the analytic shot to the goal.
struct SearchPath {
  std::vector<PathPrimitive> primitives;
  std::optional<CubicShot> shot;
  double duration_s() const;
  /// Position/velocity/acceleration at path time t (clamped to [0, duration]).
  void state_at(double t_s, Eigen::Vector3d* p, Eigen::Vector3d* v, Eigen::Vector3d* a) const;
  bool empty() const { return primitives.empty() && !shot.has_value(); }
};

/// Result of KinodynamicHybridSearch::search().
struct SearchResult {
  SearchStatus status{SearchStatus::kNoPath};
  std::string reason;
  SearchPath path;
  int expansions{0};       ///< nodes popped from the open set
  int nodes_generated{0};  ///< nodes added to the open set
  bool reached_by_shot{false};
};

/// Crawl limit on a sampled ground motion: every chord of >= 2 cm may turn from the previous one
/// by at most (mean chord length)/R_min (against a known start tangent: chord/R_min), which also
/// forbids reversing. Samples at or above z_threshold are airborne and unconstrained; the first
/// ground chord after an airborne part is free. `heading_rad` is the start tangent, if known; the
/// direction of the last chord is written back to it.
bool crawl_limit_ok(const std::vector<Eigen::Vector3d>& samples, double z_threshold_m,
                    double min_turning_radius_m, std::optional<double>& heading_rad);

/// Alg. 1. Stateless between calls; search() is const and may run concurrently. search() is
/// the algorithm's loop; its steps (Initialize, ReachGoal, AnalyticExpand, Aerial/Terrestrial
/// Expand, Prune, CheckFeasible, RetrievePath) are methods of the private class Run.
class KinodynamicHybridSearch {
 public:
  /// @throws std::invalid_argument for an inconsistent config (r < 1, alpha outside [0, r], ...).
  explicit KinodynamicHybridSearch(const SearchConfig& config);

  SearchResult search(const StartState& start, const Eigen::Vector3d& goal_m,
                      const EnvironmentQuery& env) const;

  const SearchConfig& config() const { return config_; }

 private:
  class Run;  ///< one search() call and the steps of Alg. 1 (kinodynamic_search.cpp)

  SearchConfig config_;
  std::vector<Eigen::Vector3d> aerial_inputs_;       ///< world frame (eq. 17)
  std::vector<Eigen::Vector3d> terrestrial_inputs_;  ///< body frame (eq. 16), or world for kTabv
};

}  // namespace hyfcq::hybrid_planner
