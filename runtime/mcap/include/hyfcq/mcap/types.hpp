#pragma once
/// @file MCAP record types, opcodes and the error type of hyfcq's MCAP library.
///
/// Format: foxglove/mcap docs/specification (major version 0). Little-endian integers,
/// u32-length-prefixed strings, u64 nanosecond timestamps, CRC32 = the zlib variant.
#include <array>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace hyfcq::mcap {

/// File magic, at both ends: 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n'.
constexpr std::array<uint8_t, 8> kMagic{0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

/// Record opcodes.
enum class Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// Record name for an opcode ("Chunk", "Message", ..., "opcode 0x42" for unknown ones).
std::string opcode_name(uint8_t opcode);

/// Chunk compression.
enum class Compression : uint8_t { kNone = 0, kZstd = 1 };

/// The `compression` string of a Chunk record ("" or "zstd").
const char* compression_name(Compression compression);

/// Any malformed, truncated or corrupt input. `offset()` is the file offset of the record
/// (or byte) at fault, `record()` its name.
class McapError : public std::runtime_error {
 public:
  McapError(const std::string& what, uint64_t offset, std::string record)
      : std::runtime_error(what), offset_(offset), record_(std::move(record)) {}
  uint64_t offset() const { return offset_; }
  const std::string& record() const { return record_; }

 private:
  uint64_t offset_;
  std::string record_;
};

/// Header record.
struct Header {
  std::string profile;
  std::string library;
};

/// Schema record. `id` must not be 0.
struct Schema {
  uint16_t id{0};
  std::string name;      ///< e.g. "hyfcq::msg::Odometry" (scoped IDL name)
  std::string encoding;  ///< e.g. "omgidl"
  std::vector<uint8_t> data;
  bool operator==(const Schema& o) const {
    return id == o.id && name == o.name && encoding == o.encoding && data == o.data;
  }
};

/// Channel record. schema_id 0 means "no schema".
struct Channel {
  uint16_t id{0};
  uint16_t schema_id{0};
  std::string topic;
  std::string message_encoding;  ///< e.g. "cdr"
  std::map<std::string, std::string> metadata;
  bool operator==(const Channel& o) const {
    return id == o.id && schema_id == o.schema_id && topic == o.topic &&
           message_encoding == o.message_encoding && metadata == o.metadata;
  }
};

/// Message record.
struct Message {
  uint16_t channel_id{0};
  uint32_t sequence{0};
  uint64_t log_time_ns{0};
  uint64_t publish_time_ns{0};
  std::vector<uint8_t> data;
  bool operator==(const Message& o) const {
    return channel_id == o.channel_id && sequence == o.sequence &&
           log_time_ns == o.log_time_ns && publish_time_ns == o.publish_time_ns && data == o.data;
  }
};

/// Metadata record.
struct Metadata {
  std::string name;
  std::map<std::string, std::string> entries;
  bool operator==(const Metadata& o) const { return name == o.name && entries == o.entries; }
};

/// Statistics record.
struct Statistics {
  uint64_t message_count{0};
  uint16_t schema_count{0};
  uint32_t channel_count{0};
  uint32_t attachment_count{0};
  uint32_t metadata_count{0};
  uint32_t chunk_count{0};
  uint64_t message_start_time_ns{0};
  uint64_t message_end_time_ns{0};
  std::map<uint16_t, uint64_t> channel_message_counts;
};

/// ChunkIndex record.
struct ChunkIndex {
  uint64_t message_start_time_ns{0};
  uint64_t message_end_time_ns{0};
  uint64_t chunk_start_offset{0};
  uint64_t chunk_length{0};  ///< including opcode and length prefix
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length{0};
  std::string compression;
  uint64_t compressed_size{0};
  uint64_t uncompressed_size{0};
};

/// MetadataIndex record.
struct MetadataIndex {
  uint64_t offset{0};
  uint64_t length{0};
  std::string name;
};

/// SummaryOffset record.
struct SummaryOffset {
  uint8_t group_opcode{0};
  uint64_t group_start{0};
  uint64_t group_length{0};
};

}  // namespace hyfcq::mcap
