// hybrid_planner: plans on PlanRequests from the latest map (Alg. 1 + B-spline optimization in
// hyfcq_hybrid_planner) and publishes the trajectory or a failure status with the reason. Re-plans
// when a new map makes the current trajectory collide. Thin glue: the ESDF comes from
// hyfcq_map, the algorithm from hyfcq_hybrid_planner.
#include <cmath>
#include <memory>
#include <optional>

#include "hyfcq/common/angles.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/map/esdf_map.hpp"
#include "hyfcq/map/occupancy_map.hpp"
#include "hyfcq/hybrid_planner/environment.hpp"
#include "hyfcq/hybrid_planner/hybrid_planner.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::hybrid_planner {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;

/// The mapper's ESDF seen through the planner's environment interface.
class EsdfEnvironment final : public hybrid_planner::EnvironmentQuery {
 public:
  explicit EsdfEnvironment(std::shared_ptr<const map::EsdfMap> esdf) : esdf_(std::move(esdf)) {}
  double distance_m(const Eigen::Vector3d& p) const override { return esdf_->distance(p); }
  double distance_and_gradient(const Eigen::Vector3d& p, Eigen::Vector3d& g) const override {
    return esdf_->distance_and_gradient(p, g);
  }
  bool is_occupied(const Eigen::Vector3d& p) const override { return esdf_->is_occupied(p); }
  bool inside(const Eigen::Vector3d& p) const override { return esdf_->inside(p); }
  Eigen::Vector3d bounds_min_m() const override { return esdf_->config().origin_m; }
  Eigen::Vector3d bounds_max_m() const override { return esdf_->config().origin_m + esdf_->config().size_m; }
  double resolution_m() const override { return esdf_->config().resolution_m; }
  double inflation_m() const override { return esdf_->config().robot_radius_m; }
  double truncation_m() const override { return esdf_->config().max_distance_m; }

 private:
  std::shared_ptr<const map::EsdfMap> esdf_;
};

class HybridPlannerComponent final : public rt::Component {
 public:
  explicit HybridPlannerComponent(rt::Node& node)
      : node_(node),
        variant_(node.params().declare_string("variant", "proposed",
                                              "proposed (crawl-limited, paper) or tabv (Zhang et al.)",
                                              {"proposed", "tabv"})),
        planner_(make_config(node, variant_)),
        robot_radius_m_(node.params().declare_double("robot_radius_m", 0.2, {0.0, 1.0}, "m",
                                                     "obstacle inflation for collision checks")),
        esdf_max_distance_m_(node.params().declare_double("esdf_max_distance_m", 2.0, {0.2, 10.0}, "m",
                                                          "ESDF truncation")),
        replan_check_period_s_(node.params().declare_double("replan_check_period_s", 0.5, {0.05, 10.0}, "s",
                                                            "how often the current trajectory is checked against the map")),
        extend_obstacles_upward_m_(declare_obstacle_extension(node.params())),
        traj_pub_(node.create_publisher(rt::topics::kTrajectory)),
        status_pub_(node.create_publisher(rt::topics::kPlannerStatus)),
        request_sub_(node.create_subscription(rt::topics::kPlanRequest,
                                              [this](const m::PlanRequest& r) { on_request(r); })),
        map_sub_(node.create_subscription(rt::topics::kMap, [this](const m::OccupancyMap& msg) { on_map(msg); })) {
    check_timer_ = node.create_timer(static_cast<int64_t>(replan_check_period_s_ * 1e9), [this] { check_current(); });
  }

 private:
  /// extend_obstacles_upward_m (see OccupancyMap::extend_obstacles_upward).
  static double declare_obstacle_extension(rt::Parameters& p) {
    double height_m = 0.0;
    p.bind("extend_obstacles_upward_m", height_m, {0.0, 5.0}, "m",
           "exploration: unknown space up to this above a seen obstacle counts as occupied, until "
           "a ray shows it free (0 = off: unknown is free)");
    return height_m;
  }
  static hybrid_planner::PlannerConfig make_config(rt::Node& node, const std::string& variant) {
    auto& p = node.params();
    hybrid_planner::PlannerConfig c;
    c.search.variant = variant == "tabv" ? hybrid_planner::PlannerVariant::kTabv : hybrid_planner::PlannerVariant::kHyfcq;
    p.bind("max_velocity_mps", c.search.max_velocity_mps, {0.1, 5.0}, "m/s", "v_max");
    p.bind("max_acceleration_mps2", c.search.max_acceleration_mps2, {0.1, 5.0}, "m/s^2",
           "a_max = u_max");
    p.bind("z_threshold_m", c.search.z_threshold_m, {0.05, 2.0}, "m",
           "ground/air height threshold (Alg. 1)");
    p.bind("input_resolution", c.search.input_resolution, {1, 10}, "",
           "r: input discretization steps");
    p.bind("alpha", c.search.min_forward_input_steps, {0, 10}, "",
           "alpha: min forward input u_x >= alpha/r u_max");
    p.bind("air_cost", c.search.air_cost, {0.0, 1e4}, "", "g_air per airborne node");
    p.bind("min_turning_radius_m", c.search.min_turning_radius_m, {0.0, 5.0}, "m",
           "R_min of the crawler");
    p.bind("max_expansions", c.search.max_expansions, {100, 10000000}, "",
           "deterministic search budget");
    p.bind("max_wall_time_s", c.search.max_wall_time_s, {0.0, 60.0}, "s",
           "optional wall-clock search budget; 0 = off (deterministic)");
    p.bind("clearance_m", c.optimizer.clearance_m, {0.0, 3.0}, "m", "optimizer clearance d0");
    // Ablation switches of our additions to the paper's planner (proposed only; default on).
    p.bind("crawl_limit_check", c.search.crawl_limit_check,
           "R_min check of every ground primitive and shot in the search (false: alpha alone)");
    p.bind("start_heading_term", c.optimizer.start_heading_term,
           "optimizer term pulling the ground start tangent onto the robot's yaw");
    p.bind("curvature_retry", c.optimizer.curvature_retry,
           "reject a trajectory over the crawl curvature (1 + tolerance) / R_min, so it is "
           "re-planned");
    return c;
  }

  /// Why a plan is made: an answer to a request, or the planner's own re-plan on a new map.
  enum class PlanCause { kRequest, kMapReplan };

  void publish_status(uint32_t request_id, uint8_t code, const std::string& reason,
                      double search_ms = 0, double opt_ms = 0,
                      PlanCause cause = PlanCause::kRequest) {
    m::PlannerStatus s;
    s.header().stamp_ns(node_.now_ns());
    s.request_id(request_id);
    s.status(code);
    s.reason(reason);
    s.search_time_ms(search_ms);
    s.optimization_time_ms(opt_ms);
    s.map_version(map_version_);
    s.map_stamp_ns(map_stamp_ns_);
    s.map_replan(cause == PlanCause::kMapReplan);
    status_pub_.publish(s);
    if (code != m::PLANNER_STATUS_SOLVED) node_.logger().warn("request {}: {}", request_id, reason);
  }

  void on_map(const m::OccupancyMap& msg) {
    if (msg.version() == map_version_ && esdf_) return;
    if (!is_finite(msg.bounds_min_m()) || !is_finite(msg.bounds_max_m()) || !(msg.resolution_m() > 0.0)) {
      ++rejected_maps_;
      node_.logger().warn("rejected a map with non-finite bounds or resolution");
      return;
    }
    try {
      map::OccupancyMapConfig oc;
      oc.resolution_m = msg.resolution_m();
      map::OccupancyMap occupancy(oc);
      occupancy.deserialize(std::vector<uint8_t>(msg.octomap_binary().begin(), msg.octomap_binary().end()),
                            "map version " + std::to_string(msg.version()));
      occupancy.extend_obstacles_upward(extend_obstacles_upward_m_);
      map::EsdfConfig ec;
      ec.origin_m = to_eigen(msg.bounds_min_m());
      ec.size_m = to_eigen(msg.bounds_max_m()) - ec.origin_m;
      ec.resolution_m = msg.resolution_m();
      ec.robot_radius_m = robot_radius_m_;
      ec.max_distance_m = esdf_max_distance_m_;
      auto esdf = std::make_shared<map::EsdfMap>(ec);
      esdf->build(occupancy);
      esdf_ = std::move(esdf);
      map_version_ = msg.version();
      map_stamp_ns_ = msg.header().stamp_ns();
      node_.logger().info("map version {} ({} occupied leaves, {} bytes)", msg.version(), msg.occupied_leaf_count(),
                          msg.octomap_binary().size());
      check_current();
    } catch (const std::exception& e) {
      ++rejected_maps_;
      node_.logger().error("rejected map version {}: {}", msg.version(), e.what());
    }
  }

  static bool finite(const m::PlanRequest& r) {
    return is_finite(r.start_position_m()) && is_finite(r.start_velocity_mps()) &&
           is_finite(r.start_acceleration_mps2()) && std::isfinite(r.start_yaw_rad()) && is_finite(r.goal_position_m());
  }

  void on_request(const m::PlanRequest& r) {
    if (!finite(r)) {
      publish_status(r.request_id(), m::PLANNER_STATUS_REJECTED, "plan request with NaN/inf values");
      return;
    }
    if (!esdf_) {
      publish_status(r.request_id(), m::PLANNER_STATUS_NO_MAP, "no map received yet");
      return;
    }
    last_request_ = r;
    plan(r, r.start_time_ns());
  }

  void plan(const m::PlanRequest& r, int64_t start_time_ns, PlanCause cause = PlanCause::kRequest) {
    hybrid_planner::StartState start;
    start.position_m = to_eigen(r.start_position_m());
    start.velocity_mps = to_eigen(r.start_velocity_mps());
    start.acceleration_mps2 = to_eigen(r.start_acceleration_mps2());
    start.yaw_rad = r.start_yaw_rad();
    const Eigen::Vector3d goal = to_eigen(r.goal_position_m());
    const EsdfEnvironment env(esdf_);
    const hybrid_planner::PlanResult result = planner_.plan(start, goal, env, start_time_ns);
    if (!result.ok()) {
      uint8_t code = m::PLANNER_STATUS_NO_PATH;
      switch (result.status) {
        case hybrid_planner::PlanStatus::kStartInvalid: code = m::PLANNER_STATUS_START_INVALID; break;
        case hybrid_planner::PlanStatus::kGoalInvalid: code = m::PLANNER_STATUS_GOAL_INVALID; break;
        case hybrid_planner::PlanStatus::kTimeout: code = m::PLANNER_STATUS_TIMEOUT; break;
        default: code = m::PLANNER_STATUS_NO_PATH; break;
      }
      publish_status(r.request_id(), code,
                     std::string(hybrid_planner::to_string(result.status)) + ": " + result.reason,
                     result.search_time_ms, result.optimize_time_ms, cause);
      return;
    }
    m::Trajectory msg = trajectory_to_msg(result.trajectory);
    msg.header().stamp_ns(node_.now_ns());
    msg.header().frame_id("world");
    msg.request_id(r.request_id());
    msg.trajectory_id(++trajectory_id_);
    msg.goal_position_m(r.goal_position_m());
    msg.search_time_ms(result.search_time_ms);
    msg.optimization_time_ms(result.optimize_time_ms);
    current_ = result.trajectory;
    traj_pub_.publish(msg);
    publish_status(r.request_id(), m::PLANNER_STATUS_SOLVED, "solved", result.search_time_ms,
                   result.optimize_time_ms, cause);
    node_.logger().info("request {}: trajectory {} ({:.1f} s, {} segments), search {:.1f} ms, optimization {:.1f} ms",
                        r.request_id(), trajectory_id_, result.trajectory.spline.duration_s(),
                        result.trajectory.spline.segment_count(), result.search_time_ms, result.optimize_time_ms);
  }

  /// Re-plans from the current reference state when a new map makes the rest of the current
  /// trajectory collide.
  void check_current() {
    if (!current_ || !esdf_ || !last_request_) return;
    const double t0 = (node_.now_ns() - current_->start_time_ns) / 1e9;
    const double duration = current_->spline.duration_s();
    if (t0 >= duration) return;
    const EsdfEnvironment env(esdf_);
    for (double t = std::max(0.0, t0); t <= duration; t += 0.02) {
      if (env.is_occupied(current_->spline.position(t))) {
        node_.logger().warn("map version {} makes the current trajectory collide at t = {:.2f} s: re-planning",
                            map_version_, t);
        const double lead_s = 0.2;
        const double ts = std::min(duration, std::max(0.0, t0) + lead_s);
        m::PlanRequest r = *last_request_;
        r.start_position_m(to_msg(current_->spline.position(ts)));
        r.start_velocity_mps(to_msg(current_->spline.velocity(ts)));
        r.start_acceleration_mps2(to_msg(current_->spline.acceleration(ts)));
        const Eigen::Vector3d v = current_->spline.velocity(ts);
        if (v.head<2>().norm() > 0.05) r.start_yaw_rad(std::atan2(v.y(), v.x()));
        current_.reset();
        plan(r, node_.now_ns() + static_cast<int64_t>(lead_s * 1e9), PlanCause::kMapReplan);
        return;
      }
    }
  }

  rt::Node& node_;
  std::string variant_;
  hybrid_planner::HybridPlanner planner_;
  double robot_radius_m_;
  double esdf_max_distance_m_;
  double replan_check_period_s_;
  double extend_obstacles_upward_m_;  ///< see the parameter (0 = off)
  int64_t map_stamp_ns_{0};           ///< header stamp of the map in esdf_
  std::shared_ptr<const map::EsdfMap> esdf_;
  uint64_t map_version_{0};
  uint64_t rejected_maps_{0};
  uint32_t trajectory_id_{0};
  std::optional<m::PlanRequest> last_request_;
  std::optional<HybridTrajectory> current_;
  rt::Publisher<m::Trajectory> traj_pub_;
  rt::Publisher<m::PlannerStatus> status_pub_;
  rt::SubscriptionPtr<m::PlanRequest> request_sub_;
  rt::SubscriptionPtr<m::OccupancyMap> map_sub_;
  rt::TimerHandle check_timer_;
};

}  // namespace hyfcq::hybrid_planner

HYFCQ_REGISTER_COMPONENT(hyfcq::hybrid_planner::HybridPlannerComponent, "hybrid_planner")
