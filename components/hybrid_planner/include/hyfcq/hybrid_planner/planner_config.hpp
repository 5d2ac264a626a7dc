#pragma once
/// @file Configuration of the hybrid planner: front end (kinodynamic search, Alg. 1) and back end
/// (B-spline optimization). Defaults follow the HyFCQ paper (v_max 1.0 m/s, a_max 0.8 m/s^2) and
/// Fast-Planner / TAN (rho 10, 0.1 m resolution, LBFGS with 300 evaluations).
#include <cstdint>

namespace hyfcq::hybrid_planner {

/// Which search front end runs.
enum class PlannerVariant : uint8_t {
  kHyfcq = 0,  ///< the paper: body-frame terrestrial primitives + crawl limit, accumulating g_air
  kTabv = 1,   ///< Zhang et al.'s TAN baseline: omnidirectional ground inputs, TAN height penalty
};

/// Front end (kinodynamic terrestrial-aerial search).
struct SearchConfig {
  PlannerVariant variant{PlannerVariant::kHyfcq};
  double max_velocity_mps{1.0};        ///< v_max, norm limit
  double max_acceleration_mps2{0.8};   ///< u_max and a_max (norm limit)
  double velocity_margin_mps{0.05};    ///< tolerance on v_max (start states slightly over it)
  double z_threshold_m{0.2};           ///< a node is airborne when z >= this (Alg. 1)
  int input_resolution{2};             ///< r: each input axis is discretized in steps u_max/r
  int min_forward_input_steps{1};      ///< alpha in [0, r]: u_x >= alpha/r * u_max (eq. 16)
  /// true: the literal set u_x in {alpha/r..1}*u_max for every ground node. false (default):
  /// u_x in {-1..1}*u_max filtered by a body-frame forward displacement of at least the one
  /// alpha/r*u_max gives from rest -- identical at rest, and lets moving nodes cruise or brake.
  bool literal_forward_inputs{false};
  double primitive_duration_s{0.8};    ///< tau of every primitive
  double time_weight{10.0};            ///< rho in the edge cost (|u|^2 + rho) * tau
  double air_cost{20.0};               ///< g_air added for every airborne node (accumulates)
  /// Extension (not in Alg. 1): cost of each take-off or landing edge, standing for the morph
  /// time; without it the search "hops" (take off, turn in the air, land) to dodge the crawl
  /// limit, which the back end cannot represent. 0 gives Alg. 1 exactly.
  double transition_cost{100.0};
  /// Heuristic extension (kHyfcq, ground goal): once per query the goal's ground-connected
  /// component is flooded on a 0.2 m grid (stopping as soon as it reaches the start: then the
  /// term is off). A ground node outside it must still take off with a primitive, so it gets
  /// weight * (transition_cost + air_cost) * ramp added to its heuristic -- never more than it
  /// must pay. ramp is 1 within cut_off_full_m of the goal's component (flight distance) and
  /// falls linearly to 0 over cut_off_ramp_m beyond, so take-off is free in f only near the
  /// obstacle that forces it (no early take-off over a block that can be driven around) and the
  /// search no longer fills the ground in front of a wall. 0 gives the plain weighted J*.
  double ground_connectivity_weight{1.0};
  double cut_off_full_m{2.0};
  double cut_off_ramp_m{2.0};
  double heuristic_weight{5.0};        ///< f = g + w * J*(T*) (Fast-Planner's effective ~10)
  double min_time_speed_fraction{0.5}; ///< T >= |dp| / (fraction * v_max) in heuristic and shot
  double min_turning_radius_m{0.5};    ///< R_min of the crawler (crawl limit)
  /// Extension (kHyfcq; ablation switch): the R_min check of CheckFeasible / AnalyticExpand
  /// (crawl_limit_ok on every ground primitive and shot). false: alpha alone limits the turn.
  bool crawl_limit_check{true};
  double resolution_m{0.1};            ///< voxel size of the node hash
  int yaw_bin_count{8};                ///< yaw bins of ground nodes in the prune key
  double collision_step_m{0.1};        ///< max spacing of collision samples along a primitive
  /// Primitives and shots keep this much distance beyond the inflation radius (slack for the
  /// back end, which may cut corners between control points). Start and goal need only be free.
  double clearance_margin_m{0.05};
  double goal_tolerance_m{0.1};        ///< ReachGoal radius
  double shot_trigger_distance_m{4.0}; ///< AnalyticExpand only for nodes this close to the goal
  int max_expansions{30000};           ///< deterministic budget (expanded nodes)
  double max_wall_time_s{0.0};         ///< optional wall-clock budget, 0 disables
  // TAN's flying penalty (variant kTabv only): P(z) = cost * z / barrier + base, not accumulated.
  double tan_flying_cost{20.0};
  double tan_flying_cost_base{10.0};
  double tan_barrier_max_m{2.0};
};

/// Back end (uniform cubic B-spline, NLopt LD_LBFGS, time reallocation).
struct OptimizerConfig {
  double control_point_distance_m{0.3};  ///< knot span = this / v_max
  int min_segments{8};
  double smoothness_weight{10.0};        ///< jerk finite differences
  double clearance_weight{5.0};
  double clearance_m{0.45};              ///< d0: penalize ESDF distance below this
  double feasibility_weight{10.0};       ///< v/a over the limits (normalized)
  double feasibility_margin{0.95};       ///< optimize against limit * margin
  double endpoint_weight{0.01};          ///< used only when fix_end_control_points is false
  bool fix_end_control_points{true};
  double curvature_weight{10.0};         ///< ground control polygon curvature over 1/R_min
  double curvature_margin{0.85};         ///< kappa_max = margin / R_min
  double start_heading_weight{20.0};     ///< ground start tangent along the robot's yaw
  /// Extension (kHyfcq, ground start; ablation switch): the start-heading term above.
  bool start_heading_term{true};
  int max_evaluations{300};
  double max_wall_time_s{0.0};           ///< NLopt maxtime, 0 disables (keeps determinism)
  int max_reallocation_iterations{4};
  double limit_tolerance{0.03};          ///< relative tolerance on v/a after reallocation
  double curvature_tolerance{0.15};      ///< kHyfcq result: ground curvature <= (1 + tol) / R_min
  /// Extension (kHyfcq; ablation switch): reject a result over that curvature (kOptimizationFailed,
  /// so the mode manager re-plans: the curvature retry). false: accept it.
  bool curvature_retry{true};
  int max_safety_retries{2};             ///< re-optimize with more clearance weight on collision
  double validation_step_m{0.01};        ///< spacing of the final collision check
};

/// Both halves.
struct PlannerConfig {
  SearchConfig search;
  OptimizerConfig optimizer;
};

}  // namespace hyfcq::hybrid_planner
