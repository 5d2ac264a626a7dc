// hyfcq record | replay | bag info | bag recover: DDS recordings in MCAP (viewable in Foxglove).
//
// Recorder threads:
//  - DDS listener threads take raw samples (CDR with its encapsulation header, never decoded)
//    and append them to a queue, stamped with the receive time;
//  - the writer thread drains the queue into the McapWriter, closes chunks that are due
//    (flush_if_due), splits files and writes the per-file `hyfcq_recording` metadata;
//  - the main thread turns discovery events into readers and prints the progress line.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/rtps/common/WriteParams.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "cli.hpp"
#include "cli_util.hpp"
#include "hyfcq/introspection/type_registry.hpp"
#include "hyfcq/mcap/reader.hpp"
#include "hyfcq/mcap/tools.hpp"
#include "hyfcq/mcap/writer.hpp"
#include "hyfcq/runtime/security.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/runtime/participant.hpp"
#include "hyfcq/runtime/raw_type.hpp"
#include "hyfcq/runtime/topic_registry.hpp"
#include "record_util.hpp"

namespace hyfcq::cli {

namespace rt = hyfcq::runtime;
namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
namespace mc = hyfcq::mcap;
using record::ChannelQos;

namespace {

namespace v = hyfcq::runtime::validate;

std::string megabytes(uint64_t bytes) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << static_cast<double>(bytes) / 1e6 << " MB";
  return out.str();
}

// ================================================================ recorder

/// zstd level of the chunks. On record_throughput's mix (20 s runs here): level 3 ratio 2.52 at
/// 14.4 % of a core, level 1 ratio 2.14 at 10.9 %; both far below the 25 % goal, so the
/// smaller files win.
constexpr int kDefaultZstdLevel = 3;
/// UDP receive buffer of the recorder's participant: best-effort samples arrive over UDP
/// loopback, and the OS default (208 KiB) holds less than one 300 kB depth cloud, so a
/// recorder thread that is not scheduled for a moment lost samples. 4 MiB (this machine's
/// net.core.rmem_max; the kernel caps larger values) bridges ~0.4 s of the benchmark's load.
constexpr uint32_t kRecorderUdpReceiveBufferBytes = 4u << 20;

/// Options of `hyfcq record`.
struct RecordOptions {
  std::string output;
  std::vector<std::string> topics;
  bool all{false};
  std::string exclude;
  double max_size_mb{0.0};
  double max_duration_s{0.0};
  double duration_s{0.0};
  double chunk_interval_s{1.0};
  std::string compression{"zstd"};
  int zstd_level{kDefaultZstdLevel};
  int domain{-1};
  bool force{false};  ///< replace existing output files
};

/// Every file a recording may write: the output, or its split parts (checked up front so a
/// split never fails half-way on an old part).
constexpr unsigned kSplitPartsChecked = 1000;

/// Refuses existing outputs unless `force` (outputs never overwrite).
void check_record_outputs(const RecordOptions& o) {
  const bool split = o.max_size_mb > 0 || o.max_duration_s > 0;
  if (!split) {
    refuse_to_overwrite(o.output, o.force, "recording");
    return;
  }
  for (unsigned i = 0; i < kSplitPartsChecked; ++i) refuse_to_overwrite(record::split_path(o.output, i), o.force, "recording part");
}

/// Topic names that are not in the table but close to a table name are typos ("odomtery"):
/// an error with the nearest names. Other names are topics outside the table (recorded when a
/// writer appears), said once.
void check_record_topics(const std::vector<std::string>& topics) {
  for (const auto& t : topics) {
    if (rt::find_topic(t) != nullptr) continue;
    const std::string hint = topic_hint(t);
    if (!hint.empty()) {
      throw std::invalid_argument("topic '" + t + "' is not in the topic table" + hint +
                                  "; give a topic outside the table by its DDS name (rt/...)");
    }
    std::cerr << "hyfcq record: note: '" << t << "' is not in the topic table; it is recorded when a writer of it appears\n";
  }
}

/// The writer thread's batch period, and the queued bytes that wake it earlier.
constexpr std::chrono::milliseconds kWriterPeriod{20};
constexpr uint64_t kQueueWakeBytes = 8ull << 20;
/// Beyond this much queued (the disk fell behind), samples are dropped and counted as lost.
constexpr uint64_t kQueueMaxBytes = 512ull << 20;

/// Per-topic counters shared by its reader (DDS threads) and the writer thread.
struct TopicCounters {
  std::atomic<uint64_t> received{0};
  std::atomic<uint64_t> lost{0};  ///< DDS sample-lost/rejected events + recorder queue overflow
};

/// One received sample waiting for the writer thread.
struct QueuedMessage {
  uint16_t channel_id{0};
  uint64_t log_time_ns{0};
  uint64_t publish_time_ns{0};
  std::vector<uint8_t> data;
};

/// The queue between the DDS threads and the writer thread. Bounded in bytes: beyond
/// `max_bytes` samples are dropped and counted as lost (the disk cannot keep up).
/// The writer thread drains it in batches on its own period; a push wakes it only when
/// `wake_bytes` are waiting (or at close), so the DDS receive threads, which must never be held
/// up (a best-effort sample that finds the transport's queue full is lost), make no syscall per
/// sample and the writer thread does not switch in for every message.
class MessageQueue {
 public:
  MessageQueue(uint64_t max_bytes, uint64_t wake_bytes) : max_bytes_(max_bytes), wake_bytes_(wake_bytes) {}

  /// Stamps the receive time under the lock, so queue order is log-time order.
  void push(uint16_t channel_id, uint64_t publish_time_ns, std::vector<uint8_t>&& data,
            TopicCounters& counters) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (bytes_ + data.size() > max_bytes_) {
      counters.lost.fetch_add(1);
      return;
    }
    const bool wake = bytes_ < wake_bytes_ && bytes_ + data.size() >= wake_bytes_;
    bytes_ += data.size();
    counters.received.fetch_add(1);
    queue_.push_back(QueuedMessage{channel_id, record::wall_now_ns(), publish_time_ns, std::move(data)});
    if (wake) cv_.notify_one();
  }

  /// Waits `period` (less if `wake_bytes` are queued or the queue closes), then moves
  /// everything queued into `out`.
  void drain(std::deque<QueuedMessage>& out, std::chrono::milliseconds period) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, period, [this] { return bytes_ >= wake_bytes_ || closed_; });
    out.swap(queue_);
    bytes_ = 0;
  }

  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<QueuedMessage> queue_;
  uint64_t bytes_{0};
  uint64_t max_bytes_;
  uint64_t wake_bytes_;
  bool closed_{false};
};

/// A raw DataReader on one topic feeding the queue.
class TopicReader final : public dds::DataReaderListener {
 public:
  TopicReader(rt::Participant& participant, const std::string& dds_name, const std::string& type_name,
              const ChannelQos& qos, uint16_t channel_id, MessageQueue& queue,
              std::shared_ptr<TopicCounters> counters)
      : qos_(qos), channel_id_(channel_id), queue_(queue), counters_(std::move(counters)) {
    dds::TypeSupport type(new rt::RawPubSubType(type_name));
    dds::Topic* topic = participant.topic(dds_name, type);
    subscriber_ = participant.subscriber();
    // The recorder takes samples as they arrive; a deeper history than the writer's only
    // absorbs bursts while the listener thread is busy.
    ChannelQos reader_qos = qos;
    reader_qos.depth = std::max(reader_qos.depth, 100);
    dds::DataReaderQos rq = rt::make_reader_qos(record::to_profile(reader_qos));
    reader_ = subscriber_->create_datareader(
        topic, rq, this,
        dds::StatusMask::data_available() << dds::StatusMask::sample_lost() << dds::StatusMask::sample_rejected());
    if (reader_ == nullptr) {
      throw std::runtime_error(rt::security::endpoint_error(participant, "a reader", dds_name));
    }
  }
  ~TopicReader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  TopicReader(const TopicReader&) = delete;
  TopicReader& operator=(const TopicReader&) = delete;

  const ChannelQos& qos() const { return qos_; }

  void on_data_available(dds::DataReader* reader) override {
    rt::RawSample sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const int64_t source_ns = info.source_timestamp.to_ns();
      queue_.push(channel_id_, source_ns > 0 ? static_cast<uint64_t>(source_ns) : 0, std::move(sample.bytes),
                  *counters_);
      sample.bytes.clear();
    }
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& status) override {
    if (status.total_count_change > 0) counters_->lost.fetch_add(static_cast<uint64_t>(status.total_count_change));
  }
  void on_sample_rejected(dds::DataReader*, const eprosima::fastrtps::SampleRejectedStatus& status) override {
    counters_->lost.fetch_add(status.total_count_change);
  }

 private:
  ChannelQos qos_;
  uint16_t channel_id_;
  MessageQueue& queue_;
  std::shared_ptr<TopicCounters> counters_;
  dds::Subscriber* subscriber_{nullptr};
  dds::DataReader* reader_{nullptr};
};

/// What the file needs to know about a recorded topic.
struct ChannelDef {
  mc::Channel channel;           ///< id, schema id, topic, encoding, metadata
  std::optional<mc::Schema> schema;
  std::shared_ptr<TopicCounters> counters;
};

class Recorder {
 public:
  explicit Recorder(RecordOptions options)
      : options_(std::move(options)),
        selection_(options_.topics, options_.all, options_.exclude),
        queue_(kQueueMaxBytes, kQueueWakeBytes) {
    if (!options_.all && options_.topics.empty()) {
      throw std::invalid_argument("nothing to record: name topics or pass --all");
    }
    check_record_topics(options_.topics);
    check_record_outputs(options_);
    if (options_.compression != "zstd" && options_.compression != "none") {
      throw std::invalid_argument("--compression must be zstd or none, not '" + options_.compression + "'");
    }
    if (options_.chunk_interval_s <= 0) throw std::invalid_argument("--chunk-interval must be > 0");
    split_ = options_.max_size_mb > 0 || options_.max_duration_s > 0;
    writer_options_.compression = options_.compression == "zstd" ? mc::Compression::kZstd : mc::Compression::kNone;
    if (options_.zstd_level < 1 || options_.zstd_level > 19) {
      throw std::invalid_argument("--zstd-level must be in 1..19, not " + std::to_string(options_.zstd_level));
    }
    writer_options_.zstd_level = options_.zstd_level;
    writer_options_.chunk_interval_ns = static_cast<uint64_t>(options_.chunk_interval_s * 1e9);
    writer_options_.library = "hyfcq record";
    writer_options_.exclusive = !options_.force;  // and O_EXCL against a file that appeared since
    if (options_.max_size_mb > 0) {
      // Files grow by whole chunks: keep chunks small against the split size.
      const auto split_bytes = static_cast<uint64_t>(options_.max_size_mb * 1e6);
      writer_options_.chunk_size_bytes = std::clamp<uint64_t>(split_bytes / 8, 16 * 1024, writer_options_.chunk_size_bytes);
    }
  }

  /// Stops a recording left running by an exception (the file is still closed properly).
  ~Recorder() {
    if (writer_thread_.joinable()) stop();
  }
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  int run() {
    open_file();  // fail early on a bad path, before any DDS traffic
    rt::ParticipantConfig pc;
    pc.name = "hyfcq_record";
    pc.domain_id = options_.domain;
    pc.transport.udp_receive_buffer_bytes = kRecorderUdpReceiveBufferBytes;
    participant_ = std::make_unique<rt::Participant>(pc, [this](const rt::DiscoveryEvent& e) {
      if (e.kind != rt::DiscoveryEvent::Kind::kWriterDiscovered) return;
      std::lock_guard<std::mutex> lock(events_mutex_);
      events_.push_back(e);
    });
    const std::string first_path = current_path_;
    writer_thread_ = std::thread([this] { writer_loop(); });
    // Table topics are subscribed at once, so their first samples are not missed while the
    // writer is being discovered; other topics are subscribed when a writer appears.
    for (const std::string& name : selection_.table_topics()) {
      const rt::TopicInfo* info = rt::find_topic(name);
      subscribe(info->dds_name, info->type_name, record::from_profile(info->qos));
    }
    std::cerr << "hyfcq record: recording " << (selection_.all() ? "all topics" : "the selected topics") << " on domain "
              << participant_->domain_id() << " to " << first_path << " (" << readers_.size()
              << " table topic(s) subscribed; Ctrl-C to stop)\n"
              << std::flush;

    const auto start = std::chrono::steady_clock::now();
    auto next_progress = start + std::chrono::seconds(1);
    while (!stop_requested() && !writer_failed_) {
      handle_discovery();
      const auto now = std::chrono::steady_clock::now();
      if (options_.duration_s > 0 && now - start >= std::chrono::duration<double>(options_.duration_s)) break;
      if (now >= next_progress) {
        print_progress(false);
        next_progress += std::chrono::seconds(1);
      }
      sleep_unless_stopped(std::chrono::milliseconds(50));
    }
    stop();
    print_progress(true);
    if (writer_failed_) {
      std::cerr << "hyfcq record: error: " << writer_error_ << "\n";
      return 1;
    }
    std::cerr << "hyfcq record: wrote " << total_messages_.load() << " message(s) on " << channel_count()
              << " topic(s), " << total_lost() << " lost, to " << files_.size() << " file(s):";
    for (const auto& f : files_) std::cerr << " " << f;
    std::cerr << "\n";
    return 0;
  }

 private:
  /// Stops the DDS side first, then lets the writer drain the queue and close the file.
  void stop() {
    {
      std::lock_guard<std::mutex> lock(readers_mutex_);
      readers_.clear();
    }
    participant_.reset();
    stopping_ = true;
    queue_.close();
    writer_thread_.join();
  }

  // ------------------------------------------------------------ subscriptions (main thread)

  void handle_discovery() {
    std::vector<rt::DiscoveryEvent> events;
    {
      std::lock_guard<std::mutex> lock(events_mutex_);
      events.swap(events_);
    }
    for (const auto& e : events) {
      if (!selection_.matches(e.topic_name)) continue;
      const ChannelQos writer_qos{e.reliable, e.transient_local, 10};
      std::lock_guard<std::mutex> lock(readers_mutex_);
      auto it = readers_.find(e.topic_name);
      if (it == readers_.end()) {
        ChannelQos qos = writer_qos;
        if (const rt::TopicInfo* info = rt::find_topic(e.topic_name)) qos.depth = info->qos.history_depth;
        subscribe_locked(e.topic_name, e.type_name, qos);
        continue;
      }
      const ChannelDef& def = channels_.at(it->second.channel_id);
      if (def.channel.metadata.at("dds_type") != e.type_name) {
        std::cerr << "hyfcq record: warning: writer " << e.guid << " on " << e.topic_name << " has type "
                  << e.type_name << ", recording " << def.channel.metadata.at("dds_type") << "; ignored\n";
        continue;
      }
      // A reader must not ask for more than any writer offers, or it does not match that
      // writer: weaken it (this recreates the reader; its channel stays the same).
      ChannelQos qos = it->second.reader->qos();
      const bool weaker = (qos.reliable && !writer_qos.reliable) || (qos.transient_local && !writer_qos.transient_local);
      if (!weaker) {
        if (!it->second.writer_seen) update_channel_qos(it->second.channel_id, {writer_qos.reliable, writer_qos.transient_local, qos.depth});
        it->second.writer_seen = true;
        continue;
      }
      qos.reliable = qos.reliable && writer_qos.reliable;
      qos.transient_local = qos.transient_local && writer_qos.transient_local;
      const uint16_t id = it->second.channel_id;
      it->second.reader.reset();
      it->second.reader = std::make_unique<TopicReader>(*participant_, e.topic_name, e.type_name, qos, id, queue_,
                                                        channels_.at(id).counters);
      if (!it->second.writer_seen) update_channel_qos(id, qos);
      it->second.writer_seen = true;
    }
  }

  void subscribe(const std::string& dds_name, const std::string& type_name, const ChannelQos& qos) {
    std::lock_guard<std::mutex> lock(readers_mutex_);
    subscribe_locked(dds_name, type_name, qos);
  }

  void subscribe_locked(const std::string& dds_name, const std::string& type_name, const ChannelQos& qos) {
    const uint16_t id = add_channel_def(dds_name, type_name, qos);
    try {
      Subscription s;
      s.channel_id = id;
      s.reader = std::make_unique<TopicReader>(*participant_, dds_name, type_name, qos, id, queue_,
                                               channels_.at(id).counters);
      readers_.emplace(dds_name, std::move(s));
    } catch (const std::exception& e) {
      std::cerr << "hyfcq record: warning: cannot record " << dds_name << ": " << e.what() << "\n";
    }
  }

  uint16_t add_channel_def(const std::string& dds_name, const std::string& type_name, const ChannelQos& qos) {
    std::lock_guard<std::mutex> lock(channels_mutex_);
    ChannelDef def;
    def.channel.id = static_cast<uint16_t>(channels_.size() + 1);
    def.channel.topic = dds_name;
    def.channel.message_encoding = "cdr";
    def.channel.metadata = {{"dds_type", type_name}, {"qos", record::format_qos(qos)}};
    def.counters = std::make_shared<TopicCounters>();
    if (auto schema = record::find_schema(record::embedded_registry(), rt::registered_idl(), type_name)) {
      auto sit = schema_ids_.find(schema->name);
      if (sit == schema_ids_.end()) sit = schema_ids_.emplace(schema->name, static_cast<uint16_t>(schema_ids_.size() + 1)).first;
      def.schema = mc::Schema{sit->second, schema->name, schema->encoding,
                              std::vector<uint8_t>(schema->data.begin(), schema->data.end())};
      def.channel.schema_id = sit->second;
    } else {
      std::cerr << "hyfcq record: warning: no IDL for type " << type_name << " of " << dds_name
                << "; its channel has no schema (Foxglove shows it undecoded)\n";
    }
    const uint16_t id = def.channel.id;
    channels_.emplace(id, std::move(def));
    return id;
  }

  /// Records the QoS of the first discovered writer in the channel (while not yet in a file).
  void update_channel_qos(uint16_t id, const ChannelQos& qos) {
    std::lock_guard<std::mutex> lock(channels_mutex_);
    ChannelDef& def = channels_.at(id);
    if (def.counters->received.load() == 0) def.channel.metadata["qos"] = record::format_qos(qos);
  }

  size_t channel_count() {
    std::lock_guard<std::mutex> lock(channels_mutex_);
    size_t n = 0;
    for (const auto& [id, def] : channels_) n += def.counters->received.load() > 0 ? 1 : 0;
    return n;
  }

  uint64_t total_lost() {
    std::lock_guard<std::mutex> lock(channels_mutex_);
    uint64_t n = 0;
    for (const auto& [id, def] : channels_) n += def.counters->lost.load();
    return n;
  }

  void print_progress(bool final_line) {
    static const bool tty = isatty(STDERR_FILENO) != 0;
    std::ostringstream line;
    line << "recording: " << total_messages_.load() << " msgs  " << megabytes(total_bytes_.load()) << "  "
         << channel_count() << " topics  " << total_lost() << " lost";
    if (tty) {
      std::cerr << "\r" << line.str() << "   " << (final_line ? "\n" : "") << std::flush;
    } else if (!final_line) {
      std::cerr << line.str() << "\n" << std::flush;
    }
  }

  // ------------------------------------------------------------ file (writer thread)

  void open_file() {
    current_path_ = split_ ? record::split_path(options_.output, static_cast<unsigned>(files_.size())) : options_.output;
    writer_ = std::make_unique<mc::McapWriter>(current_path_, writer_options_);
    files_.push_back(current_path_);
    in_file_.clear();
    schemas_in_file_.clear();
    file_first_log_ns_ = 0;
    std::lock_guard<std::mutex> lock(channels_mutex_);
    lost_at_open_.clear();
    for (const auto& [id, def] : channels_) lost_at_open_[id] = def.counters->lost.load();
  }

  void close_file() {
    if (!writer_) return;
    mc::Metadata meta;
    meta.name = "hyfcq_recording";
    uint64_t lost_total = 0;
    {
      std::lock_guard<std::mutex> lock(channels_mutex_);
      for (const auto& [id, def] : channels_) {
        const auto at_open = lost_at_open_.count(id) ? lost_at_open_.at(id) : 0;
        const uint64_t lost = def.counters->lost.load() - at_open;
        lost_total += lost;
        if (lost > 0 || in_file_.count(id)) meta.entries["lost/" + def.channel.topic] = std::to_string(lost);
      }
    }
    meta.entries["lost_total"] = std::to_string(lost_total);
    meta.entries["split_index"] = std::to_string(files_.size() - 1);
    meta.entries["selection"] = selection_.all() ? "all" : "topics";
    if (!options_.exclude.empty()) meta.entries["exclude"] = options_.exclude;
    writer_->write_metadata(meta);
    writer_->close();
    closed_bytes_ += writer_->file_offset();
    writer_.reset();
  }

  void ensure_channel(uint16_t id) {
    if (in_file_.count(id)) return;
    ChannelDef def;
    {
      std::lock_guard<std::mutex> lock(channels_mutex_);
      def = channels_.at(id);
    }
    if (def.schema && !schemas_in_file_.count(def.schema->id)) {
      writer_->add_schema(*def.schema);
      schemas_in_file_.insert(def.schema->id);
    }
    writer_->add_channel(def.channel);
    in_file_[id] = 0;
  }

  void write_message(QueuedMessage& m) {
    const uint64_t max_duration_ns = static_cast<uint64_t>(options_.max_duration_s * 1e9);
    if (max_duration_ns > 0 && file_first_log_ns_ != 0 && m.log_time_ns >= file_first_log_ns_ + max_duration_ns) {
      close_file();
      open_file();
    }
    if (!writer_) open_file();  // the part after a size split starts with its first message
    ensure_channel(m.channel_id);
    if (file_first_log_ns_ == 0) file_first_log_ns_ = m.log_time_ns;
    uint32_t& sequence = in_file_[m.channel_id];
    writer_->write(m.channel_id, sequence++, m.log_time_ns, m.publish_time_ns, m.data.data(), m.data.size());
    total_messages_.fetch_add(1);
    const uint64_t max_bytes = static_cast<uint64_t>(options_.max_size_mb * 1e6);
    if (max_bytes > 0 && writer_->file_offset() >= max_bytes) close_file();
  }

  void writer_loop() {
    std::deque<QueuedMessage> batch;
    try {
      for (;;) {
        queue_.drain(batch, kWriterPeriod);
        for (auto& m : batch) write_message(m);
        const bool done = stopping_ && batch.empty();
        batch.clear();
        if (writer_) writer_->flush_if_due(record::wall_now_ns());
        total_bytes_ = closed_bytes_ + (writer_ ? writer_->file_offset() : 0);
        if (done) break;
      }
      close_file();
      total_bytes_ = closed_bytes_;
    } catch (const std::exception& e) {
      writer_error_ = std::string("writing ") + current_path_ + ": " + e.what();
      writer_failed_ = true;  // the main loop sees it within its 50 ms sleep
    }
  }

  struct Subscription {
    uint16_t channel_id{0};
    bool writer_seen{false};
    std::unique_ptr<TopicReader> reader;
  };

  RecordOptions options_;
  record::TopicSelection selection_;
  mc::McapWriterOptions writer_options_;
  bool split_{false};
  MessageQueue queue_;
  std::unique_ptr<rt::Participant> participant_;

  std::mutex events_mutex_;
  std::vector<rt::DiscoveryEvent> events_;
  std::mutex readers_mutex_;
  std::map<std::string, Subscription> readers_;
  std::mutex channels_mutex_;
  std::map<uint16_t, ChannelDef> channels_;
  std::map<std::string, uint16_t> schema_ids_;

  // writer thread state
  std::thread writer_thread_;
  std::unique_ptr<mc::McapWriter> writer_;
  std::string current_path_;
  std::vector<std::string> files_;
  std::map<uint16_t, uint32_t> in_file_;  ///< channels of the current file -> next sequence
  std::set<uint16_t> schemas_in_file_;
  std::map<uint16_t, uint64_t> lost_at_open_;
  uint64_t file_first_log_ns_{0};
  uint64_t closed_bytes_{0};
  std::atomic<bool> stopping_{false};
  std::atomic<bool> writer_failed_{false};
  std::string writer_error_;
  std::atomic<uint64_t> total_messages_{0};
  std::atomic<uint64_t> total_bytes_{0};
};

// ================================================================ replay

/// Options of `hyfcq replay`.
struct ReplayOptions {
  std::string input;
  double rate{1.0};
  std::vector<std::string> topics;
  double start_s{0.0};
  bool loop{false};
  bool allow_truncated{false};
  double wait_s{2.0};
  int domain{-1};
  bool include_commands{false};  ///< also replay command channels (rt::is_command_topic)
  bool force{false};             ///< replay command channels even beside a live writer
};

/// Thrown inside for_each_message to end a replay early.
struct ReplayStopped {};

struct ReplayChannel {
  std::string topic;
  dds::DataWriter* writer{nullptr};
  bool reliable{false};
  bool command{false};
};

/// Writers of other participants, by DDS topic (from discovery).
class LiveWriters {
 public:
  void on_event(const rt::DiscoveryEvent& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!own_prefix_.empty() && e.guid.rfind(own_prefix_, 0) == 0) return;
    if (e.kind == rt::DiscoveryEvent::Kind::kWriterDiscovered) writers_[e.topic_name].insert(e.guid);
    if (e.kind == rt::DiscoveryEvent::Kind::kWriterRemoved) writers_[e.topic_name].erase(e.guid);
  }
  void set_own_prefix(const std::string& prefix) {
    std::lock_guard<std::mutex> lock(mutex_);
    own_prefix_ = prefix;
  }
  size_t count(const std::string& topic) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = writers_.find(topic);
    return it == writers_.end() ? 0 : it->second.size();
  }

 private:
  std::mutex mutex_;
  std::string own_prefix_;
  std::map<std::string, std::set<std::string>> writers_;
};

/// A writer for every channel of `reader` in `selection` that can be replayed (CDR, with a known
/// DDS type); command channels only with --include-commands.
/// @throws std::runtime_error when nothing is left to replay
std::map<uint16_t, ReplayChannel> create_replay_writers(const mc::McapReader& reader, const ReplayOptions& o,
                                                        const record::TopicSelection& selection,
                                                        rt::Participant& participant) {
  std::map<uint16_t, ReplayChannel> writers;
  std::vector<std::string> skipped_commands;
  for (const auto& [id, channel] : reader.channels()) {
    if (!selection.matches(channel.topic)) continue;
    const bool command = rt::is_command_topic(channel.topic);
    if (command && !o.include_commands) {
      // Replaying a recorded flight's commands beside a live vehicle would fly it again.
      skipped_commands.push_back(channel.topic);
      continue;
    }
    if (channel.message_encoding != "cdr") {
      std::cerr << "hyfcq replay: skipping " << channel.topic << " (message encoding '" << channel.message_encoding
                << "', not cdr)\n";
      continue;
    }
    std::string type_name;
    if (auto it = channel.metadata.find("dds_type"); it != channel.metadata.end()) type_name = it->second;
    if (type_name.empty() && reader.schemas().count(channel.schema_id)) {
      type_name = introspection::to_dds_type_name(reader.schemas().at(channel.schema_id).name);
    }
    if (type_name.empty()) {
      std::cerr << "hyfcq replay: skipping " << channel.topic << " (no dds_type metadata and no schema)\n";
      continue;
    }
    ChannelQos qos;
    if (auto it = channel.metadata.find("qos"); it != channel.metadata.end()) {
      qos = record::parse_qos(it->second);
    } else if (const rt::TopicInfo* info = rt::find_topic(channel.topic)) {
      qos = record::from_profile(info->qos);
    }
    dds::TypeSupport type(new rt::RawPubSubType(type_name));
    dds::Topic* topic = participant.topic(channel.topic, type);
    dds::DataWriterQos wq = rt::make_writer_qos(record::to_profile(qos));
    dds::DataWriter* writer = participant.publisher()->create_datawriter(topic, wq);
    if (writer == nullptr) {
      throw std::runtime_error(rt::security::endpoint_error(participant, "a writer", channel.topic));
    }
    writers[id] = ReplayChannel{channel.topic, writer, qos.reliable, command};
  }
  if (!skipped_commands.empty()) {
    std::cerr << "hyfcq replay: not replaying " << skipped_commands.size()
              << " command channel(s) (they would move a live vehicle; --include-commands replays them):";
    for (const auto& t : skipped_commands) std::cerr << " " << t;
    std::cerr << "\n";
  }
  if (writers.empty()) {
    throw std::runtime_error("no channel of " + o.input + " to replay" +
                             (skipped_commands.empty() ? std::string(" matches the selected topics")
                                                       : std::string(" (only command channels matched; see above)")));
  }
  return writers;
}

/// Gives subscribers a moment (up to `wait_s`) to match, so the first messages are not sent into
/// the void.
void wait_for_subscribers(const std::map<uint16_t, ReplayChannel>& writers, double wait_s) {
  // With command channels the whole wait is used: it is also how long live writers of those
  // topics have to be discovered (checked below).
  const bool any_command = std::any_of(writers.begin(), writers.end(), [](const auto& w) { return w.second.command; });
  const auto wait_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (!stop_requested() && std::chrono::steady_clock::now() < wait_end) {
    bool all = true;
    for (const auto& [id, w] : writers) {
      dds::PublicationMatchedStatus st;
      w.writer->get_publication_matched_status(st);
      all = all && st.current_count > 0;
    }
    if (all && !any_command) break;
    sleep_unless_stopped(std::chrono::milliseconds(10));
  }
}

/// Deletes the writers of command channels that have a live writer on the domain (unless
/// `force`).
void drop_commands_beside_live_writers(std::map<uint16_t, ReplayChannel>* replay_writers, LiveWriters& live,
                                       bool force, rt::Participant& participant) {
  std::map<uint16_t, ReplayChannel>& writers = *replay_writers;
  // Command channels never replay beside a live writer of the same topic (a running stack or
  // vehicle) unless --force: the wait above gave discovery time to see them.
  for (auto it = writers.begin(); it != writers.end();) {
    const size_t n = it->second.command ? live.count(it->second.topic) : 0;
    if (n == 0 || force) {
      if (n > 0) std::cerr << "hyfcq replay: warning: --force: replaying " << it->second.topic << " beside " << n << " live writer(s)\n";
      ++it;
      continue;
    }
    std::cerr << "hyfcq replay: not replaying " << it->second.topic << ": " << n
              << " live writer(s) of it on the domain (a running vehicle or stack; --force overrides)\n";
    participant.publisher()->delete_datawriter(it->second.writer);
    it = writers.erase(it);
  }
}

/// Sends the messages from --start on, paced by --rate (again and again with --loop) until done
/// or stopped; returns how many were sent.
uint64_t send_messages(const mc::McapReader& reader, const std::map<uint16_t, ReplayChannel>& writers,
                       const ReplayOptions& o) {
  const uint64_t first_ns = reader.statistics().message_start_time_ns;
  const uint64_t begin_ns = first_ns + static_cast<uint64_t>(std::max(0.0, o.start_s) * 1e9);
  uint64_t sent = 0;
  std::cerr << "hyfcq replay: " << o.input << ": " << writers.size() << " topic(s) at rate " << o.rate << "\n";
  try {
    do {
      bool started = false;
      uint64_t t0_log = 0;
      std::chrono::steady_clock::time_point t0_wall;
      reader.for_each_message([&](const mc::MessageView& v) {
        if (stop_requested()) throw ReplayStopped{};
        auto it = writers.find(v.message.channel_id);
        if (it == writers.end() || v.message.log_time_ns < begin_ns) return;
        if (!started) {
          started = true;
          t0_log = v.message.log_time_ns;
          t0_wall = std::chrono::steady_clock::now();
        }
        if (o.rate > 0 && v.message.log_time_ns > t0_log) {
          const auto offset = std::chrono::nanoseconds(
              static_cast<int64_t>(static_cast<double>(v.message.log_time_ns - t0_log) / o.rate));
          const auto target = t0_wall + offset;
          // Ctrl-C ends even a long pause in the recording at once.
          const auto now = std::chrono::steady_clock::now();
          if (now < target && !sleep_unless_stopped(target - now)) throw ReplayStopped{};
        }
        rt::RawSample sample;
        sample.bytes = v.message.data;
        rtps::WriteParams params;
        if (v.message.publish_time_ns > 0) {
          rtps::Time_t stamp;
          stamp.from_ns(static_cast<int64_t>(v.message.publish_time_ns));
          params.source_timestamp(stamp);
        }
        if (!it->second.writer->write(&sample, params)) {
          std::cerr << "hyfcq replay: warning: write failed on " << it->second.topic << "\n";
        }
        ++sent;
      });
    } while (o.loop && !stop_requested());
  } catch (const ReplayStopped&) {
  }
  return sent;
}

int replay(const ReplayOptions& o) {
  install_stop_signals();
  mc::McapReaderOptions read_options;
  read_options.salvage_damaged_tail = true;  // only used with --allow-truncated (below)
  const mc::McapReader reader(o.input, read_options);
  if (reader.truncated()) {
    if (!o.allow_truncated) {
      std::cerr << "hyfcq replay: error: " << o.input << " is cut short: " << reader.truncation_reason()
                << "; repair it with `hyfcq bag recover` or pass --allow-truncated\n";
      return 3;
    }
    std::cerr << "hyfcq replay: warning: " << o.input << " is cut short (" << reader.truncation_reason()
              << "); replaying its complete chunks (" << reader.file_size() - reader.truncation_offset()
              << " bytes at the end lost)\n";
  }
  const record::TopicSelection selection(o.topics, o.topics.empty(), "");

  LiveWriters live;
  rt::ParticipantConfig pc;
  pc.name = "hyfcq_replay";
  pc.domain_id = o.domain;
  rt::Participant participant(pc, [&live](const rt::DiscoveryEvent& e) { live.on_event(e); });
  {
    std::ostringstream prefix;
    prefix << participant.guid_prefix();
    live.set_own_prefix(prefix.str());
  }
  std::map<uint16_t, ReplayChannel> writers = create_replay_writers(reader, o, selection, participant);
  wait_for_subscribers(writers, o.wait_s);
  drop_commands_beside_live_writers(&writers, live, o.force, participant);
  if (writers.empty()) throw std::runtime_error("nothing left to replay (see above)");
  const uint64_t sent = send_messages(reader, writers, o);
  // Let reliable writers deliver what they hold before they are deleted.
  for (auto& [id, w] : writers) {
    if (w.reliable) w.writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
    participant.publisher()->delete_datawriter(w.writer);
  }
  std::cerr << "hyfcq replay: sent " << sent << " message(s) on " << writers.size() << " topic(s)"
            << (stop_requested() ? " (interrupted)" : "") << "\n";
  return 0;
}

// ================================================================ bag

/// Runs `fn`, turning MCAP errors into a clear message and exit code 2.
int guarded(const char* what, const std::function<int()>& fn) {
  try {
    return fn();
  } catch (const mc::McapError& e) {
    std::cerr << "hyfcq " << what << ": error: " << e.what() << " [record " << e.record() << ", offset "
              << e.offset() << "]\n";
    return 2;
  }
}

int bag_info(const std::string& path) {
  const mc::McapInfo info = mc::info(path);
  std::cout << mc::format_info(info);
  const mc::McapReader reader(path);
  for (const auto& m : reader.metadata()) {
    if (m.name != "hyfcq_recording") continue;
    std::cout << "recording metadata:\n";
    for (const auto& [k, v] : m.entries) std::cout << "  " << k << ": " << v << "\n";
  }
  if (info.truncated) {
    // What could be read is shown above; the file itself is still damaged.
    std::cerr << "hyfcq bag info: error: " << path << " is cut short: " << reader.truncation_reason()
              << "; `hyfcq bag recover " << path << " OUT.mcap` rewrites its complete chunks with a summary\n";
    return 3;
  }
  return 0;
}

int bag_recover(const std::string& in, const std::string& out, bool force) {
  refuse_to_overwrite(out, force, "output");
  // Written beside the output and renamed at the end: a failed recovery leaves no half file
  // and never destroys an existing one.
  const std::string partial = out + ".partial";
  mc::RecoverResult r;
  try {
    r = mc::recover(in, partial);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(partial, ec);
    throw;
  }
  std::filesystem::rename(partial, out);
  std::cout << "recovered " << r.messages << " message(s) from " << r.chunks_read << " chunk(s), " << r.channels
            << " channel(s), " << r.schemas << " schema(s) into " << out << "\n";
  if (r.input_damaged) {
    std::cout << "input was damaged: kept the " << r.input_usable_bytes << " bytes before the damage, lost "
              << r.input_dropped_bytes << " bytes (" << r.input_reason
              << "); messages in the lost part: unknown (the file has no summary)\n";
  } else if (r.input_truncated) {
    std::cout << "input was cut short: " << r.input_usable_bytes << " bytes usable, " << r.input_dropped_bytes
              << " trailing bytes of an incomplete record dropped\n";
  } else {
    std::cout << "input was complete\n";
  }
  return 0;
}

}  // namespace

void configure_record(CLI::App* rec, Action& action) {
  auto ro = std::make_shared<RecordOptions>();
  rec->add_option("-o,--output", ro->output, "output file, e.g. run.mcap (split parts: run_0.mcap, run_1.mcap, ...)")
      ->required();
  rec->add_option("topics", ro->topics, "topics to record (logical or DDS names); topics that appear later are picked up");
  rec->add_flag("-a,--all", ro->all, "record every topic discovered (and every topic of the table)");
  rec->add_option("-x,--exclude", ro->exclude, "skip DDS topic names matching this regular expression");
  rec->add_option("--max-size", ro->max_size_mb, "split into a new file after about MB megabytes")
      ->check(CLI::NonNegativeNumber);
  rec->add_option("--max-duration", ro->max_duration_s, "split into a new file every S seconds")
      ->check(CLI::NonNegativeNumber);
  rec->add_option("--duration", ro->duration_s, "stop after S seconds (0 = until Ctrl-C)")->check(CLI::NonNegativeNumber);
  rec->add_option("--chunk-interval", ro->chunk_interval_s,
                  "close and flush a chunk at least every S seconds (what a crash can lose)")
      ->check(number_in({0, 3600, true}, "s"))
      ->capture_default_str();
  rec->add_option("--compression", ro->compression, "chunk compression")
      ->check(CLI::IsMember({"zstd", "none"}))
      ->capture_default_str();
  rec->add_option("--zstd-level", ro->zstd_level, "zstd level, 1 (fastest) .. 19")
      ->check(CLI::Range(1, 19))
      ->capture_default_str();
  rec->add_option("-d,--domain", ro->domain, "DDS domain id (default: $HYFCQ_DOMAIN_ID or 0)")->check(domain_id());
  rec->add_flag("-f,--force", ro->force, "replace existing output files (default: refuse)");
  rec->callback([ro, &action] {
    action = [ro] {
      install_stop_signals();  // before any DDS thread exists, so they all block the signals
      return guarded("record", [&] {
        Recorder recorder(*ro);
        return recorder.run();
      });
    };
  });
}

void configure_replay(CLI::App* rep, Action& action) {
  auto po = std::make_shared<ReplayOptions>();
  rep->add_option("file", po->input, "recording (.mcap)")->required()->check(CLI::ExistingFile);
  rep->add_option("-r,--rate", po->rate, "speed factor (2 = twice as fast, 0 = as fast as possible)")
      ->check(number_in(rt::validate::limits::kRealTimeFactor))
      ->capture_default_str();
  rep->add_option("-t,--topics", po->topics, "replay only these topics (logical or DDS names)");
  rep->add_option("-s,--start", po->start_s, "skip the first S seconds of the recording")->check(CLI::NonNegativeNumber);
  rep->add_flag("-l,--loop", po->loop, "start over at the end until Ctrl-C");
  rep->add_flag("--allow-truncated", po->allow_truncated,
                "replay the complete chunks of a file cut short or with a damaged tail");
  rep->add_option("--wait", po->wait_s, "seconds to wait for subscribers (and live writers) before the first message")
      ->check(number_in({0, 3600}, "s"))
      ->capture_default_str();
  rep->add_option("-d,--domain", po->domain, "DDS domain id (default: $HYFCQ_DOMAIN_ID or 0)")->check(domain_id());
  rep->add_flag("--include-commands", po->include_commands,
                "also replay command channels (goal, plans, setpoints, commands, servo, fmu/in/*); "
                "default: skipped, they would move a live vehicle");
  rep->add_flag("--force", po->force,
                "with --include-commands: replay a command channel even while a live writer of it is on the domain");
  rep->callback([po, &action] {
    action = [po] { return guarded("replay", [&] { return replay(*po); }); };
  });
}

void configure_bag(CLI::App* bag, Action& action) {
  bag->require_subcommand(1);
  auto* info = bag->add_subcommand("info", "Duration, topics, types, counts, rates, compression, size, lost samples");
  auto info_path = std::make_shared<std::string>();
  info->add_option("file", *info_path, "recording (.mcap)")->required()->check(CLI::ExistingFile);
  info->callback([info_path, &action] {
    action = [info_path] { return guarded("bag info", [&] { return bag_info(*info_path); }); };
  });
  auto* recover = bag->add_subcommand("recover", "Rewrite a recording cut short (SIGKILL, power loss) with a summary");
  auto in_path = std::make_shared<std::string>();
  auto out_path = std::make_shared<std::string>();
  recover->add_option("input", *in_path, "damaged recording")->required()->check(CLI::ExistingFile);
  recover->add_option("output", *out_path, "repaired recording to write (must not exist unless --force)")->required();
  auto recover_force = std::make_shared<bool>(false);
  recover->add_flag("-f,--force", *recover_force, "replace an existing output");
  recover->callback([in_path, out_path, recover_force, &action] {
    action = [in_path, out_path, recover_force] {
      return guarded("bag recover", [&] { return bag_recover(*in_path, *out_path, *recover_force); });
    };
  });
}

}  // namespace hyfcq::cli
