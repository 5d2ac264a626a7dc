#pragma once
/// @file The planner's only view of the world (OMPL-style): a narrow, const, thread-safe query
/// interface, plus an analytic implementation (boxes and vertical cylinders) for tests,
/// benchmarks and scenario-driven simulation. The mapper's ESDF implements the same interface.
/// No DDS headers.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hyfcq/common/scenario.hpp"

namespace hyfcq::hybrid_planner {

/// Read-only environment queried by the search and the optimizer. The planner never sees the map
/// type. All methods are const and must be safe to call concurrently from several threads.
/// Frame: world (z up, ground plane z = 0). The ground plane itself is never an obstacle.
class EnvironmentQuery {
 public:
  virtual ~EnvironmentQuery() = default;

  /// Signed distance [m] from p to the nearest obstacle surface, not inflated (negative inside an
  /// obstacle). Values above truncation_m() may be clamped to truncation_m().
  virtual double distance_m(const Eigen::Vector3d& p_m) const = 0;
  /// Same as distance_m(); also writes the gradient of the distance (unit length where defined,
  /// zero where clamped) to `gradient`.
  virtual double distance_and_gradient(const Eigen::Vector3d& p_m,
                                       Eigen::Vector3d& gradient) const = 0;
  /// True if p is outside the map or closer than the inflation radius to an obstacle
  /// (i.e. the occupancy is already inflated by the robot radius).
  virtual bool is_occupied(const Eigen::Vector3d& p_m) const = 0;
  /// True if p lies inside the map bounds (inclusive).
  virtual bool inside(const Eigen::Vector3d& p_m) const = 0;
  virtual Eigen::Vector3d bounds_min_m() const = 0;
  virtual Eigen::Vector3d bounds_max_m() const = 0;
  /// Map resolution [m] (voxel edge); the search samples primitives finer than this.
  virtual double resolution_m() const = 0;
  /// Inflation radius [m] used by is_occupied().
  virtual double inflation_m() const = 0;
  /// Distances beyond this [m] may be clamped.
  virtual double truncation_m() const = 0;
};

/// Parameters of the analytic environment.
struct AnalyticEnvironmentConfig {
  Eigen::Vector3d bounds_min_m{-10.0, -10.0, 0.0};
  Eigen::Vector3d bounds_max_m{10.0, 10.0, 3.0};
  double inflation_m{0.2};     ///< robot radius used by is_occupied()
  double resolution_m{0.1};    ///< reported resolution (nominal voxel size)
  double truncation_m{1.5};    ///< distance clamp; also the broad-phase reach
  double bucket_size_m{0.5};   ///< xy cell size of the broad-phase grid
};

/// Exact signed distances to a list of axis-aligned boxes and vertical cylinders. Outside the
/// bounds every point is occupied; the ground plane z <= 0 is not an obstacle. An xy bucket grid
/// restricts each query to the obstacles within truncation_m of the cell.
class AnalyticBoxEnvironment : public EnvironmentQuery {
 public:
  /// @throws std::invalid_argument for empty/inverted bounds, negative inflation, non-finite
  /// or inverted obstacles.
  AnalyticBoxEnvironment(std::vector<BoxObstacle> boxes, const AnalyticEnvironmentConfig& config,
                         std::vector<CylinderObstacle> cylinders = {});

  double distance_m(const Eigen::Vector3d& p_m) const override;
  double distance_and_gradient(const Eigen::Vector3d& p_m,
                               Eigen::Vector3d& gradient) const override;
  bool is_occupied(const Eigen::Vector3d& p_m) const override;
  bool inside(const Eigen::Vector3d& p_m) const override;
  Eigen::Vector3d bounds_min_m() const override { return config_.bounds_min_m; }
  Eigen::Vector3d bounds_max_m() const override { return config_.bounds_max_m; }
  double resolution_m() const override { return config_.resolution_m; }
  double inflation_m() const override { return config_.inflation_m; }
  double truncation_m() const override { return config_.truncation_m; }

  const std::vector<BoxObstacle>& boxes() const { return boxes_; }
  const std::vector<CylinderObstacle>& cylinders() const { return cylinders_; }

 private:
  /// Obstacle ids (boxes first, then cylinders offset by boxes_.size()) relevant near p.
  const std::vector<int32_t>& candidates(const Eigen::Vector3d& p_m) const;
  double obstacle_distance(int32_t id, const Eigen::Vector3d& p_m, Eigen::Vector3d* gradient) const;

  AnalyticEnvironmentConfig config_;
  std::vector<BoxObstacle> boxes_;
  std::vector<CylinderObstacle> cylinders_;
  int bucket_nx_{0};
  int bucket_ny_{0};
  std::vector<std::vector<int32_t>> buckets_;
  std::vector<int32_t> all_ids_;
};

/// Adapter: the analytic environment built from a scenario's boxes, cylinders and bounds.
class ScenarioEnvironment : public AnalyticBoxEnvironment {
 public:
  /// @param inflation_m robot radius [m]; @param resolution_m nominal voxel size [m].
  ScenarioEnvironment(const Scenario& scenario, double inflation_m, double resolution_m = 0.1);
};

}  // namespace hyfcq::hybrid_planner
