// Bus test of the viz component: viz + a scripted feeder (map, trajectory, odometry) + a
// collector of the four Foxglove topics, in a lockstep container inside a private network
// namespace (NETNS). Each received message is serialized again with its generated type and
// decoded by hyfcq_introspection from the embedded IDL (what the recorder stores as schema).
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "embedded_idl.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/introspection/introspection.hpp"
#include "hyfcq/map/occupancy_map.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/topics/topics.hpp"
#include "support/bus_component.hpp"

namespace hyfcq {
namespace {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;
namespace fg = ::foxglove;
namespace in = hyfcq::introspection;

struct Seen {
  std::vector<fg::SceneUpdate> scenes;
  std::vector<fg::PointCloud> clouds;
  std::vector<fg::PoseInFrame> poses;
  std::vector<fg::FrameTransform> tfs;
};
Seen g;

map::PointList obstacle_points() {
  map::PointList pts;  // a 1 m x 0.2 m x 1 m wall at x = 2
  for (float y = -0.5f; y <= 0.5f; y += 0.1f) {
    for (float z = 0.05f; z <= 1.0f; z += 0.1f) pts.emplace_back(2.0f, y, z);
  }
  return pts;
}

/// Publishes a map (once, latched), a trajectory (once) and odometry at 50 Hz.
class Feeder final : public testing::BusComponent {
 public:
  explicit Feeder(rt::Node& node) : BusComponent(node) {
    advertise(rt::topics::kMap, rt::topics::kTrajectory, rt::topics::kOdometry);
    every(20 * rt::kNsPerMs, [this] { tick(); });
  }

 private:
  void tick() {
    const int64_t now = now_ns();
    if (!sent_) {
      map::OccupancyMapConfig cfg;
      cfg.resolution_m = 0.1;
      map::OccupancyMap occ(cfg);
      occ.insert_obstacles(obstacle_points());
      m::OccupancyMap msg;
      msg.header().stamp_ns(now);
      msg.header().frame_id("world");
      msg.version(1);
      msg.resolution_m(0.1);
      msg.occupied_leaf_count(static_cast<uint32_t>(occ.occupied_leaf_count()));
      msg.octomap_binary(occ.serialize());
      publish(rt::topics::kMap, msg);

      HybridTrajectory traj;
      traj.start_time_ns = now;
      traj.spline = UniformBspline({{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0.5}, {1.5, 0, 1.2}, {2, 0, 1.5},
                                    {2.5, 0, 1.2}, {3, 0, 0.3}},
                                   0.5);
      traj.z_threshold_m = 0.2;
      traj.classify_segments();
      m::Trajectory t = trajectory_to_msg(traj);
      t.header().stamp_ns(now);
      t.header().frame_id("world");
      t.trajectory_id(1);
      publish(rt::topics::kTrajectory, t);
      sent_ = true;
    }
    m::Odometry o;
    o.header().stamp_ns(now);
    o.header().frame_id("world");
    const double s = now * 1e-9;
    o.position_m(to_msg(Eigen::Vector3d(0.1 * s, 0.0, 0.05)));
    o.orientation(to_msg(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()))));
    publish(rt::topics::kOdometry, o);
  }

  bool sent_{false};
};
HYFCQ_REGISTER_COMPONENT(Feeder, "test_viz_feeder")

class Collector final : public testing::BusComponent {
 public:
  explicit Collector(rt::Node& node) : BusComponent(node) {
    subscribe(rt::topics::kFoxgloveScene, [](const fg::SceneUpdate& s) { g.scenes.push_back(s); });
    subscribe(rt::topics::kFoxgloveMapCloud,
              [](const fg::PointCloud& c) { g.clouds.push_back(c); });
    subscribe(rt::topics::kFoxglovePose, [](const fg::PoseInFrame& p) { g.poses.push_back(p); });
    subscribe(rt::topics::kFoxgloveTf, [](const fg::FrameTransform& t) { g.tfs.push_back(t); });
  }
};
HYFCQ_REGISTER_COMPONENT(Collector, "test_viz_collector")

std::string source_dir() {
  if (const char* dir = std::getenv("HYFCQ_SOURCE_DIR")) return dir;
  return HYFCQ_TEST_SOURCE_DIR;
}

std::unique_ptr<rt::Container> make_rig() {
  g = Seen{};
  const std::string src = source_dir();
  const auto component = [](const std::string& name, const std::string& plugin) {
    YAML::Node c;
    c["name"] = name;
    c["plugin"] = plugin;
    return c;
  };
  YAML::Node root;
  root["executor"] = "lockstep";
  root["name"] = "viz_bus_test";
  YAML::Node viz = component("viz", "viz");
  viz["params"] = src + "/config/viz.yaml";
  root["components"].push_back(component("feeder", "test_viz_feeder"));
  root["components"].push_back(viz);
  root["components"].push_back(component("collector", "test_viz_collector"));
  return std::make_unique<rt::Container>(rt::parse_system(root, "viz_bus_test", src));
}

/// Serializes `msg` with its generated type and decodes the bytes with the embedded IDL.
template <typename PubSub, typename M>
in::Value decode_again(const M& msg, const std::string& dds_type) {
  PubSub type;
  EXPECT_EQ(type.getName(), dds_type);
  M copy = msg;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  EXPECT_TRUE(type.serialize(&copy, &payload));
  static const in::TypeRegistry registry = [] {
    in::TypeRegistry r;
    r.add_idl_bundle(hyfcq::idl::embedded_idl());
    return r;
  }();
  const in::StructDef* def = registry.find(dds_type);
  EXPECT_NE(def, nullptr) << dds_type;
  return in::decode(registry, dds_type, payload.data, payload.length);
}

TEST(VizBus, PublishesTheFourFoxgloveTypesAndTheyDecode) {
  auto rig = make_rig();
  auto* ls = rig->lockstep();
  ASSERT_NE(ls, nullptr);
  ls->run_until(ls->now_ns() + 3 * 1000000000LL);

  ASSERT_FALSE(g.scenes.empty());
  ASSERT_FALSE(g.clouds.empty());
  ASSERT_FALSE(g.poses.empty());
  ASSERT_FALSE(g.tfs.empty());

  // Scene: trajectory line strip, obstacle boxes, robot cube + arrow. The scene is
  // incremental: the robot at scene_rate_hz, trajectory and obstacles when they change (and
  // every scene_refresh_s, 5 s, i.e. not again within these 3 s).
  const fg::SceneEntity* traj = nullptr;
  const fg::SceneEntity* obstacles = nullptr;
  const fg::SceneEntity* robot = nullptr;
  const fg::SceneUpdate* scene_ptr = nullptr;
  size_t with_traj = 0, with_obstacles = 0, with_robot = 0;
  for (const auto& sc : g.scenes) {
    for (const auto& e : sc.entities()) {
      EXPECT_EQ(e.frame_id(), "world");
      if (e.id() == "trajectory") traj = &e, ++with_traj, scene_ptr = &sc;
      if (e.id() == "obstacles") obstacles = &e, ++with_obstacles;
      if (e.id() == "robot") robot = &e, ++with_robot;
    }
  }
  ASSERT_NE(scene_ptr, nullptr);
  const fg::SceneUpdate& scene = *scene_ptr;
  // One DELETE_ALL first, one static update (trajectory + obstacles: they did not change and
  // the 5 s refresh is not due), and a robot update at 2 Hz.
  ASSERT_GE(g.scenes.size(), 5u);
  EXPECT_EQ(g.scenes.front().deletions().size(), 1u);
  EXPECT_TRUE(g.scenes.front().entities().empty());
  EXPECT_GE(with_robot, 5u);
  EXPECT_EQ(with_traj, 1u);
  EXPECT_EQ(with_obstacles, 1u);
  EXPECT_EQ(1 + with_traj + with_robot, g.scenes.size());
  ASSERT_NE(traj, nullptr);
  ASSERT_NE(obstacles, nullptr);
  ASSERT_NE(robot, nullptr);
  ASSERT_EQ(traj->lines().size(), 1u);
  EXPECT_EQ(traj->lines()[0].type(), 0u);  // LINE_STRIP
  EXPECT_GE(traj->lines()[0].points().size(), 100u);
  EXPECT_NEAR(traj->lines()[0].points().front().x(), 0.5, 0.2);  // B-spline starts near cp[1]
  // The wall's voxels merge into few boxes covering exactly the map's occupied voxels.
  ASSERT_GE(obstacles->cubes().size(), 1u);
  EXPECT_LE(obstacles->cubes().size(), 4u);
  double voxels_in_boxes = 0;
  for (const auto& c : obstacles->cubes()) {
    EXPECT_NEAR(c.pose().position().x(), 2.05, 1e-6);
    EXPECT_NEAR(c.size().x(), 0.1, 1e-6);
    voxels_in_boxes += c.size().x() * c.size().y() * c.size().z() / 1e-3;
  }
  EXPECT_EQ(robot->cubes().size(), 1u);
  EXPECT_EQ(robot->arrows().size(), 1u);

  // Cloud: x,y,z float32, 12-byte points, on the wall.
  const fg::PointCloud& cloud = g.clouds.back();
  EXPECT_EQ(cloud.frame_id(), "world");
  EXPECT_EQ(cloud.point_stride(), 12u);
  ASSERT_EQ(cloud.fields().size(), 3u);
  EXPECT_EQ(cloud.fields()[2].name(), "z");
  EXPECT_EQ(cloud.fields()[2].offset(), 8u);
  EXPECT_EQ(cloud.fields()[2].type(), 7u);  // FLOAT32
  ASSERT_FALSE(cloud.data().empty());
  ASSERT_EQ(cloud.data().size() % 12, 0u);
  EXPECT_NEAR(static_cast<double>(cloud.data().size() / 12), voxels_in_boxes, 1e-6);
  EXPECT_GT(cloud.data().size() / 12, 50u);
  EXPECT_EQ(g.clouds.size(), 1u);  // one map version, one cloud
  float x0 = 0;
  std::memcpy(&x0, cloud.data().data(), 4);
  EXPECT_NEAR(x0, 2.05, 0.11);

  // Pose and transform follow odometry.
  const fg::PoseInFrame& pose = g.poses.back();
  EXPECT_EQ(pose.frame_id(), "world");
  EXPECT_GT(pose.pose().position().x(), 0.2);
  EXPECT_NEAR(pose.pose().orientation().z(), std::sin(0.15), 1e-9);
  const fg::FrameTransform& tf = g.tfs.back();
  EXPECT_EQ(tf.parent_frame_id(), "world");
  EXPECT_EQ(tf.child_frame_id(), "base_link");
  EXPECT_GT(tf.timestamp().sec(), 1u);
  EXPECT_DOUBLE_EQ(tf.translation().x(), pose.pose().position().x());

  // Introspection decodes every type from the embedded IDL, with Foxglove's field names.
  const in::Value s = decode_again<fg::SceneUpdatePubSubType>(scene, "foxglove::dds_::SceneUpdate_");
  const std::string scene_yaml = in::to_yaml(s);
  EXPECT_NE(scene_yaml.find("frame_locked"), std::string::npos);
  ASSERT_EQ(s["entities"].size(), scene.entities().size());
  bool found_line = false;
  for (const auto& e : s["entities"].elements()) {
    if (e["id"].as_string() != "trajectory") continue;
    found_line = true;
    EXPECT_EQ(e["lines"].at(0)["points"].size(), traj->lines()[0].points().size());
    EXPECT_DOUBLE_EQ(e["lines"].at(0)["points"].at(3)["z"].as_double(),
                     traj->lines()[0].points()[3].z());
  }
  EXPECT_TRUE(found_line);
  const in::Value c = decode_again<fg::PointCloudPubSubType>(cloud, "foxglove::dds_::PointCloud_");
  EXPECT_EQ(c["point_stride"].as_uint64(), 12u);
  EXPECT_EQ(c["fields"].at(1)["name"].as_string(), "y");
  EXPECT_EQ(c["data"].size(), cloud.data().size());
  const in::Value p = decode_again<fg::PoseInFramePubSubType>(pose, "foxglove::dds_::PoseInFrame_");
  EXPECT_DOUBLE_EQ(p["pose"]["orientation"]["w"].as_double(), pose.pose().orientation().w());
  EXPECT_EQ(p["timestamp"]["nsec"].as_uint64(), pose.timestamp().nsec());
  const in::Value t = decode_again<fg::FrameTransformPubSubType>(tf, "foxglove::dds_::FrameTransform_");
  EXPECT_EQ(t["child_frame_id"].as_string(), "base_link");
  EXPECT_DOUBLE_EQ(t["translation"]["x"].as_double(), tf.translation().x());
}

TEST(VizBus, SchemaNamesAreFoxglovesOwn) {
  in::TypeRegistry r;
  r.add_idl_bundle(hyfcq::idl::embedded_idl());
  for (const char* name : {"SceneUpdate", "PointCloud", "PoseInFrame", "FrameTransform"}) {
    const std::string dds = std::string("foxglove::dds_::") + name + "_";
    const in::StructDef* def = r.find(dds);
    ASSERT_NE(def, nullptr) << dds;
    EXPECT_EQ(def->name, std::string("foxglove::") + name);  // the MCAP schema name
  }
  const in::StructDef& pc = r.at("foxglove::PointCloud");
  std::vector<std::string> names;
  for (const auto& f : pc.fields) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"timestamp", "frame_id", "pose", "point_stride",
                                              "fields", "data"}));
  const in::StructDef& ent = r.at("foxglove::SceneEntity");
  names.clear();
  for (const auto& f : ent.fields) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"timestamp", "frame_id", "id", "lifetime",
                                              "frame_locked", "metadata", "arrows", "cubes",
                                              "spheres", "cylinders", "lines", "triangles",
                                              "texts", "models"}));
}

}  // namespace
}  // namespace hyfcq
