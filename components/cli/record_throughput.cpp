// record_throughput: benchmark of `hyfcq record` (issue 7, Benchmark). Publishes odometry at
// 1 kHz, ~300 kB point clouds (depth_points) at 30 Hz and 10 other topics at 100 Hz for D
// seconds while `hyfcq record --all` (a child process) records them, then reports per topic
// the messages published vs in the file (MCAP reader), the recorder's CPU use (utime+stime
// from /proc/<pid>/stat over the publishing window), MB/s written and the compression ratio.
// Run it in a private network namespace: tools/netns-run build/bin/record_throughput.
#include <CLI/CLI.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hyfcq/mcap/reader.hpp"
#include "hyfcq/runtime/child_process.hpp"
#include "hyfcq/runtime/participant.hpp"
#include "hyfcq/runtime/pubsub.hpp"
#include "hyfcq/topics/topics.hpp"

namespace {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;
using Clock = std::chrono::steady_clock;

/// utime + stime of `pid` in seconds; negative if unreadable.
double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  unsigned long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {  // field 3 is the state
    if (i == 14) utime = std::stoul(field);
    if (i == 15) stime = std::stoul(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

struct Stream {
  std::unique_ptr<rt::detail::WriterCore> writer;
  uint64_t published{0};
  uint64_t failed{0};
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Recorder throughput benchmark: publishes while `hyfcq record` records"};
  double duration_s = 60.0;
  double odom_hz = 1000.0, cloud_hz = 30.0, other_hz = 100.0;
  int cloud_kb = 300, others = 10;
  std::string output = "/tmp/record_throughput.mcap";
  std::string hyfcq_bin = (std::filesystem::path(argv[0]).parent_path() / "hyfcq").string();
  std::string compression = "zstd";
  int zstd_level = 0;
  app.add_option("--duration", duration_s, "seconds of publishing")->check(CLI::PositiveNumber);
  app.add_option("--odom-hz", odom_hz, "odometry rate [Hz]")->check(CLI::PositiveNumber);
  app.add_option("--cloud-hz", cloud_hz, "point cloud rate [Hz]")->check(CLI::PositiveNumber);
  app.add_option("--cloud-kb", cloud_kb, "point cloud size [kB]")->check(CLI::PositiveNumber);
  app.add_option("--others", others, "number of other topics")->check(CLI::Range(0, 100));
  app.add_option("--other-hz", other_hz, "rate of each other topic [Hz]")->check(CLI::PositiveNumber);
  app.add_option("-o,--output", output, "recording file (overwritten)");
  app.add_option("--hyfcq", hyfcq_bin, "path of the hyfcq executable");
  app.add_option("--compression", compression, "recorder chunk compression (zstd, none)");
  app.add_option("--zstd-level", zstd_level, "recorder zstd level (0 = the recorder's default)")->check(CLI::Range(0, 19));
  CLI11_PARSE(app, argc, argv);

  std::filesystem::remove(output);
  std::vector<std::string> recorder_args = {hyfcq_bin, "record", "--all", "-o", output, "--compression",
                                            compression};
  if (zstd_level > 0) recorder_args.insert(recorder_args.end(), {"--zstd-level", std::to_string(zstd_level)});
  rt::ChildProcess recorder;
  try {
    recorder = rt::ChildProcess::spawn(recorder_args);
  } catch (const std::exception& e) {
    std::cerr << "record_throughput: " << e.what() << "\n";
    return 1;
  }

  int code = 0;
  {
    rt::ParticipantConfig pc;
    pc.name = "record_throughput";
    rt::Participant participant(pc);

    std::deque<rt::TopicInfo> infos;  // WriterCore keeps a reference
    std::map<std::string, Stream> streams;
    auto add = [&](const rt::TopicInfo& info, eprosima::fastdds::dds::TypeSupport type) -> Stream& {
      infos.push_back(info);
      Stream& s = streams[info.dds_name];
      s.writer = std::make_unique<rt::detail::WriterCore>(participant, infos.back(), type);
      return s;
    };
    Stream& odom = add(*rt::topics::kOdometry.info, eprosima::fastdds::dds::TypeSupport(new m::OdometryPubSubType()));
    Stream& cloud = add(*rt::topics::kDepthPoints.info, eprosima::fastdds::dds::TypeSupport(new m::PointCloudPubSubType()));
    std::vector<Stream*> other;
    for (int i = 0; i < others; ++i) {
      rt::TopicInfo info{"bench_" + std::to_string(i), rt::topics::project_dds_name("bench_" + std::to_string(i)),
                         rt::dds_type_name("hyfcq_msgs", "Ping"), rt::qos::events(10), "benchmark"};
      other.push_back(&add(info, eprosima::fastdds::dds::TypeSupport(new m::PingPubSubType())));
    }

    // Wait until the recorder's readers matched every writer.
    const auto match_deadline = Clock::now() + std::chrono::seconds(20);
    bool matched = false;
    while (Clock::now() < match_deadline) {
      matched = true;
      for (auto& [name, s] : streams) matched = matched && s.writer->remote_reader_count() > 0;
      if (matched) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (!matched) {
      std::cerr << "record_throughput: the recorder did not match every writer within 20 s\n";
      code = 2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));

    // Samples.
    m::Odometry o;
    o.header().frame_id("world");
    m::PointCloud pcl;
    pcl.header().frame_id("world");
    pcl.sensor_pose_valid(true);
    const size_t floats = static_cast<size_t>(cloud_kb) * 1000 / 4;
    pcl.point_count(static_cast<uint32_t>(floats / 3));
    pcl.points_xyz_m().resize(floats);
    std::mt19937 rng(7);
    std::normal_distribution<float> noise(0.0f, 0.005f);
    m::Ping ping;
    ping.payload(std::vector<uint8_t>(100, 0x5a));

    const double cpu0 = cpu_seconds(recorder.pid());
    const auto t0 = Clock::now();
    const int64_t ticks = static_cast<int64_t>(std::llround(duration_s * odom_hz));
    const double cloud_every = odom_hz / cloud_hz, other_every = odom_hz / other_hz;
    double next_cloud = 0, next_other = 0;
    int64_t late_ticks = 0;
    for (int64_t k = 0; k < ticks && code == 0; ++k) {
      const auto due = t0 + std::chrono::nanoseconds(static_cast<int64_t>(k * 1e9 / odom_hz));
      if (Clock::now() > due + std::chrono::milliseconds(5)) ++late_ticks;
      std::this_thread::sleep_until(due);
      const int64_t stamp = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::system_clock::now().time_since_epoch())
                                .count();
      o.header().stamp_ns(stamp);
      o.header().seq(static_cast<uint32_t>(k));
      o.position_m().x(1e-3 * static_cast<double>(k));
      (odom.writer->write(&o) ? odom.published : odom.failed)++;
      if (k >= next_cloud) {
        next_cloud += cloud_every;
        // A depth-camera-like cloud: a 1 m-away wall with noise (realistic compressibility).
        auto& pts = pcl.points_xyz_m();
        const size_t n = pts.size() / 3, w = 200;
        for (size_t i = 0; i < n; ++i) {
          pts[3 * i] = 1.0f + noise(rng);
          pts[3 * i + 1] = 0.005f * static_cast<float>(i % w) - 0.5f;
          pts[3 * i + 2] = 0.005f * static_cast<float>(i / w);
        }
        pcl.header().stamp_ns(stamp);
        pcl.header().seq(static_cast<uint32_t>(cloud.published));
        (cloud.writer->write(&pcl) ? cloud.published : cloud.failed)++;
      }
      if (k >= next_other) {
        next_other += other_every;
        for (Stream* s : other) {
          ping.seq(s->published);
          ping.sent_ns(stamp);
          (s->writer->write(&ping) ? s->published : s->failed)++;
        }
      }
    }
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const double cpu1 = cpu_seconds(recorder.pid());
    std::this_thread::sleep_for(std::chrono::seconds(2));  // let the recorder drain its queue
    recorder.signal(SIGINT);
    recorder.wait();
    const int status = recorder.status();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::cerr << "record_throughput: recorder exited with status " << status << "\n";
      if (code == 0) code = 3;
    }

    // Read the file back.
    uint64_t compressed = 0, uncompressed = 0;
    std::map<std::string, uint64_t> in_file;
    try {
      hyfcq::mcap::McapReader reader(output);
      for (const auto& c : reader.chunks()) {
        compressed += c.compressed_size;
        uncompressed += c.uncompressed_size;
      }
      for (const auto& [id, st] : reader.channel_stats()) {
        auto it = reader.channels().find(id);
        if (it != reader.channels().end()) in_file[it->second.topic] += st.message_count;
      }
      const double file_mb = static_cast<double>(reader.file_size()) / 1e6;
      std::printf("publishing: %.1f s (%lld ticks more than 5 ms late)\n", wall,
                  static_cast<long long>(late_ticks));
      std::printf("%-28s %10s %10s %8s %8s\n", "topic", "published", "in file", "lost", "failed");
      uint64_t total_pub = 0, total_lost = 0;
      for (const auto& [name, s] : streams) {
        const uint64_t got = in_file.count(name) ? in_file[name] : 0;
        const uint64_t lost = s.published > got ? s.published - got : 0;
        total_pub += s.published;
        total_lost += lost;
        std::printf("%-28s %10llu %10llu %8llu %8llu\n", name.c_str(),
                    static_cast<unsigned long long>(s.published), static_cast<unsigned long long>(got),
                    static_cast<unsigned long long>(lost), static_cast<unsigned long long>(s.failed));
      }
      std::printf("total: %llu published, %llu lost (%.3f %%)\n",
                  static_cast<unsigned long long>(total_pub), static_cast<unsigned long long>(total_lost),
                  total_pub ? 100.0 * static_cast<double>(total_lost) / static_cast<double>(total_pub) : 0.0);
      std::printf("recorder CPU: %.1f %% of one core (%.2f s over %.1f s publishing)\n",
                  cpu1 >= 0 && cpu0 >= 0 ? 100.0 * (cpu1 - cpu0) / wall : -1.0, cpu1 - cpu0, wall);
      std::printf("written: %.1f MB in %.1f s = %.2f MB/s (uncompressed payload %.2f MB/s)\n", file_mb,
                  wall, file_mb / wall, static_cast<double>(uncompressed) / 1e6 / wall);
      std::printf("compression: %s, ratio %.2f (chunk uncompressed / compressed)\n", compression.c_str(),
                  compressed ? static_cast<double>(uncompressed) / static_cast<double>(compressed) : 0.0);
      if (total_lost > 0 && code == 0) code = 4;
    } catch (const std::exception& e) {
      std::cerr << "record_throughput: cannot read " << output << ": " << e.what() << "\n";
      code = 5;
    }
  }
  return code;
}
