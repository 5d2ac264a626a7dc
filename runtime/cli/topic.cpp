// hyfcq topic list | echo | hz | pub
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "cli.hpp"
#include "cli_util.hpp"
#include "hyfcq/runtime/security.hpp"
#include "hyfcq/runtime/clock.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/runtime/participant.hpp"
#include "hyfcq/runtime/raw_type.hpp"
#include "hyfcq/runtime/topic_registry.hpp"
#include "hyfcq/introspection/cdr_codec.hpp"
#include "hyfcq/introspection/type_registry.hpp"
#include "record_util.hpp"

namespace hyfcq::cli {

namespace rt = hyfcq::runtime;
namespace dds = eprosima::fastdds::dds;

namespace {

namespace v = hyfcq::runtime::validate;

/// The configuration of a verb's participant: its name, on `domain`.
rt::ParticipantConfig participant_config(const char* name, int domain) {
  rt::ParticipantConfig pc;
  pc.name = name;
  pc.domain_id = domain;
  return pc;
}

/// `topic pub --rate` [Hz]: one message per 100 s up to 1 kHz (the CLI writes from one thread).
const v::Bounds kPubRateHz{0.01, 1000.0};
/// `topic hz --window`: periods averaged.
const v::Bounds kHzWindow{1, 1e6};
/// Seconds of waits and timeouts given on the command line.
const v::Bounds kWaitS{0, 1e6};

/// Where a topic lives on DDS and how to read it.
struct Endpoint {
  std::string dds_name;
  std::string type_name;
  rt::QosProfile qos;
};

/// Looks the topic up in the table; otherwise waits for a writer to be discovered.
Endpoint resolve_endpoint(const std::string& name, double wait_s, int domain) {
  if (const rt::TopicInfo* info = rt::find_topic(name)) {
    return {info->dds_name, info->type_name, info->qos};
  }
  std::mutex mutex;
  std::condition_variable cv;
  Endpoint found;
  const std::string wanted = name.rfind("rt/", 0) == 0 ? name : "rt/" + name;
  rt::Participant participant(participant_config("hyfcq_cli_discovery", domain), [&](const rt::DiscoveryEvent& e) {
    if (e.kind != rt::DiscoveryEvent::Kind::kWriterDiscovered) return;
    if (e.topic_name != wanted && e.topic_name != name) return;
    std::lock_guard<std::mutex> lock(mutex);
    found.dds_name = e.topic_name;
    found.type_name = e.type_name;
    cv.notify_all();
  });
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  std::unique_lock<std::mutex> lock(mutex);
  while (found.dds_name.empty() && !stop_requested() && std::chrono::steady_clock::now() < end) {
    cv.wait_for(lock, std::chrono::milliseconds(50));
  }
  if (found.dds_name.empty()) {
    throw std::runtime_error("topic '" + name + "' is not in the topic table and no writer of it was discovered within " +
                             v::format_number(wait_s) + " s" + topic_hint(name) + " (see `hyfcq topic list`)");
  }
  found.qos = rt::QosProfile{rt::Reliability::kBestEffort, rt::Durability::kVolatile, 10, 0, 0, false};
  return found;
}

/// A raw reader on one topic; calls `on_sample` on the DDS thread.
class RawReader : public dds::DataReaderListener {
 public:
  using Callback = std::function<void(const rt::RawSample&, const dds::SampleInfo&)>;
  RawReader(rt::Participant& participant, const Endpoint& ep, Callback cb) : cb_(std::move(cb)) {
    dds::TypeSupport type(new rt::RawPubSubType(ep.type_name));
    dds::Topic* topic = participant.topic(ep.dds_name, type);
    subscriber_ = participant.subscriber();
    reader_ = subscriber_->create_datareader(topic, rt::make_reader_qos(ep.qos), this,
                                             dds::StatusMask::data_available());
    if (!reader_) throw std::runtime_error(rt::security::endpoint_error(participant, "a reader", ep.dds_name));
  }
  ~RawReader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  void on_data_available(dds::DataReader* reader) override {
    rt::RawSample sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) cb_(sample, info);
    }
  }

 private:
  Callback cb_;
  dds::Subscriber* subscriber_{nullptr};
  dds::DataReader* reader_{nullptr};
};

// ---------------------------------------------------------------- list

int topic_list(double wait_s, int domain, bool show_types) {
  struct Counts {
    std::string type;
    std::set<std::string> writers, readers;
  };
  std::mutex mutex;
  std::map<std::string, Counts> topics;
  rt::Participant participant(participant_config("hyfcq_cli_list", domain), [&](const rt::DiscoveryEvent& e) {
    std::lock_guard<std::mutex> lock(mutex);
    using K = rt::DiscoveryEvent::Kind;
    if (e.topic_name.empty()) return;
    Counts& c = topics[e.topic_name];
    c.type = e.type_name;
    if (e.kind == K::kWriterDiscovered) c.writers.insert(e.guid);
    if (e.kind == K::kWriterRemoved) c.writers.erase(e.guid);
    if (e.kind == K::kReaderDiscovered) c.readers.insert(e.guid);
    if (e.kind == K::kReaderRemoved) c.readers.erase(e.guid);
  });
  sleep_unless_stopped(std::chrono::duration<double>(wait_s));
  std::lock_guard<std::mutex> lock(mutex);
  if (topics.empty()) {
    std::cerr << "no topics discovered on domain " << participant.domain_id() << " within " << wait_s << " s\n";
    return 0;
  }
  size_t width = 10;
  for (const auto& [name, c] : topics) width = std::max(width, name.size() + 2);
  std::cout << std::left << std::setw(static_cast<int>(width)) << "topic" << std::setw(9) << "writers"
            << std::setw(9) << "readers" << (show_types ? "type" : "") << "\n";
  for (const auto& [name, c] : topics) {
    std::cout << std::left << std::setw(static_cast<int>(width)) << name << std::setw(9) << c.writers.size()
              << std::setw(9) << c.readers.size() << (show_types ? c.type : "") << "\n";
  }
  return 0;
}

// ---------------------------------------------------------------- hz

int topic_hz(const std::string& name, double duration_s, int window, int domain) {
  install_stop_signals();
  const Endpoint ep = resolve_endpoint(name, 3.0, domain);
  rt::Participant participant(participant_config("hyfcq_cli_hz", domain));
  std::mutex mutex;
  std::vector<int64_t> arrivals;
  uint64_t bytes = 0;
  RawReader reader(participant, ep, [&](const rt::RawSample& s, const dds::SampleInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    arrivals.push_back(rt::steady_now_ns());
    bytes += s.bytes.size();
    if (arrivals.size() > static_cast<size_t>(window) + 1) arrivals.erase(arrivals.begin());
  });
  const int64_t end = duration_s > 0 ? rt::steady_now_ns() + static_cast<int64_t>(duration_s * 1e9) : INT64_MAX;
  while (!stop_requested() && rt::steady_now_ns() < end) {
    if (!sleep_unless_stopped(std::chrono::seconds(1))) break;
    std::lock_guard<std::mutex> lock(mutex);
    if (arrivals.size() < 2) {
      std::cout << "no messages yet on " << ep.dds_name << "\n" << std::flush;
      continue;
    }
    std::vector<double> periods;
    for (size_t i = 1; i < arrivals.size(); ++i) periods.push_back((arrivals[i] - arrivals[i - 1]) / 1e9);
    double mean = 0;
    for (double p : periods) mean += p;
    mean /= periods.size();
    double var = 0;
    for (double p : periods) var += (p - mean) * (p - mean);
    const double stddev = std::sqrt(var / periods.size());
    const auto [mn, mx] = std::minmax_element(periods.begin(), periods.end());
    std::cout << std::fixed << std::setprecision(3) << "average rate: " << 1.0 / mean << " Hz  min "
              << *mn << " s  max " << *mx << " s  std dev " << stddev << " s  window "
              << periods.size() << "\n" << std::flush;
  }
  return 0;
}

// ---------------------------------------------------------------- echo

int topic_echo(const std::string& name, int count, double timeout_s, bool raw, int domain) {
  install_stop_signals();
  const Endpoint ep = resolve_endpoint(name, 3.0, domain);
  rt::Participant participant(participant_config("hyfcq_cli_echo", domain));
  std::mutex mutex;
  std::condition_variable cv;
  int printed = 0;
  std::string error;
  RawReader reader(participant, ep, [&](const rt::RawSample& s, const dds::SampleInfo&) {
    std::lock_guard<std::mutex> lock(mutex);
    if (count > 0 && printed >= count) return;
    std::ostringstream out;
    if (!raw) {
      try {
        const auto value = introspection::decode(record::embedded_registry(), ep.type_name, s.bytes.data(), s.bytes.size());
        out << introspection::to_yaml(value) << "---\n";
      } catch (const std::exception& e) {
        out << "# cannot decode " << s.bytes.size() << " bytes as " << ep.type_name << ": " << e.what() << "\n---\n";
      }
    }
    if (raw || out.str().empty()) {
      out << "# " << s.bytes.size() << " bytes\n";
      for (size_t i = 0; i < s.bytes.size(); ++i) {
        out << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(s.bytes[i])
            << ((i % 16 == 15) ? "\n" : " ");
      }
      out << std::dec << "\n---\n";
    }
    std::cout << out.str() << std::flush;
    ++printed;
    cv.notify_all();
  });
  std::unique_lock<std::mutex> lock(mutex);
  const auto deadline = std::chrono::steady_clock::now() +
                        (timeout_s > 0 ? std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                             std::chrono::duration<double>(timeout_s))
                                       : std::chrono::hours(24 * 365));
  while (!stop_requested() && (count <= 0 || printed < count)) {
    if (cv.wait_until(lock, std::min(deadline, std::chrono::steady_clock::now() + std::chrono::milliseconds(100))) ==
            std::cv_status::timeout &&
        std::chrono::steady_clock::now() >= deadline) {
      std::cerr << "hyfcq topic echo: timed out after " << timeout_s << " s with " << printed << " message(s)\n";
      return count > 0 ? 2 : 0;
    }
  }
  return 0;
}

// ---------------------------------------------------------------- pub

int topic_pub(const std::string& name, const std::string& yaml_text, double rate_hz, int count,
              double linger_s, int domain) {
  install_stop_signals();
  // No default message: an empty one would be a real command (a goal at the origin, zero
  // thrust); `'{}'` says "all fields zero" on purpose.
  if (yaml_text.empty()) {
    throw std::runtime_error("topic pub " + name + ": give the message as YAML, e.g. "
                             "'{goal_id: 1, position_m: {x: 4, y: 0, z: 0}}' (or '{}' for all fields zero)");
  }
  const Endpoint ep = resolve_endpoint(name, 3.0, domain);
  YAML::Node fields;
  try {
    fields = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(std::string("message is not valid YAML: ") + e.what());
  }
  rt::RawSample sample;
  sample.bytes = introspection::encode(record::embedded_registry(), ep.type_name, fields);
  rt::Participant participant(participant_config("hyfcq_cli_pub", domain));
  dds::TypeSupport type(new rt::RawPubSubType(ep.type_name));
  dds::Topic* topic = participant.topic(ep.dds_name, type);
  dds::DataWriter* writer = participant.publisher()->create_datawriter(topic, rt::make_writer_qos(ep.qos));
  if (!writer) throw std::runtime_error(rt::security::endpoint_error(participant, "a writer", ep.dds_name));
  // Give discovery a moment so a single message is not sent into the void.
  for (int i = 0; i < 200 && !stop_requested(); ++i) {
    dds::PublicationMatchedStatus st;
    writer->get_publication_matched_status(st);
    if (st.current_count > 0) break;
    sleep_unless_stopped(std::chrono::milliseconds(10));
  }
  // rate_hz is 0 (publish once) or within kPubRateHz (checked when parsed).
  const int total = count > 0 ? count : (rate_hz > 0 ? 0 : 1);
  int sent = 0;
  while (!stop_requested() && (total == 0 || sent < total)) {
    writer->write(&sample);
    ++sent;
    std::cerr << "publishing #" << sent << " on " << ep.dds_name << "\n";
    if (total != 0 && sent >= total) break;
    // --count without --rate: one message per second.
    if (!sleep_unless_stopped(std::chrono::duration<double>(1.0 / (rate_hz > 0 ? rate_hz : 1.0)))) break;
  }
  // Let reliable delivery finish before the writer goes away (a signal cuts it short).
  sleep_unless_stopped(std::chrono::duration<double>(linger_s));
  participant.publisher()->delete_datawriter(writer);
  return 0;
}

}  // namespace

void configure_topic(CLI::App* topic, Action& action) {
  topic->require_subcommand(1);
  auto domain = std::make_shared<int>(-1);
  topic->add_option("-d,--domain", *domain, "DDS domain id (default: $HYFCQ_DOMAIN_ID or 0)")->check(domain_id());

  auto* list = topic->add_subcommand("list", "Topics discovered on the domain with writer/reader counts");
  auto wait = std::make_shared<double>(2.0);
  auto types = std::make_shared<bool>(true);
  list->add_option("--wait", *wait, "seconds to listen to discovery")->check(number_in(kWaitS, "s"));
  list->add_flag("--types,!--no-types", *types, "show type names");
  list->callback([=, &action] { action = [=] { return topic_list(*wait, *domain, *types); }; });

  auto* echo = topic->add_subcommand("echo", "Print messages of a topic, decoded as YAML");
  auto name = std::make_shared<std::string>();
  auto count = std::make_shared<int>(0);
  auto once = std::make_shared<bool>(false);
  auto raw = std::make_shared<bool>(false);
  auto timeout = std::make_shared<double>(0.0);
  echo->add_option("topic", *name, "logical name (odometry) or DDS name (rt/fmu/out/vehicle_status)")->required();
  echo->add_option("-n,--count", *count, "exit after N messages")->check(number_in({0, 1e9}, "", true));
  echo->add_flag("--once", *once, "exit after the first message");
  echo->add_flag("--raw", *raw, "print bytes instead of decoding");
  echo->add_option("--timeout", *timeout, "give up after S seconds (exit 2 if --count not reached)")
      ->check(number_in(kWaitS, "s"));
  echo->callback([=, &action] {
    action = [=] { return topic_echo(*name, *once ? 1 : *count, *timeout, *raw, *domain); };
  });

  auto* hz = topic->add_subcommand("hz", "Measure the publishing rate of a topic");
  auto hz_name = std::make_shared<std::string>();
  auto duration = std::make_shared<double>(0.0);
  auto window = std::make_shared<int>(1000);
  hz->add_option("topic", *hz_name, "topic name")->required();
  hz->add_option("--duration", *duration, "stop after S seconds (0 = until Ctrl-C)")->check(number_in(kWaitS, "s"));
  hz->add_option("--window", *window, "number of periods averaged")->check(number_in(kHzWindow, "", true));
  hz->callback([=, &action] { action = [=] { return topic_hz(*hz_name, *duration, *window, *domain); }; });

  auto* pub = topic->add_subcommand(
      "pub", "Publish a message given as YAML (required; fields not given are zero); once unless --rate");
  auto pub_name = std::make_shared<std::string>();
  auto text = std::make_shared<std::string>();
  auto rate = std::make_shared<double>(0.0);
  auto pub_count = std::make_shared<int>(0);
  auto pub_once = std::make_shared<bool>(false);
  auto linger = std::make_shared<double>(0.5);
  pub->add_option("topic", *pub_name, "topic name")->required();
  pub->add_option("message", *text, "YAML, e.g. '{goal_id: 1, position_m: {x: 4, y: 0, z: 0}}' (required)")
      ->required();
  pub->add_option("-r,--rate", *rate, "publish repeatedly at this rate [Hz] until Ctrl-C or --count")
      ->check(number_in(kPubRateHz, "Hz"));
  pub->add_option("-n,--count", *pub_count, "number of messages (at --rate, else 1 Hz)")->check(number_in({1, 1e9}, "", true));
  pub->add_flag("--once", *pub_once, "publish one message and exit (default without --rate)");
  pub->add_option("--linger", *linger, "seconds to keep the writer after the last message")
      ->check(number_in({0, 3600}, "s"));
  pub->callback([=, &action] {
    action = [=] {
      return topic_pub(*pub_name, *text, *pub_once ? 0.0 : *rate, *pub_once ? 1 : *pub_count, *linger, *domain);
    };
  });
}

}  // namespace hyfcq::cli
