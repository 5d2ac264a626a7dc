#pragma once
/// @file MCAP file tools: recovery of truncated recordings and a summary of a file.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "hyfcq/mcap/writer.hpp"

namespace hyfcq::mcap {

/// What recover() did.
struct RecoverResult {
  bool input_truncated{false};    ///< the input had no Footer
  uint64_t input_usable_bytes{0};  ///< bytes of the input that were read (== size if complete)
  uint64_t input_dropped_bytes{0};  ///< trailing bytes of an incomplete or damaged record
  bool input_damaged{false};      ///< the tail was damaged (not only cut short): see reason
  std::string input_reason;       ///< where and why the usable data ends (empty if complete)
  uint64_t chunks_read{0};        ///< complete chunks found in the input
  uint64_t messages{0};           ///< messages written to the output
  uint64_t schemas{0};
  uint64_t channels{0};
  uint64_t metadata{0};
};

/// Rewrites `in_path` (typically cut short by SIGKILL or power loss) into a valid, indexed
/// `out_path` holding every message of every complete chunk (and complete records outside
/// chunks), with the same schema and channel ids and a fresh summary. The output Header keeps
/// the input's profile. Messages are re-chunked with `options`.
/// In an input without Footer, a damaged record (CRC mismatch, bad framing, zeros or garbage:
/// what a power loss leaves) ends the usable data: every complete record before it is kept and
/// the result says how many bytes were dropped from where (McapReaderOptions::salvage_damaged_tail).
/// @throws McapError if the input is not MCAP, or has a Footer and is corrupt;
/// std::system_error on I/O errors. `in_path` == `out_path` is refused.
RecoverResult recover(const std::string& in_path, const std::string& out_path,
                      McapWriterOptions options = {});

/// Per-channel summary.
struct ChannelInfo {
  uint16_t id{0};
  std::string topic;
  std::string schema_name;      ///< "" if the channel has no schema
  std::string schema_encoding;
  std::string message_encoding;
  uint64_t message_count{0};
  uint64_t first_log_time_ns{0};
  uint64_t last_log_time_ns{0};
  double rate_hz{0.0};  ///< (count - 1) / (last - first); 0 with fewer than 2 messages
};

/// File summary (like `mcap info`).
struct McapInfo {
  std::string path;
  uint64_t file_size_bytes{0};
  std::string profile;
  std::string library;
  uint64_t message_count{0};
  uint64_t start_time_ns{0};
  uint64_t end_time_ns{0};
  double duration_s{0.0};
  std::vector<ChannelInfo> channels;            ///< by channel id
  std::map<std::string, uint64_t> chunk_compression;  ///< "none"/"zstd" -> chunk count
  uint64_t chunk_count{0};
  uint64_t chunk_compressed_bytes{0};
  uint64_t chunk_uncompressed_bytes{0};
  uint64_t metadata_count{0};
  bool has_summary{false};
  bool truncated{false};
};

/// Reads and validates `path` and summarizes it (a truncated file is summarized up to its last
/// complete record). @throws McapError / std::system_error like McapReader.
McapInfo info(const std::string& path);

/// Human-readable multi-line rendering of an McapInfo.
std::string format_info(const McapInfo& info);

}  // namespace hyfcq::mcap
