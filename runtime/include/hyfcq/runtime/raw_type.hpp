#pragma once
/// @file A TopicDataType that carries serialized CDR bytes unchanged (with their 4-byte
/// encapsulation header), under any type name: for the CLI, the recorder and the replayer.
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace hyfcq::runtime {

/// One serialized sample: encapsulation header + CDR data.
struct RawSample {
  std::vector<uint8_t> bytes;
};

class RawPubSubType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawPubSubType(const std::string& type_name);
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

}  // namespace hyfcq::runtime
