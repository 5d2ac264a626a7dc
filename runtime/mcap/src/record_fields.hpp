#pragma once
/// @file Internal: the field layout of the MCAP records that the writer writes and the reader
/// parses whole (Schema, Channel, Statistics, ChunkIndex, MetadataIndex, SummaryOffset). Each
/// layout is listed once, in for_each_field(); FieldEncoder and FieldDecoder turn that walk over
/// the fields into writing or reading them.
#include <cstdint>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "codec.hpp"

namespace hyfcq::mcap::detail {

template <class>
inline constexpr bool kNoFieldLayout = false;

/// Calls `fields(f1, f2, ...)` once with the record's fields in wire order. `Record` may be
/// const (for encoding).
template <class Record, class Fields>
void for_each_field(Record& r, Fields&& fields) {
  using R = std::remove_const_t<Record>;
  if constexpr (std::is_same_v<R, Schema>) {
    fields(r.id, r.name, r.encoding, r.data);
  } else if constexpr (std::is_same_v<R, Channel>) {
    fields(r.id, r.schema_id, r.topic, r.message_encoding, r.metadata);
  } else if constexpr (std::is_same_v<R, Statistics>) {
    fields(r.message_count, r.schema_count, r.channel_count, r.attachment_count, r.metadata_count,
           r.chunk_count, r.message_start_time_ns, r.message_end_time_ns, r.channel_message_counts);
  } else if constexpr (std::is_same_v<R, ChunkIndex>) {
    fields(r.message_start_time_ns, r.message_end_time_ns, r.chunk_start_offset, r.chunk_length,
           r.message_index_offsets, r.message_index_length, r.compression, r.compressed_size,
           r.uncompressed_size);
  } else if constexpr (std::is_same_v<R, MetadataIndex>) {
    fields(r.offset, r.length, r.name);
  } else if constexpr (std::is_same_v<R, SummaryOffset>) {
    fields(r.group_opcode, r.group_start, r.group_length);
  } else {
    static_assert(kNoFieldLayout<R>, "no MCAP field layout for this record type");
  }
}

/// Appends fields in MCAP's encoding of their types: integers little-endian, strings and byte
/// arrays after a u32 length, maps after a u32 byte length.
class FieldEncoder {
 public:
  explicit FieldEncoder(Encoder& e) : e_(e) {}

  template <class... Field>
  void operator()(const Field&... fields) {
    (write(fields), ...);
  }

 private:
  void write(uint8_t v) { e_.u8(v); }
  void write(uint16_t v) { e_.u16(v); }
  void write(uint32_t v) { e_.u32(v); }
  void write(uint64_t v) { e_.u64(v); }
  void write(const std::string& s) { e_.string(s); }
  void write(const std::vector<uint8_t>& bytes) {
    e_.u32(static_cast<uint32_t>(bytes.size()));
    e_.bytes(bytes.data(), bytes.size());
  }
  void write(const std::map<std::string, std::string>& m) { e_.string_map(m); }
  void write(const std::map<uint16_t, uint64_t>& m) {
    const size_t length_pos = e_.begin_length32();
    for (const auto& [key, value] : m) {
      e_.u16(key);
      e_.u64(value);
    }
    e_.end_length32(length_pos);
  }

  Encoder& e_;
};

/// Reads fields encoded as FieldEncoder writes them (bounds-checked by the Decoder).
class FieldDecoder {
 public:
  explicit FieldDecoder(Decoder& d) : d_(d) {}

  template <class... Field>
  void operator()(Field&... fields) {
    (read(fields), ...);  // left to right: the wire order
  }

 private:
  void read(uint8_t& v) { v = d_.u8(); }
  void read(uint16_t& v) { v = d_.u16(); }
  void read(uint32_t& v) { v = d_.u32(); }
  void read(uint64_t& v) { v = d_.u64(); }
  void read(std::string& s) { s = d_.string(); }
  void read(std::vector<uint8_t>& bytes) {
    const uint32_t n = d_.u32();
    bytes = d_.bytes(n);
  }
  void read(std::map<std::string, std::string>& m) { m = d_.string_map(); }
  void read(std::map<uint16_t, uint64_t>& m) { m = d_.int_map<uint16_t>(); }

  Decoder& d_;
};

/// Parses a record's fields from the start of `d`'s content; what follows them stays unread.
template <class Record>
Record decode_fields(Decoder& d) {
  Record r;
  for_each_field(r, FieldDecoder(d));
  return r;
}

/// Appends `r` as one complete record with opcode `op`.
template <class Record>
void encode_record(Encoder& e, Opcode op, const Record& r) {
  const size_t pos = e.begin_record(op);
  for_each_field(r, FieldEncoder(e));
  e.end_record(pos);
}

}  // namespace hyfcq::mcap::detail
