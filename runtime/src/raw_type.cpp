#include "hyfcq/runtime/raw_type.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>

namespace hyfcq::runtime {

RawPubSubType::RawPubSubType(const std::string& type_name) {
  setName(type_name.c_str());
  m_typeSize = 64;  // grows on demand (PREALLOCATED_WITH_REALLOC endpoints)
  m_isGetKeyDefined = false;
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool RawPubSubType::serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  const auto* sample = static_cast<RawSample*>(data);
  const uint32_t size = static_cast<uint32_t>(sample->bytes.size());
  if (size < 4) return false;
  if (payload->max_size < size) payload->reserve(size);
  std::memcpy(payload->data, sample->bytes.data(), size);
  payload->length = size;
  payload->encapsulation = sample->bytes[1] == 0x01 ? CDR_LE : CDR_BE;
  return true;
}

bool RawPubSubType::deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) {
  auto* sample = static_cast<RawSample*>(data);
  sample->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  const auto* sample = static_cast<RawSample*>(data);
  return [sample] { return static_cast<uint32_t>(sample->bytes.size()); };
}

}  // namespace hyfcq::runtime
