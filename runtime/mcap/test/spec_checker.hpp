#pragma once
/// @file An independent, minimal MCAP checker written from the specification
/// (foxglove/mcap docs/specification/README.md) that does NOT use the library's parser. It
/// walks the records from the magic, checks opcodes and lengths, decompresses chunks with zstd
/// directly, checks CRCs with zlib, checks that every index points where it says, and counts
/// messages per channel. Used by mcap_spec_check_test (files of McapWriter) and the recorder
/// tests (files of `hyfcq record`).
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace hyfcq::mcap::spec {

inline constexpr uint8_t kSpecMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

/// Little-endian cursor over a byte range; every read is bounds-checked with gtest asserts
/// turned into exceptions (so a failing check stops the walk).
struct Cursor {
  const uint8_t* p;
  size_t n;
  size_t i{0};
  uint64_t le(int bytes) {
    if (i + bytes > n) throw std::runtime_error("read past end of field range");
    uint64_t v = 0;
    for (int k = 0; k < bytes; ++k) v |= static_cast<uint64_t>(p[i + k]) << (8 * k);
    i += bytes;
    return v;
  }
  std::string str() {
    const uint64_t len = le(4);
    if (i + len > n) throw std::runtime_error("string past end");
    std::string s(reinterpret_cast<const char*>(p + i), len);
    i += len;
    return s;
  }
  void skip(uint64_t len) {
    if (i + len > n) throw std::runtime_error("skip past end");
    i += len;
  }
  bool done() const { return i == n; }
};

inline uint32_t zcrc(const uint8_t* p, size_t n) {
  return static_cast<uint32_t>(crc32(0L, p, static_cast<uInt>(n)));
}

struct Record {
  uint8_t op;
  uint64_t offset;  // of the opcode byte
  uint64_t len;     // content length
  const uint8_t* body;
};

/// Splits [begin, end) of `f` into records; throws on a bad length.
inline std::vector<Record> split_records(const std::vector<uint8_t>& f, uint64_t begin, uint64_t end) {
  std::vector<Record> out;
  uint64_t pos = begin;
  while (pos < end) {
    if (end - pos < 9) throw std::runtime_error("partial record prefix at " + std::to_string(pos));
    Cursor c{f.data() + pos + 1, 8};
    const uint64_t len = c.le(8);
    if (len > end - pos - 9) throw std::runtime_error("record overruns at " + std::to_string(pos));
    out.push_back(Record{f[pos], pos, len, f.data() + pos + 9});
    pos += 9 + len;
  }
  return out;
}

struct SpecReport {
  std::map<uint16_t, uint64_t> messages_per_channel;
  std::map<uint16_t, std::string> channel_topics;  ///< from the Channel records in chunks
  /// Message data per channel in file order (only with collect_payloads).
  std::map<uint16_t, std::vector<std::vector<uint8_t>>> payloads;
  uint64_t chunks{0};
  uint64_t message_indexes{0};
  uint64_t chunk_indexes{0};
  uint64_t metadata{0};
  std::set<std::string> compressions;
  std::string library;
};

/// The checker: throws std::runtime_error naming the first structural error.
inline SpecReport spec_check(const std::vector<uint8_t>& f, bool collect_payloads = false) {
  SpecReport rep;
  if (f.size() < 8 + 8 + 29) throw std::runtime_error("too small");
  if (std::memcmp(f.data(), kSpecMagic, 8) != 0) throw std::runtime_error("bad leading magic");
  if (std::memcmp(f.data() + f.size() - 8, kSpecMagic, 8) != 0) {
    throw std::runtime_error("bad trailing magic");
  }
  const std::vector<Record> all = split_records(f, 8, f.size() - 8);
  if (all.empty() || all.front().op != 0x01) throw std::runtime_error("first record not Header");
  if (all.back().op != 0x02 || all.back().len != 20) throw std::runtime_error("last not Footer");
  {
    Cursor h{all.front().body, all.front().len};
    h.str();  // profile
    rep.library = h.str();
  }

  // Data section: up to and including DataEnd.
  size_t k = 1;
  std::set<uint16_t> schema_ids, channel_ids;
  std::map<uint64_t, uint64_t> chunk_lengths;  // chunk offset -> record length
  std::map<uint64_t, uint16_t> message_index_at;  // offset -> channel id
  // For MessageIndex checks: the last chunk's decompressed records.
  std::vector<uint8_t> last_chunk;
  bool data_end = false;
  for (; k < all.size(); ++k) {
    const Record& r = all[k];
    Cursor c{r.body, r.len};
    if (r.op == 0x0F) {  // DataEnd
      const uint32_t stored = static_cast<uint32_t>(c.le(4));
      if (stored != 0 && stored != zcrc(f.data(), r.offset)) {
        throw std::runtime_error("data section CRC mismatch");
      }
      data_end = true;
      ++k;
      break;
    }
    switch (r.op) {
      case 0x06: {  // Chunk
        const uint64_t start = c.le(8), end = c.le(8), usize = c.le(8);
        const uint32_t crc = static_cast<uint32_t>(c.le(4));
        const std::string comp = c.str();
        const uint64_t csize = c.le(8);
        if (c.i + csize != c.n) throw std::runtime_error("chunk records length mismatch");
        const uint8_t* payload = r.body + c.i;
        std::vector<uint8_t> recs(usize);
        if (comp == "zstd") {
          const size_t got = ZSTD_decompress(recs.data(), usize, payload, csize);
          if (ZSTD_isError(got) || got != usize) throw std::runtime_error("zstd failed");
        } else if (comp.empty()) {
          if (csize != usize) throw std::runtime_error("uncompressed size mismatch");
          std::memcpy(recs.data(), payload, usize);
        } else {
          throw std::runtime_error("unknown compression " + comp);
        }
        rep.compressions.insert(comp);
        if (crc != 0 && crc != zcrc(recs.data(), recs.size())) {
          throw std::runtime_error("chunk CRC mismatch at " + std::to_string(r.offset));
        }
        uint64_t lo = ~0ull, hi = 0;
        for (const Record& in : split_records(recs, 0, recs.size())) {
          Cursor ic{in.body, in.len};
          if (in.op == 0x03) {
            const uint16_t id = static_cast<uint16_t>(ic.le(2));
            if (id == 0) throw std::runtime_error("schema id 0");
            schema_ids.insert(id);
          } else if (in.op == 0x04) {
            const uint16_t id = static_cast<uint16_t>(ic.le(2));
            const uint16_t sid = static_cast<uint16_t>(ic.le(2));
            if (sid != 0 && !schema_ids.count(sid)) throw std::runtime_error("channel before schema");
            channel_ids.insert(id);
            rep.channel_topics[id] = ic.str();
          } else if (in.op == 0x05) {
            const uint16_t ch = static_cast<uint16_t>(ic.le(2));
            ic.le(4);
            const uint64_t log_time = ic.le(8);
            ic.le(8);  // publish time; the rest of the record is the message data
            if (!channel_ids.count(ch)) throw std::runtime_error("message before channel");
            ++rep.messages_per_channel[ch];
            if (collect_payloads) rep.payloads[ch].emplace_back(in.body + ic.i, in.body + in.len);
            lo = std::min(lo, log_time);
            hi = std::max(hi, log_time);
          } else {
            throw std::runtime_error("unexpected opcode inside chunk");
          }
        }
        if (hi > 0 && (lo != start || hi != end)) throw std::runtime_error("chunk time range");
        chunk_lengths[r.offset] = 9 + r.len;
        last_chunk = std::move(recs);
        ++rep.chunks;
        break;
      }
      case 0x07: {  // MessageIndex: entries point at Messages of this channel in the last chunk
        const uint16_t ch = static_cast<uint16_t>(c.le(2));
        const uint64_t bytes = c.le(4);
        if (bytes % 16 != 0 || c.i + bytes != c.n) throw std::runtime_error("bad MessageIndex");
        for (uint64_t e = 0; e < bytes / 16; ++e) {
          const uint64_t t = c.le(8), off = c.le(8);
          if (off + 9 + 2 + 4 + 8 > last_chunk.size() || last_chunk[off] != 0x05) {
            throw std::runtime_error("MessageIndex offset not on a Message");
          }
          Cursor m{last_chunk.data() + off + 9, last_chunk.size() - off - 9};
          if (m.le(2) != ch) throw std::runtime_error("MessageIndex channel mismatch");
          m.le(4);
          if (m.le(8) != t) throw std::runtime_error("MessageIndex time mismatch");
        }
        message_index_at[r.offset] = ch;
        ++rep.message_indexes;
        break;
      }
      case 0x0C:
        c.str();
        ++rep.metadata;
        break;
      case 0x03: case 0x04: case 0x05: case 0x09:
        break;  // allowed in the data section (not produced by our writer outside chunks)
      default:
        throw std::runtime_error("opcode not allowed in data section: " + std::to_string(r.op));
    }
  }
  if (!data_end) throw std::runtime_error("no DataEnd");

  // Footer and summary.
  const Record& footer = all.back();
  Cursor fc{footer.body, footer.len};
  const uint64_t summary_start = fc.le(8), summary_offset_start = fc.le(8);
  const uint32_t summary_crc = static_cast<uint32_t>(fc.le(4));
  if (summary_start != (k < all.size() ? all[k].offset : 0)) {
    throw std::runtime_error("summary_start does not follow DataEnd");
  }
  if (summary_crc != 0 &&
      summary_crc != zcrc(f.data() + summary_start, footer.offset + 1 + 8 + 8 + 8 - summary_start)) {
    throw std::runtime_error("summary CRC mismatch");
  }
  std::vector<uint8_t> seen_groups;
  std::map<uint8_t, std::pair<uint64_t, uint64_t>> groups;  // opcode -> (start, length)
  uint64_t stats_messages = 0;
  bool stats_seen = false;
  for (; k + 1 < all.size(); ++k) {
    const Record& r = all[k];
    Cursor c{r.body, r.len};
    if (r.op == 0x0E) {  // SummaryOffset
      if (r.offset < summary_offset_start) throw std::runtime_error("SummaryOffset before its section");
      const uint8_t op = static_cast<uint8_t>(c.le(1));
      const uint64_t start = c.le(8), len = c.le(8);
      if (!groups.count(op) || groups[op].first != start || groups[op].second != len) {
        throw std::runtime_error("SummaryOffset does not match its group");
      }
      continue;
    }
    if (seen_groups.empty() || seen_groups.back() != r.op) {
      for (uint8_t g : seen_groups) {
        if (g == r.op) throw std::runtime_error("summary not grouped by opcode");
      }
      seen_groups.push_back(r.op);
      groups[r.op] = {r.offset, 0};
    }
    groups[r.op].second += 9 + r.len;
    if (r.op == 0x08) {  // ChunkIndex
      c.le(8);
      c.le(8);
      const uint64_t off = c.le(8), len = c.le(8);
      if (off >= f.size() || f[off] != 0x06 || !chunk_lengths.count(off) ||
          chunk_lengths[off] != len) {
        throw std::runtime_error("ChunkIndex does not point to a Chunk");
      }
      const uint64_t map_bytes = c.le(4);
      for (uint64_t e = 0; e < map_bytes / 10; ++e) {
        const uint16_t ch = static_cast<uint16_t>(c.le(2));
        const uint64_t mi = c.le(8);
        if (!message_index_at.count(mi) || message_index_at[mi] != ch) {
          throw std::runtime_error("ChunkIndex message_index_offsets wrong");
        }
      }
      ++rep.chunk_indexes;
    } else if (r.op == 0x0B) {  // Statistics
      stats_messages = c.le(8);
      stats_seen = true;
    } else if (r.op == 0x0D) {  // MetadataIndex
      const uint64_t off = c.le(8);
      if (f[off] != 0x0C) throw std::runtime_error("MetadataIndex not on Metadata");
    } else if (r.op != 0x03 && r.op != 0x04 && r.op != 0x0A) {
      throw std::runtime_error("opcode not allowed in summary: " + std::to_string(r.op));
    }
  }
  uint64_t total = 0;
  for (const auto& [ch, n] : rep.messages_per_channel) total += n;
  if (!stats_seen || stats_messages != total) throw std::runtime_error("Statistics count wrong");
  return rep;
}

}  // namespace hyfcq::mcap::spec
