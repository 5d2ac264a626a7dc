#pragma once
/// @file Internal: little-endian record encoding/decoding and CRC32 for the MCAP library.
#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "hyfcq/mcap/types.hpp"

namespace hyfcq::mcap::detail {

/// Size of a record prefix: opcode (u8) + content length (u64).
constexpr uint64_t kRecordPrefixSize = 9;
/// Footer record size including its prefix.
constexpr uint64_t kFooterRecordSize = kRecordPrefixSize + 8 + 8 + 4;

/// zlib CRC32, continuing from `crc` (start with 0).
inline uint32_t crc32_update(uint32_t crc, const uint8_t* data, size_t size) {
  // zlib takes uInt lengths; feed large buffers piecewise.
  while (size > 0) {
    const size_t n = size > (1u << 30) ? (1u << 30) : size;
    crc = static_cast<uint32_t>(::crc32(crc, data, static_cast<uInt>(n)));
    data += n;
    size -= n;
  }
  return crc;
}

/// Appends little-endian fields to a byte buffer.
class Encoder {
 public:
  explicit Encoder(std::vector<uint8_t>* out) : out_(out) {}

  void u8(uint8_t v) { out_->push_back(v); }
  void u16(uint16_t v) { le(v, 2); }
  void u32(uint32_t v) { le(v, 4); }
  void u64(uint64_t v) { le(v, 8); }
  void bytes(const uint8_t* data, size_t size) { out_->insert(out_->end(), data, data + size); }
  void string(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    bytes(reinterpret_cast<const uint8_t*>(s.data()), s.size());
  }
  void string_map(const std::map<std::string, std::string>& m) {
    const size_t len_pos = begin_length32();
    for (const auto& [k, v] : m) {
      string(k);
      string(v);
    }
    end_length32(len_pos);
  }
  /// Starts a u32 byte-length prefix; returns its position for end_length32().
  size_t begin_length32() {
    const size_t pos = out_->size();
    u32(0);
    return pos;
  }
  void end_length32(size_t pos) {
    const uint64_t len = out_->size() - pos - 4;
    for (int i = 0; i < 4; ++i) (*out_)[pos + i] = static_cast<uint8_t>(len >> (8 * i));
  }
  /// Starts a record: opcode + u64 length placeholder; returns its position for end_record().
  size_t begin_record(Opcode op) {
    const size_t pos = out_->size();
    u8(static_cast<uint8_t>(op));
    u64(0);
    return pos;
  }
  void end_record(size_t pos) {
    const uint64_t len = out_->size() - pos - kRecordPrefixSize;
    for (int i = 0; i < 8; ++i) (*out_)[pos + 1 + i] = static_cast<uint8_t>(len >> (8 * i));
  }

 private:
  void le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_->push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t>* out_;
};

/// Reads little-endian fields from a record's content with bounds checks. Errors throw
/// McapError naming the record and its file offset.
class Decoder {
 public:
  Decoder(const uint8_t* data, size_t size, uint64_t record_offset, std::string record_name)
      : data_(data), size_(size), record_offset_(record_offset), name_(std::move(record_name)) {}

  uint8_t u8() { return static_cast<uint8_t>(le(1)); }
  uint16_t u16() { return static_cast<uint16_t>(le(2)); }
  uint32_t u32() { return static_cast<uint32_t>(le(4)); }
  uint64_t u64() { return le(8); }
  std::string string() {
    const uint32_t n = u32();
    need(n, "string");
    std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
    pos_ += n;
    return s;
  }
  std::vector<uint8_t> bytes(uint64_t n) {
    need(n, "bytes");
    std::vector<uint8_t> v(data_ + pos_, data_ + pos_ + n);
    pos_ += n;
    return v;
  }
  /// Pointer to the next `n` bytes (advances).
  const uint8_t* view(uint64_t n) {
    need(n, "bytes");
    const uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  std::map<std::string, std::string> string_map() {
    const uint32_t len = u32();
    need(len, "map");
    const size_t end = pos_ + len;
    std::map<std::string, std::string> m;
    while (pos_ < end) {
      std::string k = string();
      std::string v = string();
      if (pos_ > end) fail("map entry overruns the map length");
      m.emplace(std::move(k), std::move(v));
    }
    return m;
  }
  template <typename K>
  std::map<K, uint64_t> int_map() {
    const uint32_t len = u32();
    need(len, "map");
    if (len % (sizeof(K) + 8) != 0) fail("map length is not a multiple of the entry size");
    std::map<K, uint64_t> m;
    const size_t end = pos_ + len;
    while (pos_ < end) {
      const K k = static_cast<K>(le(sizeof(K)));
      m[k] = u64();
    }
    return m;
  }
  size_t remaining() const { return size_ - pos_; }
  size_t position() const { return pos_; }

  [[noreturn]] void fail(const std::string& why) const {
    throw McapError("malformed " + name_ + " at offset " + std::to_string(record_offset_) + ": " +
                        why,
                    record_offset_, name_);
  }

 private:
  void need(uint64_t n, const char* what) const {
    if (n > size_ - pos_) {
      fail(std::string(what) + " of " + std::to_string(n) + " bytes exceeds the record (" +
           std::to_string(size_ - pos_) + " left)");
    }
  }
  uint64_t le(size_t n) {
    need(n, "field");
    uint64_t v = 0;
    for (size_t i = 0; i < n; ++i) v |= static_cast<uint64_t>(data_[pos_ + i]) << (8 * i);
    pos_ += n;
    return v;
  }

  const uint8_t* data_;
  size_t size_;
  size_t pos_{0};
  uint64_t record_offset_;
  std::string name_;
};

/// Little-endian u64 from 8 bytes.
inline uint64_t load_u64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  return v;
}
inline uint32_t load_u32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p[i]) << (8 * i);
  return v;
}

std::string hex32(uint32_t v);

}  // namespace hyfcq::mcap::detail
