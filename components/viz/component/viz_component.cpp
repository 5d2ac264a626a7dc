// viz: turns the project's state into Foxglove's schemas for the 3D panel (and recordings):
//   rt/viz/scene      foxglove::SceneUpdate    trajectory (line strip, green ground / blue air),
//                                              obstacles (cubes of occupied voxels), robot
//                                              (cube + heading arrow)
//   rt/viz/map_cloud  foxglove::PointCloud     occupied voxel centres, fields x,y,z float32
//   rt/viz/pose       foxglove::PoseInFrame    robot pose in the world frame
//   rt/viz/tf         foxglove::FrameTransform world -> base_link
// Inputs: trajectory, odometry (or sim_status ground truth with use_sim_truth), map (OctoMap
// binary, decoded with hyfcq_map's OccupancyMap). Everything is published from timers at low
// rates; the cloud and the obstacle cubes are rebuilt only when the map version changes.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/map/occupancy_map.hpp"
#include "hyfcq/runtime/component.hpp"

namespace hyfcq::viz {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;
namespace fg = ::foxglove;
namespace geom = ::foxglove_geom;

namespace {

constexpr uint32_t kLineStrip = 0;    // foxglove LineType LINE_STRIP
constexpr uint32_t kFloat32 = 7;      // foxglove NumericType FLOAT32
constexpr uint32_t kDeleteAll = 1;    // foxglove SceneEntityDeletionType ALL

geom::Time to_time(int64_t ns) {
  geom::Time t;
  if (ns < 0) ns = 0;
  t.sec(static_cast<uint32_t>(ns / 1000000000));
  t.nsec(static_cast<uint32_t>(ns % 1000000000));
  return t;
}

geom::Vector3 vec(double x, double y, double z) {
  geom::Vector3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

geom::Quaternion quat(const Eigen::Quaterniond& q) {
  geom::Quaternion out;
  out.x(q.x());
  out.y(q.y());
  out.z(q.z());
  out.w(q.w());
  return out;
}

geom::Pose pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  geom::Pose out;
  out.position(vec(p.x(), p.y(), p.z()));
  out.orientation(quat(q));
  return out;
}

geom::Color color(double r, double g, double b, double a) {
  geom::Color c;
  c.r(r);
  c.g(g);
  c.b(b);
  c.a(a);
  return c;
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
                                                    "SceneUpdate rate")),
        cloud_rate_hz_(node.params().declare_double(
            "cloud_rate_hz", 0.5, {0.01, 10.0}, "Hz", "map PointCloud rate (latest map)")),
        pose_rate_hz_(node.params().declare_double("pose_rate_hz", 10.0, {0.1, 100.0}, "Hz",
                                                   "PoseInFrame + FrameTransform rate")),
        trajectory_samples_(node.params().declare_int(
            "trajectory_samples", 200, {2, 5000}, "", "points of the trajectory line strip")),
        max_obstacle_cubes_(node.params().declare_int(
            "max_obstacle_cubes", 3000, {0, 100000}, "", "obstacle cubes in the scene (0 = none)")),
        max_cloud_points_(node.params().declare_int("max_cloud_points", 200000, {1, 5000000}, "",
                                                    "points of the map cloud")),
        robot_size_m_(node.params().declare_doubles("robot_size_m", {0.4, 0.4, 0.15}, {0.01, 10.0},
                                                    "m", "robot cube size x, y, z")),
        scene_pub_(node.create_publisher(rt::topics::kFoxgloveScene)),
        cloud_pub_(node.create_publisher(rt::topics::kFoxgloveMapCloud)),
        pose_pub_(node.create_publisher(rt::topics::kFoxglovePose)),
        tf_pub_(node.create_publisher(rt::topics::kFoxgloveTf)),
        trajectory_sub_(node.create_subscription(
            rt::topics::kTrajectory, [this](const m::Trajectory& t) { on_trajectory(t); })),
        map_sub_(node.create_subscription(rt::topics::kMap,
                                          [this](const m::OccupancyMap& msg) { on_map(msg); })) {
    if (robot_size_m_.size() != 3) throw std::runtime_error("viz: robot_size_m needs 3 values");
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
      map_version_ = msg.version();
      have_map_ = true;
      cloud_dirty_ = true;
    } catch (const std::exception& e) {
      node_.logger().warn("viz: map version {} not decoded: {}", msg.version(), e.what());
    }
  }

  fg::SceneEntity entity(const std::string& id, int64_t stamp_ns) const {
    fg::SceneEntity e;
    e.timestamp(to_time(stamp_ns));
    e.frame_id(world_frame_);
    e.id(id);
    e.frame_locked(false);
    return e;
  }

  void publish_scene() {
    const int64_t now = node_.now_ns();
    fg::SceneUpdate update;
    if (!scene_cleared_) {  // first update: drop whatever an earlier run left on the topic
      fg::SceneEntityDeletion all;
      all.timestamp(to_time(now));
      all.type(kDeleteAll);
      update.deletions().push_back(all);
      scene_cleared_ = true;
    }
    if (trajectory_points_.size() >= 2) {
      fg::SceneEntity e = entity("trajectory", now);
      fg::LinePrimitive line;
      line.type(kLineStrip);
      line.pose(pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()));
      line.thickness(0.04);
      line.scale_invariant(false);
      line.color(color(0.1, 0.8, 0.2, 1.0));
      for (size_t i = 0; i < trajectory_points_.size(); ++i) {
        const auto& p = trajectory_points_[i];
        geom::Point3 q;
        q.x(p.x());
        q.y(p.y());
        q.z(p.z());
        line.points().push_back(q);
        line.colors().push_back(trajectory_air_[i] ? color(0.2, 0.4, 1.0, 1.0) : color(0.1, 0.8, 0.2, 1.0));
      }
      e.lines().push_back(std::move(line));
      update.entities().push_back(std::move(e));
    }
    if (have_map_ && max_obstacle_cubes_ > 0 && !voxels_.empty()) {
      fg::SceneEntity e = entity("obstacles", now);
      const size_t n = std::min(voxels_.size(), static_cast<size_t>(max_obstacle_cubes_));
      const size_t step = (voxels_.size() + n - 1) / n;
      e.cubes().reserve(n);
      for (size_t i = 0; i < voxels_.size(); i += step) {
        fg::CubePrimitive c;
        c.pose(pose(voxels_[i], Eigen::Quaterniond::Identity()));
        c.size(vec(resolution_m_, resolution_m_, resolution_m_));
        const double h = std::clamp(voxels_[i].z() / 2.0, 0.0, 1.0);
        c.color(color(0.8, 0.3 + 0.4 * h, 0.2, 0.8));
        e.cubes().push_back(std::move(c));
      }
      update.entities().push_back(std::move(e));
    }
    if (robot_) {
      fg::SceneEntity e = entity("robot", robot_->stamp_ns);
      fg::CubePrimitive body;
      body.pose(pose(robot_->position, robot_->orientation));
      body.size(vec(robot_size_m_[0], robot_size_m_[1], robot_size_m_[2]));
      body.color(color(0.9, 0.9, 0.1, 1.0));
      e.cubes().push_back(std::move(body));
      fg::ArrowPrimitive heading;
      heading.pose(pose(robot_->position, robot_->orientation));
      heading.shaft_length(0.4);
      heading.shaft_diameter(0.04);
      heading.head_length(0.12);
      heading.head_diameter(0.1);
      heading.color(color(1.0, 0.2, 0.2, 1.0));
      e.arrows().push_back(std::move(heading));
      update.entities().push_back(std::move(e));
    }
    if (update.entities().empty() && update.deletions().empty()) return;
    scene_pub_.publish(update);
  }

  void publish_cloud() {
    if (!have_map_ || !cloud_dirty_) return;
    fg::PointCloud cloud;
    cloud.timestamp(to_time(node_.now_ns()));
    cloud.frame_id(world_frame_);
    cloud.pose(pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()));
    cloud.point_stride(12);
    const char* names[3] = {"x", "y", "z"};
    for (uint32_t i = 0; i < 3; ++i) {
      fg::PackedElementField f;
      f.name(names[i]);
      f.offset(4 * i);
      f.type(kFloat32);
      cloud.fields().push_back(f);
    }
    const size_t n = std::min(voxels_.size(), static_cast<size_t>(max_cloud_points_));
    const size_t step = n == 0 ? 1 : (voxels_.size() + n - 1) / n;
    auto& data = cloud.data();
    data.reserve(n * 12);
    for (size_t i = 0; i < voxels_.size(); i += step) {
      const float xyz[3] = {static_cast<float>(voxels_[i].x()), static_cast<float>(voxels_[i].y()),
                            static_cast<float>(voxels_[i].z())};
      const auto* bytes = reinterpret_cast<const uint8_t*>(xyz);
      data.insert(data.end(), bytes, bytes + sizeof(xyz));
    }
    cloud_pub_.publish(cloud);
    cloud_dirty_ = false;  // latched: late joiners get it from the writer
  }

  void publish_pose() {
    if (!robot_) return;
    fg::PoseInFrame p;
    p.timestamp(to_time(robot_->stamp_ns));
    p.frame_id(world_frame_);
    p.pose(pose(robot_->position, robot_->orientation));
    pose_pub_.publish(p);
    fg::FrameTransform tf;
    tf.timestamp(to_time(robot_->stamp_ns));
    tf.parent_frame_id(world_frame_);
    tf.child_frame_id(body_frame_);
    tf.translation(vec(robot_->position.x(), robot_->position.y(), robot_->position.z()));
    tf.rotation(quat(robot_->orientation));
    tf_pub_.publish(tf);
  }

  rt::Node& node_;
  std::string world_frame_;
  std::string body_frame_;
  bool use_sim_truth_;
  double scene_rate_hz_;
  double cloud_rate_hz_;
  double pose_rate_hz_;
  int64_t trajectory_samples_;
  int64_t max_obstacle_cubes_;
  int64_t max_cloud_points_;
  std::vector<double> robot_size_m_;

  std::optional<Robot> robot_;
  std::vector<Eigen::Vector3d> trajectory_points_;
  std::vector<bool> trajectory_air_;
  std::vector<Eigen::Vector3d> voxels_;
  double resolution_m_{0.1};
  uint64_t map_version_{0};
  bool have_map_{false};
  bool cloud_dirty_{false};
  bool scene_cleared_{false};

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
