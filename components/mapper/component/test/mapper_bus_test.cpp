// Bus tests of the mapper component (run inside a private network namespace by CTest):
// lockstep containers in this process for deterministic behaviour, and pairs of containers
// (= two DDS participants) for late join and large-map delivery over DDS.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hyfcq/map/occupancy_map.hpp"
#include "hyfcq/map/pcd_io.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/topics/topics.hpp"
#include "mapper_component.hpp"
#include "support/bus_component.hpp"

namespace hyfcq::mapper {
namespace {

namespace fs = std::filesystem;
namespace m = hyfcq_msgs::msg;
using runtime::Container;
using runtime::kNsPerMs;
using runtime::kNsPerS;
using runtime::Node;

// ---- shared state of the test components (guarded by `mutex`)

struct MapReceipt {
  std::string receiver;     ///< instance name of the recorder
  int64_t rx_wall_ns{0};    ///< system_clock at the callback
  int64_t rx_node_ns{0};    ///< the recorder's clock (simulated in lockstep)
  m::OccupancyMap msg;
};

struct Shared {
  std::mutex mutex;
  std::vector<MapReceipt> maps;
  std::vector<m::ComponentStatus> statuses;  ///< from the component named "mapper"
  std::vector<m::PointCloud> obstacle_clouds;
  /// Clouds the cloud source publishes, one per 10 ms tick; the stamp is now + offset.
  std::deque<std::pair<m::PointCloud, int64_t>> clouds_to_send;
  void clear() {
    std::lock_guard<std::mutex> lock(mutex);
    maps.clear();
    statuses.clear();
    obstacle_clouds.clear();
    clouds_to_send.clear();
  }
};
Shared g_shared;

int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// ---- test components, registered in this executable

/// A handler that appends every message `keep` accepts (all without it) to `out`, under
/// g_shared.mutex.
template <typename M>
typename testing::Listener<M>::Handler append_locked(std::vector<M>& out,
                                                     std::function<bool(const M&)> keep = nullptr) {
  return [&out, keep = std::move(keep)](Node&, const M& message) {
    if (keep && !keep(message)) return;
    std::lock_guard<std::mutex> lock(g_shared.mutex);
    out.push_back(message);
  };
}

/// Records every map it receives.
const runtime::ComponentRegistrar kMapRecorder = testing::register_listener(
    "test_map_recorder", runtime::topics::kMap, [](Node& node, const m::OccupancyMap& map) {
      MapReceipt r{node.name(), wall_now_ns(), node.now_ns(), map};
      std::lock_guard<std::mutex> lock(g_shared.mutex);
      g_shared.maps.push_back(std::move(r));
    });

/// Records the mapper's status messages.
const runtime::ComponentRegistrar kStatusRecorder = testing::register_listener(
    "test_status_recorder", runtime::topics::kComponentStatus,
    append_locked<m::ComponentStatus>(g_shared.statuses, [](const m::ComponentStatus& s) {
      return s.component_name() == "mapper";
    }));

/// Records the mapper's obstacle clouds.
const runtime::ComponentRegistrar kObstacleCloudRecorder =
    testing::register_listener("test_obstacle_cloud_recorder", runtime::topics::kObstacleCloud,
                               append_locked(g_shared.obstacle_clouds));

/// Publishes queued clouds on depth_points, one per 10 ms tick.
class CloudSource final : public testing::BusComponent {
 public:
  explicit CloudSource(Node& node) : BusComponent(node) {
    advertise(runtime::topics::kDepthPoints);
    every(10 * kNsPerMs, [this] { tick(); });
  }

 private:
  void tick() {
    std::optional<std::pair<m::PointCloud, int64_t>> next;
    {
      std::lock_guard<std::mutex> lock(g_shared.mutex);
      if (g_shared.clouds_to_send.empty()) return;
      next = std::move(g_shared.clouds_to_send.front());
      g_shared.clouds_to_send.pop_front();
    }
    next->first.header().stamp_ns(now_ns() + next->second);
    publish(runtime::topics::kDepthPoints, next->first);
  }
};
HYFCQ_REGISTER_COMPONENT(CloudSource, "test_cloud_source")

// ---- helpers

runtime::SystemConfig system_of(const std::string& yaml) {
  return runtime::parse_system(YAML::Load(yaml), "mapper_bus_test", ".");
}

bool wait_for(const std::function<bool()>& condition, int timeout_ms = 20000) {
  for (int waited = 0; waited < timeout_ms; waited += 10) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

std::vector<MapReceipt> maps_of(const std::string& receiver) {
  std::lock_guard<std::mutex> lock(g_shared.mutex);
  std::vector<MapReceipt> out;
  for (const auto& r : g_shared.maps) {
    if (r.receiver == receiver) out.push_back(r);
  }
  return out;
}

std::optional<uint64_t> counter(const m::ComponentStatus& status, const std::string& name) {
  for (size_t i = 0; i < status.counter_names().size() && i < status.counter_values().size(); ++i) {
    if (status.counter_names()[i] == name) return status.counter_values()[i];
  }
  return std::nullopt;
}

std::string source_dir() {
  const char* dir = std::getenv("HYFCQ_SOURCE_DIR");
  return dir != nullptr ? dir : ".";
}

/// A scratch directory removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("mapper_bus_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  static inline int counter_{0};
  fs::path path_;
};

void write_file(const std::string& path, const std::string& content) {
  std::ofstream out(path, std::ios::binary);
  out << content;
}

/// A cloud seen from `origin_m` (valid unit orientation) with the given world points.
m::PointCloud make_cloud(const Eigen::Vector3d& origin_m, const std::vector<Eigen::Vector3f>& points) {
  m::PointCloud c;
  c.header().frame_id("world");
  c.sensor_pose_valid(true);
  c.sensor_position_m().x(origin_m.x());
  c.sensor_position_m().y(origin_m.y());
  c.sensor_position_m().z(origin_m.z());
  c.sensor_orientation().w(1.0);
  c.point_count(static_cast<uint32_t>(points.size()));
  for (const auto& p : points) {
    c.points_xyz_m().push_back(p.x());
    c.points_xyz_m().push_back(p.y());
    c.points_xyz_m().push_back(p.z());
  }
  return c;
}

/// Voxel centres (0.1 m grid) of a wall patch at x = x_m: y in [-0.45, 0.55], z in [0.55, 1.55].
std::vector<Eigen::Vector3f> wall_points(float x_m) {
  std::vector<Eigen::Vector3f> points;
  for (int iy = -5; iy <= 5; ++iy) {
    for (int iz = 5; iz <= 15; ++iz) points.emplace_back(x_m, 0.05f + 0.1f * iy, 0.05f + 0.1f * iz);
  }
  return points;
}

map::OccupancyMap map_from(const m::OccupancyMap& msg) {
  map::OccupancyMap out;
  out.deserialize(msg.octomap_binary(), "map message v" + std::to_string(msg.version()));
  return out;
}

// ---- tests

TEST(MapperBus, LateJoiningSubscribersGetTheMapInProcessAndOverDds) {
  g_shared.clear();
  const std::string scenario = source_dir() + "/config/scenarios/scene1_block_wall.yaml";
  Container mapper_proc(system_of(R"(
executor: lockstep
name: mapper_proc
components:
  - {plugin: mapper, params: {scenario_file: ")" + scenario + R"(", publish_rate_hz: 5}}
  - {name: local_rx, plugin: test_map_recorder}
  - {plugin: test_obstacle_cloud_recorder}
)"));
  // local_rx was constructed after the mapper had published its start-up map.
  mapper_proc.lockstep()->run_until(1 * kNsPerS);
  const std::vector<MapReceipt> local = maps_of("local_rx");
  ASSERT_EQ(local.size(), 1u) << "start-up map only: nothing changed, so nothing republished";
  const m::OccupancyMap& published = local[0].msg;
  EXPECT_GT(published.octomap_binary().size(), 0u);
  EXPECT_GT(published.occupied_leaf_count(), 0u);
  EXPECT_DOUBLE_EQ(published.resolution_m(), 0.1);
  EXPECT_DOUBLE_EQ(published.bounds_min_m().x(), -1.0);  // the scenario's bounds
  EXPECT_DOUBLE_EQ(published.bounds_max_m().x(), 11.0);

  // A second participant created after the publish gets it over DDS (transient local) while
  // the mapper's executor is idle.
  Container rx(system_of(
      "executor: isolated\nname: rx\ncomponents: [{name: remote_rx, plugin: test_map_recorder}]\n"));
  std::thread rx_thread([&] { rx.run(); });
  EXPECT_TRUE(wait_for([] { return !maps_of("remote_rx").empty(); }))
      << "the late-joining participant never received the map";
  rx.stop();
  rx_thread.join();
  const std::vector<MapReceipt> remote = maps_of("remote_rx");
  ASSERT_EQ(remote.size(), 1u);
  EXPECT_EQ(remote[0].msg.version(), published.version());
  EXPECT_EQ(remote[0].msg.occupied_leaf_count(), published.occupied_leaf_count());
  EXPECT_EQ(remote[0].msg.octomap_binary(), published.octomap_binary());

  // The received bytes are the scene: the wall (x 6.0-6.3, full width, 1.2 m high) is there.
  const map::OccupancyMap received = map_from(remote[0].msg);
  EXPECT_TRUE(received.is_occupied({6.05, 0.05, 0.55}) || received.is_occupied({5.95, 0.05, 0.55}));
  EXPECT_FALSE(received.is_occupied({4.55, 0.05, 0.55}));  // between block and wall

  // The obstacle cloud (every 2 s, only on change): once, with every occupied voxel centre.
  mapper_proc.lockstep()->run_until(5 * kNsPerS);
  EXPECT_EQ(maps_of("local_rx").size(), 1u);
  std::lock_guard<std::mutex> lock(g_shared.mutex);
  ASSERT_EQ(g_shared.obstacle_clouds.size(), 1u);
  const m::PointCloud& obstacles = g_shared.obstacle_clouds[0];
  EXPECT_EQ(obstacles.points_xyz_m().size(), 3u * obstacles.point_count());
  EXPECT_EQ(obstacles.point_count(), received.occupied_voxel_centers().size());
  EXPECT_FALSE(obstacles.sensor_pose_valid());
  for (std::size_t i = 0; i + 2 < obstacles.points_xyz_m().size(); i += 3) {
    ASSERT_TRUE(received.is_occupied({obstacles.points_xyz_m()[i], obstacles.points_xyz_m()[i + 1],
                                      obstacles.points_xyz_m()[i + 2]}));
  }
}

TEST(MapperBus, CloudFromAPoseChangesTheVersionAndClearsFreeSpace) {
  g_shared.clear();
  TempDir tmp;
  // Pre-built map: one obstacle voxel on the line of sight of the sensor.
  const Eigen::Vector3d sensor_m{0.05, 0.05, 1.05};
  const Eigen::Vector3d blocker_m{1.55, 0.05, 1.05};
  const std::string pcd = tmp.file("blocker.pcd");
  map::save_pcd(pcd, {blocker_m.cast<float>()});

  Container c(system_of(R"(
executor: lockstep
components:
  - {plugin: mapper, params: {map_file: ")" + pcd + R"(", publish_rate_hz: 10, viz_period_s: 0}}
  - {plugin: test_cloud_source}
  - {name: rx, plugin: test_map_recorder}
)"));
  c.lockstep()->run_until(500 * kNsPerMs);
  std::vector<MapReceipt> maps = maps_of("rx");
  ASSERT_EQ(maps.size(), 1u);
  const uint64_t start_version = maps[0].msg.version();
  EXPECT_TRUE(map_from(maps[0].msg).is_occupied(blocker_m)) << "the PCD obstacle was not loaded";

  // Five scans of a wall 3 m ahead, every ray passing through the blocker's voxel.
  {
    std::lock_guard<std::mutex> lock(g_shared.mutex);
    for (int i = 0; i < 5; ++i) g_shared.clouds_to_send.emplace_back(make_cloud(sensor_m, wall_points(3.05f)), 0);
  }
  c.lockstep()->run_until(1500 * kNsPerMs);
  maps = maps_of("rx");
  // Five changes within 50 ms of simulated time, published at most at 10 Hz: one message.
  ASSERT_EQ(maps.size(), 2u);
  EXPECT_EQ(maps[1].msg.version(), start_version + 5);
  EXPECT_GT(maps[1].msg.header().stamp_ns(), maps[0].msg.header().stamp_ns());

  const map::OccupancyMap after = map_from(maps[1].msg);
  EXPECT_EQ(after.query(blocker_m), map::Occupancy::kFree) << "rays did not clear the blocker";
  EXPECT_EQ(after.query({1.05, 0.05, 1.05}), map::Occupancy::kFree);
  EXPECT_EQ(after.query({1.85, 0.35, 1.35}), map::Occupancy::kFree);  // on the ray to (3.05, 0.55, 1.55)
  EXPECT_EQ(after.query({3.05, 0.05, 1.05}), map::Occupancy::kOccupied);
  EXPECT_EQ(after.query({3.05, -0.45, 0.55}), map::Occupancy::kOccupied);
  EXPECT_EQ(after.query({3.55, 0.05, 1.05}), map::Occupancy::kUnknown) << "behind the wall";

  // Nothing changes any more: nothing is republished.
  c.lockstep()->run_until(3 * kNsPerS);
  EXPECT_EQ(maps_of("rx").size(), 2u);
  auto* mapper = dynamic_cast<Mapper*>(c.component("mapper"));
  ASSERT_NE(mapper, nullptr);
  EXPECT_EQ(mapper->counters().clouds_inserted, 5u);
  EXPECT_EQ(mapper->counters().map_publishes, 2u);
}

TEST(MapperBus, StaleCloudsAndInvalidPosesAreRejectedAndCounted) {
  g_shared.clear();
  Container c(system_of(R"(
executor: lockstep
components:
  - {plugin: mapper, params: {max_cloud_age_s: 0.5, status_period_s: 0.5, publish_rate_hz: 10}}
  - {plugin: test_cloud_source}
  - {plugin: test_status_recorder}
  - {name: rx, plugin: test_map_recorder}
)"));
  c.lockstep()->run_until(1 * kNsPerS);
  const Eigen::Vector3d sensor_m{0.05, 0.05, 1.05};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  {
    std::lock_guard<std::mutex> lock(g_shared.mutex);
    // 1 s old, limit 0.5 s.
    g_shared.clouds_to_send.emplace_back(make_cloud(sensor_m, wall_points(3.05f)), -1 * kNsPerS);
    // NaN sensor position.
    m::PointCloud nan_pose = make_cloud(sensor_m, wall_points(3.05f));
    nan_pose.sensor_position_m().y(std::nan(""));
    g_shared.clouds_to_send.emplace_back(nan_pose, 0);
    // Pose flagged invalid.
    m::PointCloud no_pose = make_cloud(sensor_m, wall_points(3.05f));
    no_pose.sensor_pose_valid(false);
    g_shared.clouds_to_send.emplace_back(no_pose, 0);
    // Zero quaternion (not a rotation).
    m::PointCloud zero_q = make_cloud(sensor_m, wall_points(3.05f));
    zero_q.sensor_orientation().w(0.0);
    g_shared.clouds_to_send.emplace_back(zero_q, 0);
    // Coordinates do not match point_count.
    m::PointCloud short_cloud = make_cloud(sensor_m, wall_points(3.05f));
    short_cloud.point_count(short_cloud.point_count() + 1);
    g_shared.clouds_to_send.emplace_back(short_cloud, 0);
    // A good cloud with three NaN returns among the points.
    std::vector<Eigen::Vector3f> points = wall_points(3.05f);
    points.emplace_back(nan, 0.0f, 1.0f);
    points.emplace_back(3.0f, nan, 1.0f);
    points.emplace_back(nan, nan, nan);
    g_shared.clouds_to_send.emplace_back(make_cloud(sensor_m, points), 0);
  }
  c.lockstep()->run_until(2 * kNsPerS);

  std::vector<m::ComponentStatus> statuses;
  {
    std::lock_guard<std::mutex> lock(g_shared.mutex);
    statuses = g_shared.statuses;
  }
  ASSERT_EQ(statuses.size(), 4u);  // at 0.5, 1.0, 1.5, 2.0 s
  const m::ComponentStatus& last = statuses.back();
  EXPECT_EQ(counter(last, "clouds_received"), 6u);
  EXPECT_EQ(counter(last, "clouds_rejected_stale"), 1u);
  EXPECT_EQ(counter(last, "clouds_rejected_pose"), 3u);
  EXPECT_EQ(counter(last, "clouds_rejected_malformed"), 1u);
  EXPECT_EQ(counter(last, "clouds_inserted"), 1u);
  EXPECT_EQ(counter(last, "points_dropped_nan"), 3u);
  EXPECT_EQ(counter(last, "map_version"), 1u) << "only the good cloud changed the map";
  EXPECT_GT(counter(last, "map_bytes").value_or(0), 0u);
  // The status of the period with the rejections warns; the next one is back to ok.
  EXPECT_EQ(statuses[0].level(), m::COMPONENT_LEVEL_OK);
  EXPECT_EQ(statuses[2].level(), m::COMPONENT_LEVEL_WARN) << statuses[2].message();
  EXPECT_EQ(last.level(), m::COMPONENT_LEVEL_OK);

  const std::vector<MapReceipt> maps = maps_of("rx");
  ASSERT_EQ(maps.size(), 2u);  // empty start-up map, then the good cloud
  EXPECT_EQ(maps[0].msg.version(), 0u);
  EXPECT_EQ(maps[1].msg.version(), 1u);
  // One scan: the ray is free, the endpoint is known (one hit, 0.65, is below the 0.8 threshold).
  const map::OccupancyMap after = map_from(maps[1].msg);
  EXPECT_EQ(after.query({1.55, 0.05, 1.05}), map::Occupancy::kFree);
  EXPECT_NE(after.query({3.05, 0.05, 1.05}), map::Occupancy::kUnknown);
}

TEST(MapperBus, MissingEmptyOrCorruptFilesFailStartUpNamingTheFile) {
  TempDir tmp;
  const std::string missing_pcd = tmp.file("no_such_map.pcd");
  const std::string empty_pcd = tmp.file("empty.pcd");
  write_file(empty_pcd, "");
  const std::string corrupt_pcd = tmp.file("corrupt.pcd");
  write_file(corrupt_pcd, "this is not a point cloud\n\x01\x02\x03");
  const std::string corrupt_bt = tmp.file("corrupt.bt");
  write_file(corrupt_bt, "# Octomap OcTree binary file\nid OcTree\nsize 99\nres 0.1\ndata\n\x7f\x7f");
  const std::string missing_scenario = tmp.file("no_such_scene.yaml");

  struct Case {
    std::string key;
    std::string path;
  };
  for (const Case& bad : {Case{"map_file", missing_pcd}, Case{"map_file", empty_pcd},
                          Case{"map_file", corrupt_pcd}, Case{"map_file", corrupt_bt},
                          Case{"scenario_file", missing_scenario}}) {
    SCOPED_TRACE(bad.key + " = " + bad.path);
    try {
      Container c(system_of("executor: lockstep\ncomponents: [{plugin: mapper, params: {" +
                            bad.key + ": \"" + bad.path + "\"}}]\n"));
      ADD_FAILURE() << "the container started";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(bad.path), std::string::npos) << e.what();
      std::cout << "  start-up error: " << e.what() << "\n";
    }
  }
  // A missing relative path says what it is relative to.
  try {
    Container c(system_of(
        "executor: lockstep\ncomponents: [{plugin: mapper, params: {map_file: maps/nowhere.bt}}]\n"));
    ADD_FAILURE() << "the container started";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("maps/nowhere.bt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("working directory"), std::string::npos) << e.what();
  }
}

TEST(MapperBus, InconsistentParametersFailStartUp) {
  for (const std::string params :
       {"{prob_hit: 0.5}", "{clamp_min: 0.95}", "{bounds_min_m: [0, 0, 0]}",
        "{bounds_min_m: [0, 0, 0], bounds_max_m: [1, 1]}",
        "{bounds_min_m: [0, 0, 5], bounds_max_m: [1, 1, 1]}", "{min_range_m: 5.0, max_range_m: 4.0}",
        "{publish_rate_hz: 0}", "{no_such_key: 1}"}) {
    SCOPED_TRACE(params);
    EXPECT_THROW(
        {
          Container c(system_of("executor: lockstep\ncomponents: [{plugin: mapper, params: " +
                                params + "}]\n"));
        },
        std::exception);
  }
}

/// Starts a receiver participant, then a mapper participant with `mapper_params` (inline YAML
/// map entries); checks the start-up map and one live update arrive intact; prints size and
/// latency. `label` names the case in the output.
void check_large_map_across_participants(const std::string& label, const std::string& mapper_params) {
  g_shared.clear();
  Container rx(system_of(
      "executor: isolated\nname: rx\ncomponents: [{name: remote_rx, plugin: test_map_recorder}]\n"));
  std::thread rx_thread([&] { rx.run(); });

  const int64_t t_construct_ns = wall_now_ns();
  Container mapper_proc(system_of(R"(
executor: isolated
name: mapper_proc
components:
  - {plugin: mapper, params: {)" + mapper_params + R"(, publish_rate_hz: 10, viz_period_s: 0}}
  - {plugin: test_cloud_source}
)"));
  const int64_t t_started_ns = wall_now_ns();
  std::thread mapper_thread([&] { mapper_proc.run(); });

  // 1. Start-up map, published before discovery finished: delivered as transient-local history.
  const bool got_first = wait_for([] { return !maps_of("remote_rx").empty(); }, 30000);
  // 2. A live update, published while matched: publish-to-receive latency.
  std::optional<uint64_t> first_version;
  if (got_first) {
    first_version = maps_of("remote_rx").front().msg.version();
    std::lock_guard<std::mutex> lock(g_shared.mutex);
    g_shared.clouds_to_send.emplace_back(make_cloud({1.05, 0.05, 1.05}, wall_points(3.05f)), 0);
  }
  const bool got_update = got_first && wait_for([&] {
    const auto maps = maps_of("remote_rx");
    return maps.back().msg.version() > *first_version;
  });
  mapper_proc.stop();
  mapper_thread.join();
  rx.stop();
  rx_thread.join();
  ASSERT_TRUE(got_first) << "the map never arrived in the second participant";
  ASSERT_TRUE(got_update) << "the updated map never arrived in the second participant";

  auto* mapper = dynamic_cast<Mapper*>(mapper_proc.component("mapper"));
  ASSERT_NE(mapper, nullptr);
  const MapperCounters& counters = mapper->counters();
  const std::vector<MapReceipt> maps = maps_of("remote_rx");
  const MapReceipt& first = maps.front();
  const MapReceipt& last = maps.back();

  EXPECT_EQ(first.msg.bounds_max_m().x() - first.msg.bounds_min_m().x(), 20.0);
  EXPECT_EQ(first.msg.bounds_max_m().y() - first.msg.bounds_min_m().y(), 20.0);
  EXPECT_EQ(first.msg.bounds_max_m().z() - first.msg.bounds_min_m().z(), 5.0);
  // Intact: the last message is exactly what the mapper published (version, size, bytes).
  EXPECT_EQ(last.msg.version(), counters.map_version);
  EXPECT_EQ(last.msg.octomap_binary().size(), counters.map_bytes);
  EXPECT_EQ(last.msg.octomap_binary(), mapper->occupancy_map().serialize());
  EXPECT_EQ(last.msg.occupied_leaf_count(), counters.occupied_leaves);
  const map::OccupancyMap received = map_from(last.msg);
  EXPECT_EQ(received.occupied_leaf_count(), mapper->occupancy_map().occupied_leaf_count());

  // Measured, not asserted (a loaded 2-core machine may be slow).
  const double first_bytes = static_cast<double>(first.msg.octomap_binary().size());
  std::cout << "[ measured ] " << label << ", 20x20x5 m map at " << first.msg.resolution_m() << " m: "
            << first.msg.occupied_leaf_count() << " occupied leaves, "
            << first_bytes / 1024.0 << " KiB OctoMap binary (v" << first.msg.version() << ")\n"
            << "[ measured ] mapper container construction (load + serialize + publish): "
            << (t_started_ns - t_construct_ns) / 1e6 << " ms; start-up map received by the other "
            << "participant " << (first.rx_wall_ns - t_construct_ns) / 1e6
            << " ms after construction began (includes discovery)\n"
            << "[ measured ] live update v" << last.msg.version() << ", "
            << last.msg.octomap_binary().size() / 1024.0 << " KiB: serialize "
            << counters.last_map_serialize_ns / 1e6 << " ms, publish-to-receive "
            << (last.rx_wall_ns - counters.last_map_publish_ns) / 1e6 << " ms\n";
}

TEST(MapperBus, TwentyByTwentyByFiveMapArrivesIntactAcrossParticipants) {
  TempDir tmp;
  // 20 m x 20 m random field with 4.5 m tall cylinders: a 5 m ceiling, so 20 x 20 x 5 m.
  const std::string scenario = tmp.file("field_20x20x5.yaml");
  write_file(scenario, R"(name: field_20x20x5
generator: random_field
random_field:
  seed: 7
  size_xy_m: 20.0
  low_obstacle_count: 40
  tall_obstacle_count: 30
  low_height_m: 0.5
  tall_height_m: 4.5
  keep_clear_radius_m: 1.0
)");
  check_large_map_across_participants("random field scenario", "scenario_file: \"" + scenario + "\"");
}

TEST(MapperBus, DenseWorstCaseMapArrivesIntactAcrossParticipants) {
  // Worst case for the OctoMap binary: every voxel of 20 x 20 x 5 m occupied with
  // probability 0.1 (almost nothing prunes), loaded from a PCD map file.
  TempDir tmp;
  const std::string pcd = tmp.file("dense_20x20x5.pcd");
  std::vector<Eigen::Vector3f> points;
  uint64_t state = 12345;
  auto next_unit = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / static_cast<double>(1ull << 53);
  };
  for (int ix = 0; ix < 200; ++ix) {
    for (int iy = -100; iy < 100; ++iy) {
      for (int iz = 0; iz < 50; ++iz) {
        if (next_unit() < 0.1) points.emplace_back(0.05f + 0.1f * ix, 0.05f + 0.1f * iy, 0.05f + 0.1f * iz);
      }
    }
  }
  map::save_pcd(pcd, points);
  check_large_map_across_participants(
      "dense 10 % random occupancy (" + std::to_string(points.size()) + " voxels)",
      "map_file: \"" + pcd + "\", bounds_min_m: [0, -10, 0], bounds_max_m: [20, 10, 5]");
}

}  // namespace
}  // namespace hyfcq::mapper
