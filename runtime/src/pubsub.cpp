#include "hyfcq/runtime/pubsub.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "hyfcq/runtime/security.hpp"
#include "publish_stats.hpp"

namespace hyfcq::runtime::detail {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;


bool from_participant(const Participant& participant, const dds::SampleInfo& info) {
  const rtps::GUID_t guid = rtps::iHandle2GUID(info.publication_handle);
  return guid.guidPrefix == participant.guid_prefix();
}

// ---------------------------------------------------------------- writer registry

namespace {

/// Live writers (for the start gate) and publication counts per participant and topic (for
/// the publish report; kept after the writers are gone).
struct WriterRegistry {
  std::mutex mutex;
  std::set<WriterCore*> writers;
  std::map<const Participant*, std::map<std::string, TopicPublishCounts>> counts;
};

WriterRegistry& writer_registry() {
  static WriterRegistry* r = new WriterRegistry;  // never destroyed: writers may outlive statics
  return *r;
}

enum class Counted { kPublished, kDdsWritten, kDdsWriteFailed };

void count_publication(const Participant& p, const std::string& topic, Counted what) {
  WriterRegistry& r = writer_registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  TopicPublishCounts& c = r.counts[&p][topic];
  switch (what) {
    case Counted::kPublished: ++c.published; break;
    case Counted::kDdsWritten: ++c.dds_written; break;
    case Counted::kDdsWriteFailed: ++c.dds_write_failed; break;
  }
}

}  // namespace

bool publish_counting_enabled() {
  static const bool on = std::getenv(kPublishReportEnv) != nullptr;
  return on;
}

std::map<std::string, TopicPublishCounts> publish_counts(const Participant& participant) {
  WriterRegistry& r = writer_registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  auto it = r.counts.find(&participant);
  return it == r.counts.end() ? std::map<std::string, TopicPublishCounts>{} : it->second;
}

std::vector<std::string> wait_for_remote_readers(const Participant& participant, double timeout_s,
                                                 int min_readers) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    std::set<std::string> unmatched;
    {
      WriterRegistry& r = writer_registry();
      std::lock_guard<std::mutex> lock(r.mutex);
      for (WriterCore* w : r.writers) {
        if (&w->participant() == &participant && w->remote_reader_count() < min_readers) {
          unmatched.insert(w->topic().dds_name);
        }
      }
    }
    if (unmatched.empty() || std::chrono::steady_clock::now() >= deadline) {
      return {unmatched.begin(), unmatched.end()};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

namespace {

/// The number in environment variable `name`, `fallback` if unset; throws unless >= `min`.
double env_number(const char* name, double fallback, double min) {
  const char* env = std::getenv(name);
  if (env == nullptr || *env == '\0') return fallback;
  char* end = nullptr;
  const double v = std::strtod(env, &end);
  if (end == env || *end != '\0' || !(v >= min)) {
    throw std::runtime_error(std::string(name) + "='" + env + "': expected a number >= " + std::to_string(min));
  }
  return v;
}

}  // namespace

void start_gate_from_env(const Participant& participant) {
  const double timeout_s = env_number(kWaitForRemoteReadersEnv, 0.0, 0.0);
  if (timeout_s == 0.0) return;
  const int min_readers = static_cast<int>(env_number(kWaitForRemoteReadersMinEnv, 1.0, 1.0));
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::string> unmatched = wait_for_remote_readers(participant, timeout_s, min_readers);
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (unmatched.empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(kRemoteMatchSettleMs));
    std::cerr << participant.name() << ": every writer matched " << min_readers << " remote reader(s) after "
              << waited_s << " s; starting\n";
  } else {
    std::cerr << participant.name() << ": warning: after " << timeout_s << " s, " << unmatched.size()
              << " topic(s) with fewer than " << min_readers << " remote reader(s):";
    for (const auto& t : unmatched) std::cerr << " " << t;
    std::cerr << "; starting anyway\n";
  }
}

bool write_publish_report_from_env(const Participant& participant) {
  const char* path = std::getenv(kPublishReportEnv);
  if (path == nullptr || *path == '\0') return true;
  std::ofstream out(path);
  out << "# publications of this process's writers per DDS topic (" << kPublishReportEnv << ")\n"
      << "participant: " << participant.name() << "\ntopics:\n";
  for (const auto& [topic, c] : publish_counts(participant)) {
    out << "  " << topic << ": {published: " << c.published << ", dds_written: " << c.dds_written
        << ", dds_write_failed: " << c.dds_write_failed << "}\n";
  }
  out.flush();
  if (!out) {
    std::cerr << participant.name() << ": error: cannot write the publish report " << path << " ("
              << kPublishReportEnv << ")\n";
    return false;
  }
  return true;
}

// ---------------------------------------------------------------- WriterCore

class WriterCore::Listener : public dds::DataWriterListener {
 public:
  Listener(const Participant& participant, std::atomic<int>& remote)
      : participant_(participant), remote_(remote) {}

  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& status) override {
    const rtps::GUID_t reader = rtps::iHandle2GUID(status.last_subscription_handle);
    if (reader.guidPrefix == participant_.guid_prefix()) return;  // our own process
    std::lock_guard<std::mutex> lock(mutex_);
    if (status.current_count_change > 0) {
      remote_set_.insert(reader);
    } else if (status.current_count_change < 0) {
      remote_set_.erase(reader);
    }
    remote_.store(static_cast<int>(remote_set_.size()));
  }

 private:
  const Participant& participant_;
  std::atomic<int>& remote_;
  std::mutex mutex_;
  std::set<rtps::GUID_t> remote_set_;
};

WriterCore::WriterCore(Participant& participant, const TopicInfo& topic, dds::TypeSupport type)
    : participant_(participant), topic_(topic) {
  dds::Topic* t = participant_.topic(topic.dds_name, type);
  listener_ = std::make_unique<Listener>(participant_, remote_readers_);
  writer_ = participant_.publisher()->create_datawriter(t, make_writer_qos(topic.qos), listener_.get(),
                                                        dds::StatusMask::publication_matched());
  if (writer_ == nullptr) {
    throw std::runtime_error(security::endpoint_error(participant_, "DataWriter", topic.dds_name));
  }
  participant_.bus().add_publisher(topic.dds_name);
  participant_.note_topic_use(topic.dds_name, type.get_type_name(), true);
  WriterRegistry& r = writer_registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.writers.insert(this);
}

WriterCore::~WriterCore() {
  {
    WriterRegistry& r = writer_registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    r.writers.erase(this);
  }
  participant_.bus().remove_publisher(topic_.dds_name);
  if (writer_ != nullptr) {
    writer_->set_listener(nullptr);
    participant_.publisher()->delete_datawriter(writer_);
  }
}

// Publisher::publish calls needs_dds_write() exactly once per message: it counts publications.
bool WriterCore::needs_dds_write() const {
  if (publish_counting_enabled()) count_publication(participant_, topic_.dds_name, Counted::kPublished);
  return topic_.qos.durability == Durability::kTransientLocal || remote_readers_.load() > 0;
}

bool WriterCore::write(void* sample) {
  const bool ok = writer_->write(sample);
  if (publish_counting_enabled()) count_publication(participant_, topic_.dds_name, ok ? Counted::kDdsWritten : Counted::kDdsWriteFailed);
  return ok;
}

// ---------------------------------------------------------------- ReaderCore

class ReaderCore::Listener : public dds::DataReaderListener {
 public:
  explicit Listener(SampleSink* sink) : sink_(sink) {}
  void on_data_available(dds::DataReader* reader) override { sink_->on_dds_data(reader); }
  void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& status) override {
    sink_->on_liveliness(status.alive_count > 0);
  }

 private:
  SampleSink* sink_;
};

ReaderCore::ReaderCore(Participant& participant, const TopicInfo& topic, dds::TypeSupport type,
                       SampleSink* sink)
    : participant_(participant) {
  dds::Topic* t = participant_.topic(topic.dds_name, type);
  listener_ = std::make_unique<Listener>(sink);
  reader_ = participant_.subscriber()->create_datareader(
      t, make_reader_qos(topic.qos), listener_.get(),
      dds::StatusMask(dds::StatusMask::data_available() << dds::StatusMask::liveliness_changed()));
  if (reader_ == nullptr) {
    throw std::runtime_error(security::endpoint_error(participant_, "DataReader", topic.dds_name));
  }
  participant_.note_topic_use(topic.dds_name, type.get_type_name(), false);
}

ReaderCore::~ReaderCore() {
  if (reader_ != nullptr) {
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
  }
}

// ---------------------------------------------------------------- corruption

bool corrupt_roundtrip(dds::TopicDataType& type, FaultInjector& injector, const void* in, void* out) {
  void* src = const_cast<void*>(in);
  const uint32_t size = type.getSerializedSizeProvider(src)();
  rtps::SerializedPayload_t payload(size);
  if (!type.serialize(src, &payload)) return false;
  injector.corrupt(payload.data, payload.length);
  try {
    return type.deserialize(&payload, out);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace hyfcq::runtime::detail
