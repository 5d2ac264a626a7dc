// Issue 15: the map growing in a recording of an exploration run. `hyfcq record` records the
// occupancy map and the viz component's map cloud while `hyfcq run` runs
// config/systems/explore_appearing_box.yaml (empty map, depth camera, a box that appears on the
// path) with the viz component added, inside a private network namespace. In the file:
//  - rt/hyfcq/map: the versions only go up and the occupied leaf count grows from the empty map
//    of the start to the scene the camera saw, the appeared box included;
//  - rt/viz/map_cloud (what Foxglove shows): it grows too, and its last cloud holds points on
//    the box that appeared at t = 7 s, where no map held anything at the start.
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "hyfcq/introspection/cdr_codec.hpp"
#include "hyfcq/mcap/reader.hpp"
#include "hyfcq/topics/topics.hpp"
#include "record_util.hpp"
#include "support/child_process.hpp"
#include "support/recorder.hpp"
#include "support/work_dir.hpp"

namespace {

namespace fs = std::filesystem;
namespace in = hyfcq::introspection;
namespace mc = hyfcq::mcap;
namespace rec = hyfcq::cli::record;
using hyfcq::testing::bin;
using hyfcq::testing::Child;

// The messages are decoded with hyfcq's types: register its topic table.
[[maybe_unused]] const bool kTopicsRegistered = (hyfcq::topics::register_topics(), true);

fs::path source_dir() {
  const char* src = std::getenv("HYFCQ_SOURCE_DIR");
  return src ? fs::path(src) : fs::current_path();
}

/// The exploration system with absolute parameter paths, the monitor writing into `dir`, the
/// viz component sending the map cloud at every map version it can (2 Hz), paced at 2x real
/// time so the best-effort viz samples are not lost on a loaded machine.
std::string write_system_file(const fs::path& dir) {
  const fs::path src = source_dir();
  YAML::Node root = YAML::LoadFile((src / "config/systems/explore_appearing_box.yaml").string());
  root["rate"] = 2.0;
  YAML::Node comps = root["components"];
  for (size_t i = 0; i < comps.size(); ++i) {
    YAML::Node c = comps[i];
    if (c["params"] && c["params"].IsScalar()) {
      c["params"] =
          fs::weakly_canonical(src / "config/systems" / c["params"].as<std::string>()).string();
    }
    if (c["plugin"].as<std::string>() == "mission_monitor") c["params"]["out_dir"] = dir.string();
    if (c["plugin"].as<std::string>() == "vehicle_sim") {
      c["set"]["profile_report_file"] = (dir / "profile.json").string();
    }
  }
  YAML::Node viz;
  viz["name"] = "viz";
  viz["plugin"] = "viz";
  viz["params"] = (src / "config/viz.yaml").string();
  viz["set"]["cloud_rate_hz"] = 2.0;
  comps.push_back(viz);
  const fs::path out = dir / "explore.yaml";
  std::ofstream(out) << root;
  return out.string();
}

struct Recorded {
  int mission_code{-1}, recorder_code{-1};
  std::string mission_output, recorder_output;
  std::vector<uint64_t> map_versions, map_leaves;
  std::vector<uint64_t> cloud_points;
  int last_cloud_points_on_box{0};
};

/// The bytes of a decoded sequence<uint8>.
std::vector<uint8_t> bytes_of(const in::Value& list) {
  std::vector<uint8_t> out;
  out.reserve(list.scalars().size());
  for (const in::Scalar& s : list.scalars()) out.push_back(static_cast<uint8_t>(s.u));
  return out;
}

/// Points of a viz PointCloud (float32 x, y, z at offsets 0, 4, 8 of each point_stride record)
/// inside the box that appears in config/scenarios/appearing_box.yaml, grown by one voxel.
int points_on_the_box(const in::Value& cloud) {
  const uint32_t stride = static_cast<uint32_t>(cloud["point_stride"].as_uint64());
  const std::vector<uint8_t> data = bytes_of(cloud["data"]);
  int n = 0;
  for (size_t off = 0; stride >= 12 && off + stride <= data.size(); off += stride) {
    float p[3];
    std::memcpy(p, data.data() + off, sizeof(p));
    if (p[0] > 6.1f && p[0] < 6.9f && std::abs(p[1]) < 0.9f && p[2] < 0.7f) ++n;
  }
  return n;
}

const Recorded& recorded() {
  static const Recorded r = [] {
    Recorded out;
    const fs::path& dir = hyfcq::testing::work_dir();
    const std::string file = (dir / "explore.mcap").string();
    const std::string system = write_system_file(dir);
    EXPECT_EQ(chdir(source_dir().c_str()), 0);  // scenario paths are relative to the repository
    Child recorder({bin("hyfcq"), "record", "-o", file, "rt/hyfcq/map", "rt/viz/map_cloud"});
    EXPECT_TRUE(recorder.wait_output("recording ", 20000)) << recorder.output;
    // The mission waits for its writers to match a remote reader: the recorder matches the two
    // recorded ones within a second; the others (not recorded) end the wait after 5 s.
    Child run({"/usr/bin/env", "HYFCQ_WAIT_FOR_REMOTE_READERS_S=5",
               "HYFCQ_WAIT_FOR_REMOTE_READERS_MIN=1", bin("hyfcq"), "run", system});
    out.mission_code = run.wait_exit(240000);
    out.mission_output = run.output;
    const hyfcq::testing::RecorderExit stopped = hyfcq::testing::stop_recorder(recorder);
    out.recorder_code = stopped.code;
    out.recorder_output = stopped.output;
    if (!fs::exists(file)) return out;
    const mc::McapReader reader(file);
    reader.for_each_message([&](const mc::MessageView& v) {
      const std::string type = v.channel.metadata.at("dds_type");
      const in::Value value = in::decode(rec::embedded_registry(), type, v.message.data);
      if (v.channel.topic == "rt/hyfcq/map") {
        out.map_versions.push_back(value["version"].as_uint64());
        out.map_leaves.push_back(value["occupied_leaf_count"].as_uint64());
      } else if (v.channel.topic == "rt/viz/map_cloud") {
        const uint32_t stride = static_cast<uint32_t>(value["point_stride"].as_uint64());
        out.cloud_points.push_back(stride ? bytes_of(value["data"]).size() / stride : 0);
        out.last_cloud_points_on_box = points_on_the_box(value);
      }
    });
    return out;
  }();
  return r;
}

TEST(ExploreRecord, TheRecordedMapGrowsFromEmptyToTheSceneTheCameraSaw) {
  const Recorded& r = recorded();
  ASSERT_EQ(r.mission_code, 0) << r.mission_output;
  EXPECT_NE(r.mission_output.find("success          yes"), std::string::npos) << r.mission_output;
  ASSERT_EQ(r.recorder_code, 0) << r.recorder_output;
  ASSERT_GE(r.map_versions.size(), 10u) << r.recorder_output;
  for (size_t i = 1; i < r.map_versions.size(); ++i) {
    EXPECT_GT(r.map_versions[i], r.map_versions[i - 1]) << "map message " << i;
  }
  EXPECT_EQ(r.map_leaves.front(), 0u) << "the exploration starts with an empty map";
  EXPECT_GT(r.map_leaves.back(), 50u);
  std::cerr << "[measured] " << r.map_versions.size() << " map messages, occupied leaves "
            << r.map_leaves.front() << " -> " << r.map_leaves.back() << "\n";
}

TEST(ExploreRecord, TheRecordedVizCloudGrowsAndShowsTheBoxThatAppeared) {
  const Recorded& r = recorded();
  ASSERT_GE(r.cloud_points.size(), 3u) << r.recorder_output;
  EXPECT_GT(r.cloud_points.back(), r.cloud_points.front());
  EXPECT_GT(r.last_cloud_points_on_box, 10) << "the box that appeared at t = 7 s";
  std::cerr << "[measured] " << r.cloud_points.size() << " viz clouds, points "
            << r.cloud_points.front() << " -> " << r.cloud_points.back() << ", "
            << r.last_cloud_points_on_box << " on the box\n";
}

}  // namespace
