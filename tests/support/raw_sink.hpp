#pragma once
/// @file Test helper: raw DDS readers in the test process that keep every sample's bytes, per
/// topic in arrival order, with the arrival time (steady clock) and the source timestamp.
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "hyfcq/runtime/participant.hpp"
#include "hyfcq/runtime/raw_type.hpp"

namespace hyfcq::testing {

class RawSink final : public eprosima::fastdds::dds::DataReaderListener {
 public:
  struct Arrival {
    int64_t steady_ns;
    int64_t source_ns;
    std::vector<uint8_t> bytes;
  };
  /// A topic to read: DDS name, DDS type name and the reader's QoS.
  struct Topic {
    std::string dds_name;
    std::string type_name;
    runtime::QosProfile qos;
  };

  RawSink(runtime::Participant& p, const std::vector<Topic>& topics) : participant_(p) {
    namespace dds = eprosima::fastdds::dds;
    for (const Topic& t : topics) {
      dds::TypeSupport type(new runtime::RawPubSubType(t.type_name));
      dds::Topic* topic = p.topic(t.dds_name, type);
      dds::DataReader* r =
          p.subscriber()->create_datareader(topic, runtime::make_reader_qos(t.qos), this);
      if (r == nullptr) throw std::runtime_error("sink: no reader for " + t.dds_name);
      readers_[r] = t.dds_name;
    }
  }
  ~RawSink() override {
    for (auto& [r, name] : readers_) {
      r->set_listener(nullptr);
      participant_.subscriber()->delete_datareader(r);
    }
  }
  RawSink(const RawSink&) = delete;
  RawSink& operator=(const RawSink&) = delete;

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    runtime::RawSample s;
    eprosima::fastdds::dds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::steady_clock::now().time_since_epoch())
                              .count();
      std::lock_guard<std::mutex> lock(mutex_);
      got_[readers_.at(reader)].push_back({now, info.source_timestamp.to_ns(), std::move(s.bytes)});
      s.bytes.clear();
    }
  }
  /// Everything received so far, by DDS topic name.
  std::map<std::string, std::vector<Arrival>> received() {
    std::lock_guard<std::mutex> lock(mutex_);
    return got_;
  }
  /// What was received so far on one topic.
  std::vector<Arrival> received(const std::string& dds_name) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = got_.find(dds_name);
    return it == got_.end() ? std::vector<Arrival>{} : it->second;
  }

 private:
  runtime::Participant& participant_;
  std::map<eprosima::fastdds::dds::DataReader*, std::string> readers_;
  std::mutex mutex_;
  std::map<std::string, std::vector<Arrival>> got_;
};

}  // namespace hyfcq::testing
