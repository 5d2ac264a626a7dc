#include "hyfcq/runtime/pubsub.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <mutex>
#include <set>
#include <stdexcept>

namespace hyfcq::runtime::detail {

namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

bool from_participant(const Participant& participant, const dds::SampleInfo& info) {
  const rtps::GUID_t guid = rtps::iHandle2GUID(info.publication_handle);
  return guid.guidPrefix == participant.guid_prefix();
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
    throw std::runtime_error("cannot create DataWriter for topic '" + topic.dds_name + "'");
  }
  participant_.bus().add_publisher(topic.dds_name);
}

WriterCore::~WriterCore() {
  participant_.bus().remove_publisher(topic_.dds_name);
  if (writer_ != nullptr) {
    writer_->set_listener(nullptr);
    participant_.publisher()->delete_datawriter(writer_);
  }
}

bool WriterCore::needs_dds_write() const {
  return topic_.qos.durability == Durability::kTransientLocal || remote_readers_.load() > 0;
}

bool WriterCore::write(void* sample) { return writer_->write(sample); }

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
    throw std::runtime_error("cannot create DataReader for topic '" + topic.dds_name + "'");
  }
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
