#include "hyfcq/mcap/writer.hpp"

#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <limits>
#include <system_error>

#include "codec.hpp"
#include "record_fields.hpp"

namespace hyfcq::mcap {

using detail::encode_record;
using detail::Encoder;

struct McapWriter::Impl {
  std::string path;
  McapWriterOptions options;
  std::FILE* file{nullptr};
  uint64_t offset{0};
  uint32_t data_crc{0};
  bool in_data_section{true};

  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;

  // Open chunk.
  std::vector<uint8_t> chunk_records;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_message_index;
  uint64_t chunk_start_ns{0};
  uint64_t chunk_end_ns{0};
  uint64_t chunk_first_ns{0};
  bool chunk_has_messages{false};

  // Summary material.
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<MetadataIndex> metadata_indexes;
  Statistics stats;

  // Reused across chunks (no per-chunk context setup or large allocations).
  ZSTD_CCtx* zstd{nullptr};
  std::vector<uint8_t> compressed;
  std::vector<uint8_t> record_buf;

  ~Impl() {
    if (file) std::fclose(file);
    if (zstd) ZSTD_freeCCtx(zstd);
  }

  [[noreturn]] void io_error(const char* what) const {
    throw std::system_error(errno, std::generic_category(),
                            std::string(what) + " MCAP file " + path);
  }

  void write_out(const uint8_t* data, size_t size) {
    if (size == 0) return;
    if (std::fwrite(data, 1, size, file) != size) io_error("cannot write");
    if (in_data_section && options.data_section_crc) {
      data_crc = detail::crc32_update(data_crc, data, size);
    }
    offset += size;
  }
  void write_out(const std::vector<uint8_t>& buf) { write_out(buf.data(), buf.size()); }

  void require_open() const {
    if (!file) throw std::logic_error("McapWriter: file " + path + " is closed");
  }

  /// Writes `record` (a Schema or Channel with its final id) into the open chunk and keeps it in
  /// `known`; returns its id. If `known` has that id already, nothing is written: the record
  /// there must be equal ("<kind> id N already used by '<its label>'" otherwise).
  template <class Record>
  uint16_t write_once(std::map<uint16_t, Record>& known, Opcode op, Record record, const char* kind,
                      std::string Record::*label) {
    if (auto it = known.find(record.id); it != known.end()) {
      if (it->second == record) return record.id;
      throw std::invalid_argument("McapWriter: " + std::string(kind) + " id " +
                                  std::to_string(record.id) + " already used by '" +
                                  it->second.*label + "'");
    }
    Encoder e(&chunk_records);
    encode_record(e, op, record);
    const uint16_t id = record.id;
    known.emplace(id, std::move(record));
    return id;
  }

  void flush_chunk() {
    if (chunk_records.empty()) return;
    const uint64_t chunk_offset = offset;
    const uint32_t crc =
        options.chunk_crc ? detail::crc32_update(0, chunk_records.data(), chunk_records.size())
                          : 0;
    const std::vector<uint8_t>* payload = &chunk_records;
    if (options.compression == Compression::kZstd) {
      if (zstd == nullptr) {
        zstd = ZSTD_createCCtx();
        if (zstd == nullptr) throw std::runtime_error("zstd: cannot create a compression context for " + path);
      }
      compressed.resize(ZSTD_compressBound(chunk_records.size()));
      const size_t n = ZSTD_compressCCtx(zstd, compressed.data(), compressed.size(), chunk_records.data(),
                                         chunk_records.size(), options.zstd_level);
      if (ZSTD_isError(n)) {
        throw std::runtime_error("zstd compression failed for " + path + ": " +
                                 ZSTD_getErrorName(n));
      }
      compressed.resize(n);
      payload = &compressed;
    }

    // The Chunk record: its fixed fields, then the (compressed) records written straight from
    // their buffer (no copy of the payload).
    std::vector<uint8_t>& buf = record_buf;
    buf.clear();
    Encoder e(&buf);
    const std::string name = compression_name(options.compression);
    const uint64_t content_length = 8 + 8 + 8 + 4 + 4 + name.size() + 8 + payload->size();
    e.u8(static_cast<uint8_t>(Opcode::kChunk));
    e.u64(content_length);
    e.u64(chunk_has_messages ? chunk_start_ns : 0);
    e.u64(chunk_has_messages ? chunk_end_ns : 0);
    e.u64(chunk_records.size());
    e.u32(crc);
    e.string(name);
    e.u64(payload->size());
    write_out(buf);
    write_out(payload->data(), payload->size());
    const uint64_t chunk_length = offset - chunk_offset;

    ChunkIndex index;
    index.message_start_time_ns = chunk_has_messages ? chunk_start_ns : 0;
    index.message_end_time_ns = chunk_has_messages ? chunk_end_ns : 0;
    index.chunk_start_offset = chunk_offset;
    index.chunk_length = chunk_length;
    index.compression = compression_name(options.compression);
    index.compressed_size = payload->size();
    index.uncompressed_size = chunk_records.size();

    const uint64_t index_start = offset;
    for (const auto& [channel_id, entries] : chunk_message_index) {
      buf.clear();  // MessageIndex records, one per channel
      const size_t r = e.begin_record(Opcode::kMessageIndex);
      e.u16(channel_id);
      e.u32(static_cast<uint32_t>(entries.size() * 16));
      for (const auto& [log_time, rel_offset] : entries) {
        e.u64(log_time);
        e.u64(rel_offset);
      }
      e.end_record(r);
      index.message_index_offsets[channel_id] = offset;
      write_out(buf);
    }
    index.message_index_length = offset - index_start;
    chunk_indexes.push_back(std::move(index));
    ++stats.chunk_count;

    chunk_records.clear();
    chunk_message_index.clear();
    chunk_has_messages = false;
    if (std::fflush(file) != 0) io_error("cannot flush");
  }
};

const char* compression_name(Compression compression) {
  return compression == Compression::kZstd ? "zstd" : "";
}

McapWriter::McapWriter(const std::string& path, McapWriterOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->options = std::move(options);
  if (impl_->options.chunk_size_bytes == 0) {
    throw std::invalid_argument("McapWriterOptions: chunk_size_bytes must be > 0");
  }
  // "x" (glibc, C11): O_EXCL, so an existing recording is never replaced by accident.
  impl_->file = std::fopen(path.c_str(), impl_->options.exclusive ? "wbx" : "wb");
  if (!impl_->file) impl_->io_error("cannot create");
  impl_->write_out(kMagic.data(), kMagic.size());
  std::vector<uint8_t> buf;
  Encoder e(&buf);
  const size_t rec = e.begin_record(Opcode::kHeader);
  e.string(impl_->options.profile);
  e.string(impl_->options.library);
  e.end_record(rec);
  impl_->write_out(buf);
  if (std::fflush(impl_->file) != 0) impl_->io_error("cannot flush");
}

McapWriter::~McapWriter() {
  if (!impl_) return;
  try {
    close();
  } catch (...) {
    // Never throw from a destructor; the file is left as written (recoverable).
  }
}

McapWriter::McapWriter(McapWriter&&) noexcept = default;
McapWriter& McapWriter::operator=(McapWriter&& other) noexcept {
  if (this != &other) {
    if (impl_) {
      try {
        close();
      } catch (...) {
      }
    }
    impl_ = std::move(other.impl_);
  }
  return *this;
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& data,
                                const std::string& encoding) {
  Schema s;
  s.name = name;
  s.encoding = encoding;
  s.data.assign(data.begin(), data.end());
  return add_schema(std::move(s));
}

uint16_t McapWriter::add_schema(Schema schema) {
  impl_->require_open();
  auto& schemas = impl_->schemas;
  if (schema.id == 0) {
    for (const auto& [id, existing] : schemas) {
      if (existing.name == schema.name && existing.encoding == schema.encoding &&
          existing.data == schema.data) {
        return id;
      }
    }
    uint16_t id = schemas.empty() ? 1 : static_cast<uint16_t>(schemas.rbegin()->first + 1);
    if (id == 0) throw std::invalid_argument("McapWriter: out of schema ids");
    schema.id = id;
  }
  return impl_->write_once(schemas, Opcode::kSchema, std::move(schema), "schema", &Schema::name);
}

uint16_t McapWriter::add_channel(uint16_t schema_id, const std::string& topic,
                                 std::map<std::string, std::string> metadata,
                                 const std::string& message_encoding) {
  Channel c;
  c.id = impl_->channels.empty() ? 1
                                 : static_cast<uint16_t>(impl_->channels.rbegin()->first + 1);
  if (c.id == 0) throw std::invalid_argument("McapWriter: out of channel ids");
  c.schema_id = schema_id;
  c.topic = topic;
  c.message_encoding = message_encoding;
  c.metadata = std::move(metadata);
  return add_channel(std::move(c));
}

uint16_t McapWriter::add_channel(Channel channel) {
  impl_->require_open();
  if (channel.schema_id != 0 && impl_->schemas.count(channel.schema_id) == 0) {
    throw std::invalid_argument("McapWriter: channel '" + channel.topic +
                                "' refers to unknown schema id " +
                                std::to_string(channel.schema_id));
  }
  return impl_->write_once(impl_->channels, Opcode::kChannel, std::move(channel), "channel",
                           &Channel::topic);
}

void McapWriter::write(const Message& m) {
  write(m.channel_id, m.sequence, m.log_time_ns, m.publish_time_ns, m.data.data(), m.data.size());
}

void McapWriter::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time_ns,
                       uint64_t publish_time_ns, const void* data, size_t size) {
  Impl& im = *impl_;
  im.require_open();
  if (im.channels.count(channel_id) == 0) {
    throw std::invalid_argument("McapWriter: unknown channel id " + std::to_string(channel_id));
  }
  // Time-based close: the chunk spans at most chunk_interval_ns of log time.
  if (im.chunk_has_messages && log_time_ns >= im.chunk_first_ns &&
      log_time_ns - im.chunk_first_ns >= im.options.chunk_interval_ns) {
    im.flush_chunk();
  }
  const uint64_t rel_offset = im.chunk_records.size();
  Encoder e(&im.chunk_records);
  const size_t rec = e.begin_record(Opcode::kMessage);
  e.u16(channel_id);
  e.u32(sequence);
  e.u64(log_time_ns);
  e.u64(publish_time_ns);
  e.bytes(static_cast<const uint8_t*>(data), size);
  e.end_record(rec);
  im.chunk_message_index[channel_id].emplace_back(log_time_ns, rel_offset);

  if (!im.chunk_has_messages) {
    im.chunk_has_messages = true;
    im.chunk_first_ns = log_time_ns;
    im.chunk_start_ns = log_time_ns;
    im.chunk_end_ns = log_time_ns;
  } else {
    im.chunk_start_ns = std::min(im.chunk_start_ns, log_time_ns);
    im.chunk_end_ns = std::max(im.chunk_end_ns, log_time_ns);
  }
  Statistics& st = im.stats;
  if (st.message_count == 0) {
    st.message_start_time_ns = log_time_ns;
    st.message_end_time_ns = log_time_ns;
  } else {
    st.message_start_time_ns = std::min(st.message_start_time_ns, log_time_ns);
    st.message_end_time_ns = std::max(st.message_end_time_ns, log_time_ns);
  }
  ++st.message_count;
  ++st.channel_message_counts[channel_id];

  if (im.chunk_records.size() >= im.options.chunk_size_bytes) im.flush_chunk();
}

void McapWriter::write_metadata(const Metadata& metadata) {
  Impl& im = *impl_;
  im.require_open();
  std::vector<uint8_t> buf;
  Encoder e(&buf);
  const size_t rec = e.begin_record(Opcode::kMetadata);
  e.string(metadata.name);
  e.string_map(metadata.entries);
  e.end_record(rec);
  MetadataIndex index{im.offset, buf.size(), metadata.name};
  im.write_out(buf);
  im.metadata_indexes.push_back(std::move(index));
  ++im.stats.metadata_count;
  if (std::fflush(im.file) != 0) im.io_error("cannot flush");
}

void McapWriter::flush() {
  impl_->require_open();
  impl_->flush_chunk();
}

void McapWriter::flush_if_due(uint64_t now_ns) {
  Impl& im = *impl_;
  im.require_open();
  if (im.chunk_has_messages && now_ns >= im.chunk_first_ns &&
      now_ns - im.chunk_first_ns >= im.options.chunk_interval_ns) {
    im.flush_chunk();
  }
}

void McapWriter::close() {
  if (!impl_ || !impl_->file) return;
  Impl& im = *impl_;
  im.flush_chunk();

  std::vector<uint8_t> buf;
  Encoder e(&buf);
  // DataEnd: its CRC covers everything before it.
  const size_t rec = e.begin_record(Opcode::kDataEnd);
  e.u32(im.options.data_section_crc ? im.data_crc : 0);
  e.end_record(rec);
  im.write_out(buf);
  im.in_data_section = false;

  // Summary section, grouped by opcode; remember each group for SummaryOffset.
  const uint64_t summary_start = im.offset;
  uint32_t summary_crc = 0;
  std::vector<SummaryOffset> groups;
  auto emit_group = [&](Opcode op, const std::vector<uint8_t>& records) {
    if (records.empty()) return;
    groups.push_back(SummaryOffset{static_cast<uint8_t>(op), im.offset, records.size()});
    summary_crc = detail::crc32_update(summary_crc, records.data(), records.size());
    im.write_out(records);
  };

  buf.clear();
  for (const auto& [id, s] : im.schemas) encode_record(e, Opcode::kSchema, s);
  emit_group(Opcode::kSchema, buf);

  buf.clear();
  for (const auto& [id, c] : im.channels) encode_record(e, Opcode::kChannel, c);
  emit_group(Opcode::kChannel, buf);

  buf.clear();
  Statistics& st = im.stats;
  st.schema_count = static_cast<uint16_t>(im.schemas.size());
  st.channel_count = static_cast<uint32_t>(im.channels.size());
  encode_record(e, Opcode::kStatistics, st);
  emit_group(Opcode::kStatistics, buf);

  buf.clear();
  for (const ChunkIndex& ci : im.chunk_indexes) encode_record(e, Opcode::kChunkIndex, ci);
  emit_group(Opcode::kChunkIndex, buf);

  buf.clear();
  for (const MetadataIndex& mi : im.metadata_indexes) encode_record(e, Opcode::kMetadataIndex, mi);
  emit_group(Opcode::kMetadataIndex, buf);

  const uint64_t summary_offset_start = im.offset;
  buf.clear();
  for (const SummaryOffset& so : groups) encode_record(e, Opcode::kSummaryOffset, so);
  summary_crc = detail::crc32_update(summary_crc, buf.data(), buf.size());
  im.write_out(buf);

  // Footer: the summary CRC also covers the footer's opcode, length and two offsets.
  buf.clear();
  e.u8(static_cast<uint8_t>(Opcode::kFooter));
  e.u64(detail::kFooterRecordSize - detail::kRecordPrefixSize);
  e.u64(summary_start);
  e.u64(summary_offset_start);
  summary_crc = detail::crc32_update(summary_crc, buf.data(), buf.size());
  e.u32(im.options.summary_crc ? summary_crc : 0);
  im.write_out(buf);
  im.write_out(kMagic.data(), kMagic.size());

  std::FILE* f = im.file;
  im.file = nullptr;
  if (std::fclose(f) != 0) im.io_error("cannot close");
}

bool McapWriter::is_open() const { return impl_ && impl_->file; }
uint64_t McapWriter::file_offset() const { return impl_->offset; }
uint64_t McapWriter::message_count() const { return impl_->stats.message_count; }
uint64_t McapWriter::chunk_count() const { return impl_->stats.chunk_count; }
const std::string& McapWriter::path() const { return impl_->path; }

}  // namespace hyfcq::mcap
