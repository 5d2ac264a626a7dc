#pragma once
/// @file McapWriter: writes an indexed, chunked MCAP file.
///
/// Layout written:
///   Magic, Header{profile, library},
///   { Chunk{Schema*, Channel*, Message*}, MessageIndex* (one per channel in the chunk),
///     Metadata* }*,
///   DataEnd{data_section_crc},
///   Summary: Schema*, Channel*, Statistics, ChunkIndex*, MetadataIndex*,
///   SummaryOffset* (one per group), Footer{summary_start, summary_offset_start, summary_crc},
///   Magic.
/// Schema and Channel records go into the open chunk, so every chunk that needs them is
/// preceded (in file order) by them. Each chunk is closed when its uncompressed records reach
/// `chunk_size_bytes` or when a message's log time is `chunk_interval_ns` past the chunk's first
/// message; a closed chunk is written and fflush()ed, so a crash loses at most one chunk.
/// Data section CRC: zlib CRC32 of every byte from the start of the file (magic included) up
/// to the DataEnd record. Splitting into several files is the caller's business.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "hyfcq/mcap/types.hpp"

namespace hyfcq::mcap {

/// Writer options.
struct McapWriterOptions {
  std::string profile;                           ///< "" (custom IDL/CDR recording)
  std::string library{"hyfcq"};
  Compression compression{Compression::kZstd};
  int zstd_level{3};                             ///< 1 (fastest) .. 19
  uint64_t chunk_size_bytes{768 * 1024};         ///< uncompressed bytes per chunk
  uint64_t chunk_interval_ns{1'000'000'000};     ///< log-time span that closes a chunk
  bool chunk_crc{true};                          ///< CRC of each chunk's uncompressed records
  bool data_section_crc{true};                   ///< CRC in DataEnd
  bool summary_crc{true};                        ///< CRC in Footer
  bool exclusive{false};                         ///< refuse to replace an existing file (O_EXCL)
};

/// Chunked MCAP writer. Not thread-safe. Movable, not copyable.
class McapWriter {
 public:
  /// Creates (truncates; with options.exclusive: only a new file) `path` and writes the magic
  /// and the Header. @throws std::system_error naming the path if it cannot be created.
  explicit McapWriter(const std::string& path, McapWriterOptions options = {});
  /// Closes the file (writing the summary) if still open; errors are swallowed.
  ~McapWriter();
  McapWriter(McapWriter&&) noexcept;
  McapWriter& operator=(McapWriter&&) noexcept;
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Registers a schema. @returns its id (1, 2, ...).
  uint16_t add_schema(const std::string& name, const std::string& data,
                      const std::string& encoding = "omgidl");
  /// Registers a schema with a given id (0: assign the next free one). Re-adding an identical
  /// schema returns its id. @throws std::invalid_argument if the id is taken by another schema.
  uint16_t add_schema(Schema schema);

  /// Registers a channel. @returns its id (1, 2, ...).
  /// @throws std::invalid_argument for an unknown schema id.
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       std::map<std::string, std::string> metadata = {},
                       const std::string& message_encoding = "cdr");
  /// Registers a channel with a given id (the id is kept as is). Re-adding an identical channel
  /// returns its id. @throws std::invalid_argument on id conflicts or unknown schema.
  uint16_t add_channel(Channel channel);

  /// Appends a message (data copied). @throws std::invalid_argument for an unknown channel.
  void write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
             uint64_t publish_time_ns, const void* data, size_t size);
  void write(const Message& message);

  /// Writes a Metadata record (outside chunks).
  void write_metadata(const Metadata& metadata);

  /// Closes the open chunk now (if it holds anything), writes it and fflush()es.
  void flush();
  /// Closes the open chunk if its first message is `chunk_interval_ns` older than `now_ns`
  /// (call from an idle timer so a quiet recorder still bounds its loss).
  void flush_if_due(uint64_t now_ns);

  /// Flushes, writes DataEnd, the summary, the Footer and the magic, and closes the file.
  /// Idempotent. @throws std::system_error on I/O errors.
  void close();

  bool is_open() const;
  /// Bytes written to the file so far.
  uint64_t file_offset() const;
  uint64_t message_count() const;
  uint64_t chunk_count() const;
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hyfcq::mcap
