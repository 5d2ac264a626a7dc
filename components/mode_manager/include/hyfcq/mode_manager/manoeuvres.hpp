#pragma once
/// @file Pure geometry of the mode manager's own manoeuvres (no DDS, no clock):
///  - the crawler's turn-around: a forward-only path of curvature ≤ 1/R_min (straight, then one
///    arc of radius R_min) after which a goal that was behind the robot, or inside one of its
///    turning circles, lies straight ahead at a reachable distance;
///  - a 3-D polyline (the way back along the flown breadcrumbs to a safe landing spot);
///  - a rest-to-rest trapezoidal speed profile to time either of them.
///
/// Why a turn-around: the crawler cannot pivot (|yaw rate| ≤ speed / R_min) and the planner's
/// ground search only drives forward, so a ground goal a few decimetres behind the robot has no
/// feasible ground plan. A forward loop of radius R_min turns the robot until the goal is ahead.
#include <Eigen/Core>
#include <optional>
#include <vector>

namespace hyfcq::mode_manager {

/// Planar pose: position [m] and heading [rad] (world frame, x-y plane).
struct Pose2d {
  Eigen::Vector2d position_m{Eigen::Vector2d::Zero()};
  double yaw_rad{0.0};
};

/// Rest-to-rest trapezoidal (or triangular) speed profile over length_m.
struct SpeedProfile {
  double length_m{0.0};
  double max_speed_mps{0.3};
  double max_acceleration_mps2{0.5};

  double duration_s() const;
  /// Distance travelled at time t [s] (clamped to [0, duration]) [m].
  double distance_at(double t_s) const;
  /// Speed at time t [s] (0 before the start and after the end) [m/s].
  double speed_at(double t_s) const;
};

struct TurnAroundConfig {
  double radius_m{0.5};  ///< loop radius = the planner's min_turning_radius_m (R_min) [m]
  /// After the manoeuvre the goal is straight ahead at least this far away, so that the
  /// planner's forward search can reach it [m].
  double min_goal_distance_m{0.8};
  /// A goal behind the robot (|bearing| > 90°) closer than this needs a turn-around [m].
  double trigger_distance_m{1.0};
};

/// Straight segment of straight_m, then an arc of arc_rad (radius radius_m) turning left
/// (direction +1) or right (-1). All forward; curvature 0 then 1/radius_m.
struct TurnAroundPath {
  Pose2d start;
  int direction{1};
  double radius_m{0.5};
  double straight_m{0.0};
  double arc_rad{0.0};
  double goal_distance_m{0.0};  ///< straight-line distance to the goal at the end [m]

  double length_m() const { return straight_m + radius_m * arc_rad; }
  /// Pose after s metres along the path (s clamped to [0, length]).
  Pose2d pose_at(double s_m) const;
  /// Signed curvature at s (+ left) [1/m].
  double curvature_at(double s_m) const;
  Pose2d end() const { return pose_at(length_m()); }
  /// Points every spacing_m (both ends included).
  std::vector<Eigen::Vector2d> sample(double spacing_m) const;
};

/// True if a forward-only crawler at `pose` cannot head for the goal: it is behind the robot
/// (|bearing| > 90°) within trigger_distance_m, or inside one of the two turning circles.
bool goal_needs_turn_around(const Pose2d& pose, const Eigen::Vector2d& goal_m,
                            const TurnAroundConfig& config);

/// The two turn-arounds (left and right loop), shortest first. Each ends facing the goal
/// (bearing 0) with the goal at least min_goal_distance_m ahead.
std::vector<TurnAroundPath> turn_around_candidates(const Pose2d& pose,
                                                   const Eigen::Vector2d& goal_m,
                                                   const TurnAroundConfig& config);

/// The final approach to a goal a short way ahead: the one forward arc tangent to the robot's
/// heading that ends on the goal (radius d / (2 |sin β|) for distance d at bearing β; a
/// straight for β = 0). Used when the planner cannot fit a ground trajectory to a goal this
/// close (a B-spline over a few centimetres breaks the crawl limit). nullopt when the goal is
/// farther than max_distance_m, not ahead (|β| ≥ 90°), or the arc would be tighter than
/// min_radius_m (the goal is inside a turning circle: a turn-around is needed instead).
std::optional<TurnAroundPath> final_approach_path(const Pose2d& pose, const Eigen::Vector2d& goal_m,
                                                  double min_radius_m, double max_distance_m);

/// Polyline through 3-D points, sampled by arc length.
class Polyline {
 public:
  explicit Polyline(std::vector<Eigen::Vector3d> points);
  double length_m() const { return cumulative_m_.empty() ? 0.0 : cumulative_m_.back(); }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  /// Point s metres along the polyline (clamped).
  Eigen::Vector3d point_at(double s_m) const;
  /// Unit direction of the segment at s (zero for a single point).
  Eigen::Vector3d direction_at(double s_m) const;

 private:
  size_t segment_at(double s_m) const;
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> cumulative_m_;
};

}  // namespace hyfcq::mode_manager
