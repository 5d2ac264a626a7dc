// hyfcq bench latency: ping-pong round trips through the runtime (composed and two
// processes) and through raw Fast DDS with the same QoS, in one run.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "cli.hpp"
#include "verbs.hpp"
#include "hyfcq/runtime/child_process.hpp"
#include "hyfcq/runtime/clock.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/runtime/security.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::cli {

namespace rt = hyfcq::runtime;
namespace dds = eprosima::fastdds::dds;
using Ping = hyfcq_msgs::msg::Ping;

namespace {

/// Collects round-trip times: the sender stamps, the receiving side signals.
class RoundTrips {
 public:
  void expect(uint64_t seq) {
    std::lock_guard<std::mutex> lock(mutex_);
    expected_ = seq;
    got_ = false;
  }
  void arrived(uint64_t seq) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (seq == expected_) {
      got_ = true;
      arrival_ns_ = rt::steady_now_ns();
      cv_.notify_all();
    }
  }
  /// Waits for the pong of the expected seq; returns its arrival time or -1 on timeout.
  int64_t wait(int timeout_ms) {
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms), [this] { return got_; })) return -1;
    return arrival_ns_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  uint64_t expected_{~0ull};
  bool got_{false};
  int64_t arrival_ns_{0};
};

RoundTrips* g_trips = nullptr;

/// Pinger component: subscribes to pong; the bench thread publishes pings through it.
class BenchPinger final : public rt::Component {
 public:
  explicit BenchPinger(rt::Node& node)
      : pub_(node.create_publisher(rt::topics::kPing)),
        sub_(node.create_subscription(rt::topics::kPong, [](const Ping& p) {
          if (g_trips) g_trips->arrived(p.seq());
        })) {
    instance = this;
  }
  ~BenchPinger() override { instance = nullptr; }
  void send(const std::shared_ptr<const Ping>& p) { pub_.publish(p); }
  static inline BenchPinger* instance = nullptr;

 private:
  rt::Publisher<Ping> pub_;
  rt::SubscriptionPtr<Ping> sub_;
};
HYFCQ_REGISTER_COMPONENT(BenchPinger, "bench_pinger")

struct Result {
  std::string mode;
  size_t bytes;
  std::vector<double> rtt_us;
  int lost{0};
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

/// Runs warm-up + samples with `send(seq)`; returns RTTs.
Result measure(const std::string& mode, size_t bytes, int samples,
               const std::function<void(uint64_t)>& send) {
  RoundTrips trips;
  g_trips = &trips;
  Result r{mode, bytes, {}, 0};
  // Wait for the path to work (discovery), then warm up.
  uint64_t seq = 1;
  bool connected = false;
  for (int attempt = 0; attempt < 200 && !connected; ++attempt, ++seq) {
    trips.expect(seq);
    send(seq);
    connected = trips.wait(50) >= 0;
  }
  if (!connected) {
    g_trips = nullptr;
    throw std::runtime_error(mode + ": no pong within 10 s (is the peer running?)");
  }
  const int warmup = std::max(10, samples / 10);
  for (int i = 0; i < warmup + samples; ++i, ++seq) {
    trips.expect(seq);
    const int64_t t0 = rt::steady_now_ns();
    send(seq);
    const int64_t t1 = trips.wait(2000);
    if (i < warmup) continue;
    if (t1 < 0) {
      ++r.lost;
    } else {
      r.rtt_us.push_back((t1 - t0) / 1e3);
    }
  }
  g_trips = nullptr;
  return r;
}

std::shared_ptr<Ping> make_ping(size_t bytes) {
  auto p = std::make_shared<Ping>();
  p->payload().assign(bytes, 0xa5);
  return p;
}

Result bench_runtime(const std::string& mode, rt::ExecutorKind executor, bool with_local_pong,
                     size_t bytes, int samples, const rt::SecurityConfig& security = {}) {
  rt::SystemConfig sys;
  sys.participant_name = "bench_pinger";
  sys.executor = executor;
  sys.transport.security = security;
  sys.components.push_back({"bench_pinger", "bench_pinger", YAML::Node(), "defaults", "warn"});
  if (with_local_pong) sys.components.push_back({"pong", "pong", YAML::Node(), "defaults", "warn"});
  rt::Container container(sys);
  std::thread spin([&] { container.run(); });
  auto ping = make_ping(bytes);
  Result r;
  try {
    r = measure(mode, bytes, samples, [&](uint64_t seq) {
      auto p = std::make_shared<Ping>(*ping);
      p->seq(seq);
      BenchPinger::instance->send(p);
    });
  } catch (...) {
    container.stop();
    spin.join();
    throw;
  }
  container.stop();
  spin.join();
  return r;
}

/// Raw Fast DDS pong: replies from the listener callback (no runtime layer).
class RawPong : public dds::DataReaderListener {
 public:
  explicit RawPong(dds::DataWriter* writer) : writer_(writer) {}
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) writer_->write(&sample_);
    }
  }

 private:
  dds::DataWriter* writer_;
  Ping sample_;
};

/// Raw Fast DDS pinger side: counts pongs in the listener.
class RawPingListener : public dds::DataReaderListener {
 public:
  void on_data_available(dds::DataReader* reader) override {
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && g_trips) g_trips->arrived(sample_.seq());
    }
  }

 private:
  Ping sample_;
};

/// Plain Fast DDS entities with the topic table's QoS and the localhost transport.
struct RawSide {
  dds::DomainParticipant* participant{nullptr};
  dds::DataWriter* writer{nullptr};
  dds::DataReader* reader{nullptr};
  std::unique_ptr<dds::DataReaderListener> listener;
};

std::unique_ptr<rt::Participant> raw_participant(const std::string& name) {
  rt::ParticipantConfig pc;
  pc.name = name;
  return std::make_unique<rt::Participant>(pc);
}

void raw_endpoints(rt::Participant& p, const rt::TopicInfo& out, const rt::TopicInfo& in,
                   RawSide& side, bool pong) {
  dds::Topic* out_topic = p.topic(out.dds_name, dds::TypeSupport(new hyfcq_msgs::msg::PingPubSubType()));
  dds::Topic* in_topic = p.topic(in.dds_name, dds::TypeSupport(new hyfcq_msgs::msg::PingPubSubType()));
  side.writer = p.publisher()->create_datawriter(out_topic, rt::make_writer_qos(out.qos));
  if (pong) {
    side.listener = std::make_unique<RawPong>(side.writer);
  } else {
    side.listener = std::make_unique<RawPingListener>();
  }
  side.reader = p.subscriber()->create_datareader(in_topic, rt::make_reader_qos(in.qos), side.listener.get(),
                                                   dds::StatusMask::data_available());
}

/// Measures the round trips of pings written by the raw ping side's writer.
Result measure_raw(const std::string& mode, const RawSide& ping_side, size_t bytes, int samples) {
  auto ping = make_ping(bytes);
  return measure(mode, bytes, samples, [&](uint64_t seq) {
    ping->seq(seq);
    ping_side.writer->write(ping.get());
  });
}

Result bench_raw_inprocess(size_t bytes, int samples) {
  auto p = raw_participant("bench_raw");
  RawSide ping_side, pong_side;
  raw_endpoints(*p, rt::topics::kPong_info, rt::topics::kPing_info, pong_side, true);
  raw_endpoints(*p, rt::topics::kPing_info, rt::topics::kPong_info, ping_side, false);
  Result r = measure_raw("raw Fast DDS, same process", ping_side, bytes, samples);
  p->subscriber()->delete_datareader(ping_side.reader);
  p->subscriber()->delete_datareader(pong_side.reader);
  return r;
}

Result bench_raw_remote(size_t bytes, int samples) {
  auto p = raw_participant("bench_raw_ping");
  RawSide ping_side;
  raw_endpoints(*p, rt::topics::kPing_info, rt::topics::kPong_info, ping_side, false);
  Result r = measure_raw("raw Fast DDS, two processes", ping_side, bytes, samples);
  p->subscriber()->delete_datareader(ping_side.reader);
  return r;
}

/// Starts `argv`; the child dies with us.
rt::ChildProcess spawn(const std::vector<std::string>& args) {
  rt::SpawnOptions options;
  options.parent_death_signal = SIGTERM;
  return rt::ChildProcess::spawn(args, options);
}

void reap(rt::ChildProcess& child) {
  child.signal(SIGTERM);
  child.wait();
}

/// A throw-away keystore for the secure mode: enclaves bench_pinger and pong.
struct BenchKeystore {
  std::string root;
  std::string keystore;
  explicit BenchKeystore(const std::string& bin) {
    char tmpl[] = "/tmp/hyfcq_bench_keystore_XXXXXX";
    if (mkdtemp(tmpl) == nullptr) throw std::runtime_error("mkdtemp failed");
    root = tmpl;
    keystore = root + "/keystore";
    namespace sec = rt::security;
    sec::init_keystore(keystore);
    sec::EnclaveOptions pinger;
    pinger.topics.publish = {rt::topics::kPing_info.dds_name};
    pinger.topics.subscribe = {rt::topics::kPong_info.dds_name};
    sec::create_enclave(keystore, "bench_pinger", pinger);
    sec::EnclaveOptions pong;
    const sec::ToolResult d = sec::run_tool({bin + "/hyfcq-pong", "--describe-topics"},
                                            {{"HYFCQ_DOMAIN_ID", "232"}},
                                            {sec::kKeystoreEnv, sec::kEnclaveEnv});
    std::istringstream in(d.out);
    std::string kind, topic, type;
    while (in >> kind >> topic >> type) {
      (kind == "publish" ? pong.topics.publish : pong.topics.subscribe).insert(topic);
    }
    if (d.exit_code != 0 || pong.topics.publish.empty()) {
      throw std::runtime_error("cannot derive the topics of hyfcq-pong: " + d.err);
    }
    sec::create_enclave(keystore, "pong", pong);
  }
  ~BenchKeystore() {
    std::error_code ec;
    std::filesystem::remove_all(root, ec);
  }
};

int bench_latency(int samples_small, int samples_large, const std::vector<size_t>& sizes, bool json,
                  bool security) {
  std::vector<Result> results;
  const std::string bin = bin_dir();
  std::unique_ptr<BenchKeystore> keys;
  if (security) keys = std::make_unique<BenchKeystore>(bin);
  for (size_t bytes : sizes) {
    const int samples = bytes <= 4096 ? samples_small : samples_large;
    std::cerr << "bench: " << bytes << " B, " << samples << " samples per mode\n";
    results.push_back(bench_runtime("runtime composed, single-thread executor", rt::ExecutorKind::kSingle, true, bytes, samples));
    results.push_back(bench_runtime("runtime composed, isolated executor", rt::ExecutorKind::kIsolated, true, bytes, samples));
    results.push_back(bench_raw_inprocess(bytes, samples));
    {
      rt::ChildProcess pong = spawn({bin + "/hyfcq-pong", "--log-level", "warn"});
      results.push_back(bench_runtime("runtime, two processes", rt::ExecutorKind::kIsolated, false, bytes, samples));
      reap(pong);
    }
    {
      rt::ChildProcess pong = spawn({bin + "/hyfcq", "bench", "raw-pong"});
      results.push_back(bench_raw_remote(bytes, samples));
      reap(pong);
    }
    if (keys) {
      rt::ChildProcess pong = spawn({"/usr/bin/env", std::string(rt::security::kKeystoreEnv) + "=" + keys->keystore,
                                std::string(rt::security::kEnclaveEnv) + "=pong", bin + "/hyfcq-pong",
                                "--log-level", "warn"});
      results.push_back(bench_runtime("runtime, two processes, DDS-Security", rt::ExecutorKind::kIsolated,
                                      false, bytes, samples, rt::SecurityConfig{keys->keystore, "bench_pinger"}));
      reap(pong);
    }
  }
  if (json) {
    std::cout << "{\"latency\": [";
    for (size_t i = 0; i < results.size(); ++i) {
      const auto& r = results[i];
      std::cout << (i ? ", " : "") << "{\"mode\": \"" << r.mode << "\", \"bytes\": " << r.bytes
                << ", \"samples\": " << r.rtt_us.size() << ", \"lost\": " << r.lost
                << ", \"p50_us\": " << percentile(r.rtt_us, 0.5) << ", \"p99_us\": " << percentile(r.rtt_us, 0.99) << "}";
    }
    std::cout << "]}\n";
    return 0;
  }
  std::cout << std::left << std::setw(44) << "mode" << std::right << std::setw(9) << "bytes" << std::setw(9)
            << "samples" << std::setw(6) << "lost" << std::setw(12) << "p50 [us]" << std::setw(12) << "p99 [us]"
            << std::setw(14) << "p50 / raw" << "\n";
  for (const auto& r : results) {
    // Ratio to raw Fast DDS in the same setting (same process or two processes).
    const bool remote = r.mode.find("two processes") != std::string::npos;
    double raw_p50 = std::nan("");
    for (const auto& o : results) {
      if (o.bytes == r.bytes && o.mode.rfind("raw", 0) == 0 &&
          (o.mode.find("two processes") != std::string::npos) == remote) {
        raw_p50 = percentile(o.rtt_us, 0.5);
      }
    }
    std::cout << std::left << std::setw(44) << r.mode << std::right << std::setw(9) << r.bytes << std::setw(9)
              << r.rtt_us.size() << std::setw(6) << r.lost << std::fixed << std::setprecision(1) << std::setw(12)
              << percentile(r.rtt_us, 0.5) << std::setw(12) << percentile(r.rtt_us, 0.99) << std::setprecision(2)
              << std::setw(14) << percentile(r.rtt_us, 0.5) / raw_p50 << "\n";
  }
  // DDS-Security cost: secure vs plain runtime between two processes, same run.
  for (const auto& s : results) {
    if (s.mode != "runtime, two processes, DDS-Security") continue;
    for (const auto& p : results) {
      if (p.mode != "runtime, two processes" || p.bytes != s.bytes) continue;
      std::cout << "security " << s.bytes << " B: secure / plain p50 " << std::setprecision(2)
                << percentile(s.rtt_us, 0.5) / percentile(p.rtt_us, 0.5) << ", p99 "
                << percentile(s.rtt_us, 0.99) / percentile(p.rtt_us, 0.99) << "\n";
    }
  }
  return 0;
}

int raw_pong_main() {
  auto p = raw_participant("bench_raw_pong");
  RawSide side;
  raw_endpoints(*p, rt::topics::kPong_info, rt::topics::kPing_info, side, true);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  int sig = 0;
  sigwait(&set, &sig);
  p->subscriber()->delete_datareader(side.reader);
  return 0;
}

}  // namespace

void configure_bench(CLI::App* bench, Action& action) {
  bench->require_subcommand(1);
  auto* latency = bench->add_subcommand("latency", "Ping-pong round trip: runtime vs raw Fast DDS, composed and two processes");
  auto small = std::make_shared<int>(2000);
  auto large = std::make_shared<int>(200);
  auto sizes = std::make_shared<std::vector<size_t>>(std::vector<size_t>{64, 1 << 20});
  auto json = std::make_shared<bool>(false);
  auto security = std::make_shared<bool>(false);
  latency->add_option("--samples", *small, "samples per mode for small payloads");
  latency->add_flag("--security", *security,
                    "also measure two processes with DDS-Security (temporary keystore) and print "
                    "the secure / plain ratios");
  latency->add_option("--samples-large", *large, "samples per mode for payloads > 4 KiB");
  latency->add_option("--sizes", *sizes, "payload sizes in bytes")->delimiter(',');
  latency->add_flag("--json", *json, "print one JSON object");
  latency->callback([=, &action] { action = [=] { return bench_latency(*small, *large, *sizes, *json, *security); }; });
  auto* raw_pong = bench->add_subcommand("raw-pong", "Internal: raw Fast DDS pong peer of `bench latency`");
  raw_pong->group("");
  raw_pong->callback([&action] { action = [] { return raw_pong_main(); }; });
}

}  // namespace hyfcq::cli
