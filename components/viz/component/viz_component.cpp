// viz: turns the project's state into Foxglove's schemas for the 3D panel (and recordings):
//   rt/viz/scene      foxglove::SceneUpdate    trajectory (line strip, green ground / blue air),
//                                              obstacles (cubes of occupied voxels), robot
//                                              (cube + heading arrow)
//   rt/viz/map_cloud  foxglove::PointCloud     occupied voxel centres, fields x,y,z float32
//   rt/viz/pose       foxglove::PoseInFrame    robot pose in the world frame
//   rt/viz/tf         foxglove::FrameTransform world -> base_link
// Inputs: trajectory, odometry (or sim_status ground truth with use_sim_truth), map (OctoMap
// binary, decoded with hyfcq_map's OccupancyMap). Rates are in the executor's time (simulated
// time under lockstep). The scene is incremental: the robot at scene_rate_hz; the trajectory
// and the obstacles only when they change, plus a full resend every scene_refresh_s (Foxglove
// keeps entities until replaced, so a viewer that joins or seeks late still gets them soon).
// Obstacles are the map's occupied voxels merged into a few boxes (hyfcq_viz): one
// generated CubePrimitive costs tens of microseconds to construct (fastddsgen's type-object
// registration runs in every constructor), so a cube per voxel made lockstep runs crawl.
// The map cloud is sent once per map version, at most at cloud_rate_hz.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hyfcq/common/component_params.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/map/occupancy_map.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"
#include "hyfcq/viz/voxel_boxes.hpp"

namespace hyfcq::viz {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;
namespace fg = ::foxglove;
namespace geom = ::foxglove_geom;

namespace {

constexpr uint32_t kLineStrip = 0;    // foxglove LineType LINE_STRIP
constexpr uint32_t kFloat32 = 7;      // foxglove NumericType FLOAT32
constexpr uint32_t kDeleteAll = 1;    // foxglove SceneEntityDeletionType ALL

// In-place setters: every generated foxglove constructor (copies and moves included) runs
// fastddsgen's type-object registration, so messages are filled where they live, never built
// from temporaries.

void set_time(geom::Time& t, int64_t ns) {
  if (ns < 0) ns = 0;
  t.sec(static_cast<uint32_t>(ns / 1000000000));
  t.nsec(static_cast<uint32_t>(ns % 1000000000));
}

void set_vec(geom::Vector3& v, double x, double y, double z) {
  v.x(x);
  v.y(y);
  v.z(z);
}

void set_quat(geom::Quaternion& out, const Eigen::Quaterniond& q) {
  out.x(q.x());
  out.y(q.y());
  out.z(q.z());
  out.w(q.w());
}

void set_pose(geom::Pose& out, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  set_vec(out.position(), p.x(), p.y(), p.z());
  set_quat(out.orientation(), q);
}

void set_color(geom::Color& c, double r, double g, double b, double a) {
  c.r(r);
  c.g(g);
  c.b(b);
  c.a(a);
}

/// The message in `slot` for refilling if nobody else holds it any more (in-process
/// subscribers share published messages), else a fresh one.
template <typename M>
std::shared_ptr<M> reusable(std::shared_ptr<M>& slot) {
  if (!slot || slot.use_count() > 1) slot = std::make_shared<M>();
  return slot;
}

}  // namespace

class Viz final : public rt::Component {
 public:
  explicit Viz(rt::Node& node)
      : node_(node),
        world_frame_(node.params().declare_string("world_frame", "world", "fixed frame id")),
        body_frame_(node.params().declare_string("body_frame", "base_link", "robot frame id")),
        use_sim_truth_(node.params().declare_bool(
            "use_sim_truth", false, "robot pose from sim_status ground truth instead of odometry")),
        scene_rate_hz_(node.params().declare_double("scene_rate_hz", 2.0, {0.1, 50.0}, "Hz",
                                                    "SceneUpdate rate (robot; the rest on change)")),
        scene_refresh_s_(node.params().declare_double(
            "scene_refresh_s", 5.0, {0.1, 3600.0}, "s", "trajectory + obstacles resent at least this often")),
        cloud_rate_hz_(node.params().declare_double(
            "cloud_rate_hz", 0.5, {0.01, 10.0}, "Hz", "map PointCloud at most this often, on a new map version")),
        pose_rate_hz_(node.params().declare_double("pose_rate_hz", 10.0, {0.1, 100.0}, "Hz",
                                                   "PoseInFrame + FrameTransform rate")),
        trajectory_samples_(node.params().declare_int(
            "trajectory_samples", 200, {2, 5000}, "", "points of the trajectory line strip")),
        max_obstacle_cubes_(node.params().declare_int(
            "max_obstacle_cubes", 3000, {0, 100000}, "",
            "obstacle boxes (merged voxels) in the scene, the largest kept beyond (0 = none)")),
        max_cloud_points_(node.params().declare_int("max_cloud_points", 200000, {1, 5000000}, "",
                                                    "points of the map cloud")),
        robot_size_m_(declare_vector3(node.params(), "robot_size_m",
                                      Eigen::Vector3d(0.4, 0.4, 0.15), {0.01, 10.0}, "m",
                                      "robot cube size x, y, z")),
        scene_pub_(node.create_publisher(rt::topics::kFoxgloveScene)),
        cloud_pub_(node.create_publisher(rt::topics::kFoxgloveMapCloud)),
        pose_pub_(node.create_publisher(rt::topics::kFoxglovePose)),
        tf_pub_(node.create_publisher(rt::topics::kFoxgloveTf)),
        trajectory_sub_(node.create_subscription(
            rt::topics::kTrajectory, [this](const m::Trajectory& t) { on_trajectory(t); })),
        map_sub_(node.create_subscription(rt::topics::kMap,
                                          [this](const m::OccupancyMap& msg) { on_map(msg); })) {
    if (use_sim_truth_) {
      sim_sub_ = node.create_subscription(rt::topics::kSimStatus, [this](const m::SimStatus& s) {
        set_robot(s.header().stamp_ns(), to_eigen(s.true_position_m()), to_eigen(s.true_orientation()));
      });
    } else {
      odom_sub_ = node.create_subscription(rt::topics::kOdometry, [this](const m::Odometry& o) {
        set_robot(o.header().stamp_ns(), to_eigen(o.position_m()), to_eigen(o.orientation()));
      });
    }
    scene_timer_ = node.create_timer(period_ns(scene_rate_hz_), [this] { publish_scene(); });
    cloud_timer_ = node.create_timer(period_ns(cloud_rate_hz_), [this] { publish_cloud(); });
    pose_timer_ = node.create_timer(period_ns(pose_rate_hz_), [this] { publish_pose(); });
  }

 private:
  struct Robot {
    int64_t stamp_ns{0};
    Eigen::Vector3d position{Eigen::Vector3d::Zero()};
    Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};
  };

  static int64_t period_ns(double hz) { return static_cast<int64_t>(std::llround(1e9 / hz)); }

  void set_robot(int64_t stamp_ns, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    if (!p.allFinite() || !q.coeffs().allFinite() || q.norm() < 1e-6) return;
    robot_ = Robot{stamp_ns, p, q.normalized()};
  }

  void on_trajectory(const m::Trajectory& msg) {
    try {
      const HybridTrajectory traj = trajectory_from_msg(msg);
      trajectory_points_.clear();
      trajectory_air_.clear();
      if (traj.spline.empty() || traj.spline.segment_count() <= 0) return;
      trajectory_dirty_ = true;
      const double duration = traj.spline.duration_s();
      const int n = static_cast<int>(trajectory_samples_);
      for (int i = 0; i < n; ++i) {
        const double t = duration * i / (n - 1);
        const Eigen::Vector3d p = traj.spline.position(t);
        if (!p.allFinite()) continue;
        trajectory_points_.push_back(p);
        trajectory_air_.push_back(traj.mode_at(t) == SegmentMode::kAir);
      }
    } catch (const std::exception& e) {
      node_.logger().warn("viz: trajectory {} ignored: {}", msg.trajectory_id(), e.what());
    }
  }

  void on_map(const m::OccupancyMap& msg) {
    if (have_map_ && msg.version() == map_version_) return;
    try {
      map::OccupancyMapConfig config;
      if (msg.resolution_m() > 0) config.resolution_m = msg.resolution_m();
      map::OccupancyMap occupancy(config);
      occupancy.deserialize(msg.octomap_binary(), "map topic");
      voxels_.clear();
      for (const auto& p : occupancy.occupied_voxel_centers()) voxels_.push_back(p.cast<double>());
      resolution_m_ = occupancy.resolution_m();
      boxes_ = largest_boxes(merge_voxels(voxels_, resolution_m_), static_cast<size_t>(max_obstacle_cubes_));
      map_version_ = msg.version();
      have_map_ = true;
      cloud_dirty_ = true;
      obstacles_dirty_ = true;
    } catch (const std::exception& e) {
      node_.logger().warn("viz: map version {} not decoded: {}", msg.version(), e.what());
    }
  }

  fg::SceneEntity& add_entity(fg::SceneUpdate& update, const std::string& id, int64_t stamp_ns) const {
    fg::SceneEntity& e = update.entities().emplace_back();
    set_time(e.timestamp(), stamp_ns);
    e.frame_id(world_frame_);
    e.id(id);
    e.frame_locked(false);
    return e;
  }

  /// Scene updates: a one-off DELETE_ALL first (drops what an earlier run left), then the
  /// static part (trajectory + obstacles) when it changes and again every scene_refresh_s (the
  /// same message object: nothing is rebuilt), and the robot at every call.
  void publish_scene() {
    const int64_t now = node_.now_ns();
    if (!scene_cleared_) {
      auto clear = std::make_shared<fg::SceneUpdate>();
      fg::SceneEntityDeletion& all = clear->deletions().emplace_back();
      set_time(all.timestamp(), now);
      all.type(kDeleteAll);
      scene_pub_.publish(std::shared_ptr<const fg::SceneUpdate>(std::move(clear)));
      scene_cleared_ = true;
    }
    const bool refresh_due = last_refresh_ns_ < 0 || now - last_refresh_ns_ >= static_cast<int64_t>(scene_refresh_s_ * 1e9);
    if (trajectory_dirty_ || obstacles_dirty_) {
      static_scene_ = build_static_scene(now);
      trajectory_dirty_ = obstacles_dirty_ = false;
      if (static_scene_) scene_pub_.publish(static_scene_);
      last_refresh_ns_ = now;
    } else if (static_scene_ && refresh_due) {
      scene_pub_.publish(static_scene_);
      last_refresh_ns_ = now;
    }
    if (!robot_) return;
    auto update = std::make_shared<fg::SceneUpdate>();
    fg::SceneEntity& e = add_entity(*update, "robot", robot_->stamp_ns);
    fg::CubePrimitive& body = e.cubes().emplace_back();
    set_pose(body.pose(), robot_->position, robot_->orientation);
    set_vec(body.size(), robot_size_m_[0], robot_size_m_[1], robot_size_m_[2]);
    set_color(body.color(), 0.9, 0.9, 0.1, 1.0);
    fg::ArrowPrimitive& heading = e.arrows().emplace_back();
    set_pose(heading.pose(), robot_->position, robot_->orientation);
    heading.shaft_length(0.4);
    heading.shaft_diameter(0.04);
    heading.head_length(0.12);
    heading.head_diameter(0.1);
    set_color(heading.color(), 1.0, 0.2, 0.2, 1.0);
    scene_pub_.publish(std::shared_ptr<const fg::SceneUpdate>(std::move(update)));
  }

  /// Trajectory line strip (green ground / blue air) and obstacle boxes; nullptr if neither.
  std::shared_ptr<const fg::SceneUpdate> build_static_scene(int64_t now) const {
    auto update = std::make_shared<fg::SceneUpdate>();
    update->entities().reserve(2);
    if (trajectory_points_.size() >= 2) {
      fg::SceneEntity& e = add_entity(*update, "trajectory", now);
      fg::LinePrimitive& line = e.lines().emplace_back();
      line.type(kLineStrip);
      set_pose(line.pose(), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
      line.thickness(0.04);
      line.scale_invariant(false);
      set_color(line.color(), 0.1, 0.8, 0.2, 1.0);
      line.points().resize(trajectory_points_.size());
      line.colors().resize(trajectory_points_.size());
      for (size_t i = 0; i < trajectory_points_.size(); ++i) {
        const auto& p = trajectory_points_[i];
        line.points()[i].x(p.x());
        line.points()[i].y(p.y());
        line.points()[i].z(p.z());
        if (trajectory_air_[i]) {
          set_color(line.colors()[i], 0.2, 0.4, 1.0, 1.0);
        } else {
          set_color(line.colors()[i], 0.1, 0.8, 0.2, 1.0);
        }
      }
    }
    if (have_map_ && !boxes_.empty()) {
      fg::SceneEntity& e = add_entity(*update, "obstacles", now);
      e.cubes().resize(boxes_.size());
      for (size_t i = 0; i < boxes_.size(); ++i) {
        fg::CubePrimitive& c = e.cubes()[i];
        set_pose(c.pose(), boxes_[i].center_m, Eigen::Quaterniond::Identity());
        set_vec(c.size(), boxes_[i].size_m.x(), boxes_[i].size_m.y(), boxes_[i].size_m.z());
        const double h = std::clamp(boxes_[i].center_m.z() / 2.0, 0.0, 1.0);
        set_color(c.color(), 0.8, 0.3 + 0.4 * h, 0.2, 0.8);
      }
    }
    if (update->entities().empty()) return nullptr;
    return update;
  }

  void publish_cloud() {
    if (!have_map_ || !cloud_dirty_) return;  // once per map version (latched topic)
    auto cloud = std::make_shared<fg::PointCloud>();
    set_time(cloud->timestamp(), node_.now_ns());
    cloud->frame_id(world_frame_);
    set_pose(cloud->pose(), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    cloud->point_stride(12);
    const char* names[3] = {"x", "y", "z"};
    cloud->fields().resize(3);
    for (uint32_t i = 0; i < 3; ++i) {
      cloud->fields()[i].name(names[i]);
      cloud->fields()[i].offset(4 * i);
      cloud->fields()[i].type(kFloat32);
    }
    const size_t n = std::min(voxels_.size(), static_cast<size_t>(max_cloud_points_));
    const size_t step = n == 0 ? 1 : (voxels_.size() + n - 1) / n;
    auto& data = cloud->data();
    data.reserve(n * 12);
    for (size_t i = 0; i < voxels_.size(); i += step) {
      const float xyz[3] = {static_cast<float>(voxels_[i].x()), static_cast<float>(voxels_[i].y()),
                            static_cast<float>(voxels_[i].z())};
      const auto* bytes = reinterpret_cast<const uint8_t*>(xyz);
      data.insert(data.end(), bytes, bytes + sizeof(xyz));
    }
    cloud_pub_.publish(std::shared_ptr<const fg::PointCloud>(std::move(cloud)));
    cloud_dirty_ = false;  // latched: late joiners get it from the writer
  }

  void publish_pose() {
    if (!robot_) return;
    auto p = reusable(pose_msg_);
    set_time(p->timestamp(), robot_->stamp_ns);
    p->frame_id(world_frame_);
    set_pose(p->pose(), robot_->position, robot_->orientation);
    pose_pub_.publish(std::shared_ptr<const fg::PoseInFrame>(p));
    auto tf = reusable(tf_msg_);
    set_time(tf->timestamp(), robot_->stamp_ns);
    tf->parent_frame_id(world_frame_);
    tf->child_frame_id(body_frame_);
    set_vec(tf->translation(), robot_->position.x(), robot_->position.y(), robot_->position.z());
    set_quat(tf->rotation(), robot_->orientation);
    tf_pub_.publish(std::shared_ptr<const fg::FrameTransform>(tf));
  }

  rt::Node& node_;
  std::string world_frame_;
  std::string body_frame_;
  bool use_sim_truth_;
  double scene_rate_hz_;
  double scene_refresh_s_;
  double cloud_rate_hz_;
  double pose_rate_hz_;
  int64_t trajectory_samples_;
  int64_t max_obstacle_cubes_;
  int64_t max_cloud_points_;
  Eigen::Vector3d robot_size_m_;

  std::optional<Robot> robot_;
  std::vector<Eigen::Vector3d> trajectory_points_;
  std::vector<bool> trajectory_air_;
  std::vector<Eigen::Vector3d> voxels_;
  std::vector<VoxelBox> boxes_;  ///< voxels_ merged, at most max_obstacle_cubes_
  double resolution_m_{0.1};
  uint64_t map_version_{0};
  bool have_map_{false};
  bool cloud_dirty_{false};
  bool obstacles_dirty_{false};
  bool trajectory_dirty_{false};
  bool scene_cleared_{false};
  int64_t last_refresh_ns_{-1};
  std::shared_ptr<const fg::SceneUpdate> static_scene_;  ///< trajectory + obstacles, resent as is
  std::shared_ptr<fg::PoseInFrame> pose_msg_;    ///< reused while no subscriber holds it
  std::shared_ptr<fg::FrameTransform> tf_msg_;

  rt::Publisher<fg::SceneUpdate> scene_pub_;
  rt::Publisher<fg::PointCloud> cloud_pub_;
  rt::Publisher<fg::PoseInFrame> pose_pub_;
  rt::Publisher<fg::FrameTransform> tf_pub_;
  rt::SubscriptionPtr<m::Trajectory> trajectory_sub_;
  rt::SubscriptionPtr<m::OccupancyMap> map_sub_;
  rt::SubscriptionPtr<m::Odometry> odom_sub_;
  rt::SubscriptionPtr<m::SimStatus> sim_sub_;
  rt::TimerHandle scene_timer_;
  rt::TimerHandle cloud_timer_;
  rt::TimerHandle pose_timer_;
};

}  // namespace hyfcq::viz

HYFCQ_REGISTER_COMPONENT(hyfcq::viz::Viz, "viz")
