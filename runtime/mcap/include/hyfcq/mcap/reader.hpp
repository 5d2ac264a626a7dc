#pragma once
/// @file McapReader: validating MCAP reader, tolerant of truncated files.
///
/// Opening a file scans it completely:
/// - the leading magic and the Header; the trailing magic and Footer if present;
/// - every data-section record's framing (opcode + u64 length within the file);
/// - every Chunk: compression ("" or "zstd"), sizes, CRC32 of the uncompressed records, and
///   the framing of the records inside;
/// - DataEnd's data-section CRC, the summary CRC, and the summary against the data
///   (Schema/Channel copies identical, Statistics counts, ChunkIndex offsets on Chunk records).
/// A file without Footer (e.g. a recorder killed with SIGKILL) is read up to its last complete
/// record, so every complete chunk is available; `truncated()` then reports where it ends.
/// With `allow_truncated = false` that is an error instead.
///
/// Every error is an McapError whose message names the byte offset and the record, e.g.
/// "truncated Chunk at offset 12345", "CRC mismatch in Chunk at offset 4567 (...)",
/// "not an MCAP file: bad magic at offset 0".
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hyfcq/mcap/types.hpp"

namespace hyfcq::mcap {

/// Reader options.
struct McapReaderOptions {
  bool allow_truncated{true};  ///< read a file cut short up to its last complete record
  bool verify_crcs{true};      ///< chunk, data-section and summary CRCs
  /// In a file without Footer (cut short), a damaged record (CRC mismatch, bad framing, zeros
  /// or garbage where a record should be: what a power loss leaves) ends the usable data
  /// instead of failing: every complete record before it is read and `damaged_tail()` says
  /// where the damage starts. Needs allow_truncated. Files with a Footer stay strict.
  bool salvage_damaged_tail{false};
};

/// A chunk found in the data section.
struct ChunkInfo {
  uint64_t offset{0};              ///< of the Chunk record
  uint64_t length{0};              ///< record length including the 9-byte prefix
  std::string compression;         ///< "" or "zstd"
  uint64_t compressed_size{0};
  uint64_t uncompressed_size{0};
  uint64_t message_count{0};
  uint64_t message_start_time_ns{0};
  uint64_t message_end_time_ns{0};
};

/// Per-channel counts computed by the scan.
struct ChannelStats {
  uint64_t message_count{0};
  uint64_t first_log_time_ns{0};
  uint64_t last_log_time_ns{0};
};

/// One message with its channel and schema (schema is nullptr for schema id 0).
struct MessageView {
  const Message& message;
  const Channel& channel;
  const Schema* schema;
};

/// Validating reader over one file. Not thread-safe.
class McapReader {
 public:
  /// Opens and validates `path` (see the file comment).
  /// @throws McapError for malformed/corrupt input, std::system_error if unreadable.
  explicit McapReader(const std::string& path, McapReaderOptions options = {});

  const std::string& path() const { return path_; }
  uint64_t file_size() const { return file_size_; }
  const Header& header() const { return data_.header; }

  /// All schemas and channels (data section, and summary copies).
  const std::map<uint16_t, Schema>& schemas() const { return data_.schemas; }
  const std::map<uint16_t, Channel>& channels() const { return data_.channels; }
  /// Metadata records in file order.
  const std::vector<Metadata>& metadata() const { return data_.metadata; }
  /// Chunks found in the data section, in file order.
  const std::vector<ChunkInfo>& chunks() const { return data_.chunks; }
  /// Message counts and times computed from the data (whatever the summary says).
  const Statistics& statistics() const { return data_.stats; }
  const std::map<uint16_t, ChannelStats>& channel_stats() const { return data_.channel_stats; }

  /// True when a Footer and non-empty summary were found and validated.
  bool has_summary() const { return has_summary_; }
  /// The summary's Statistics record, if any.
  const std::optional<Statistics>& summary_statistics() const { return summary_stats_; }
  /// The summary's ChunkIndex records (empty without summary).
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }

  /// True when the file ends before its Footer (cut short).
  bool truncated() const { return data_.truncated; }
  /// Offset of the first incomplete record (== usable length) when truncated().
  uint64_t truncation_offset() const { return data_.truncation_offset; }
  /// What was cut, e.g. "truncated Chunk at offset 12345".
  const std::string& truncation_reason() const { return data_.truncation_reason; }
  /// True when truncated() because of a damaged record (salvage_damaged_tail), not just an
  /// incomplete last record.
  bool damaged_tail() const { return data_.damaged_tail; }

  /// Calls `fn` for every message in file order (re-reads the file).
  /// @throws McapError if the file changed into something invalid since opening.
  void for_each_message(const std::function<void(const MessageView&)>& fn) const;
  /// All messages in file order.
  std::vector<Message> read_messages() const;

 private:
  /// Everything one pass over the data section produces.
  struct ScanState {
    Header header;
    std::map<uint16_t, Schema> schemas;
    std::map<uint16_t, Channel> channels;
    std::vector<Metadata> metadata;
    std::vector<ChunkInfo> chunks;
    Statistics stats;
    std::map<uint16_t, ChannelStats> channel_stats;
    bool truncated{false};
    uint64_t truncation_offset{0};
    std::string truncation_reason;
    bool damaged_tail{false};
    uint64_t data_end_offset{0};
  };
  class Scanner;  ///< the steps of one scan() (reader.cpp)
  void scan(ScanState* state, const std::function<void(const MessageView&)>* fn) const;
  void read_footer_and_summary();
  void check_summary_against_data();

  std::string path_;
  McapReaderOptions options_;
  uint64_t file_size_{0};
  ScanState data_;  ///< the scan at opening (plus the summary's extra Schemas and Channels)

  bool has_footer_{false};
  uint64_t footer_offset_{0};
  uint64_t summary_start_{0};
  uint64_t summary_offset_start_{0};
  bool has_summary_{false};
  std::map<uint16_t, Schema> summary_schemas_;
  std::map<uint16_t, Channel> summary_channels_;
  std::optional<Statistics> summary_stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  uint64_t summary_statistics_offset_{0};

};

}  // namespace hyfcq::mcap
