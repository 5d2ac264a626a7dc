#include "hyfcq/mcap/reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <system_error>

#include "codec.hpp"
#include "record_fields.hpp"

namespace hyfcq::mcap {

using detail::decode_fields;
using detail::Decoder;
using detail::kRecordPrefixSize;

namespace detail {

std::string hex32(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08x", v);
  return buf;
}

}  // namespace detail

std::string opcode_name(uint8_t opcode) {
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::kHeader: return "Header";
    case Opcode::kFooter: return "Footer";
    case Opcode::kSchema: return "Schema";
    case Opcode::kChannel: return "Channel";
    case Opcode::kMessage: return "Message";
    case Opcode::kChunk: return "Chunk";
    case Opcode::kMessageIndex: return "MessageIndex";
    case Opcode::kChunkIndex: return "ChunkIndex";
    case Opcode::kAttachment: return "Attachment";
    case Opcode::kAttachmentIndex: return "AttachmentIndex";
    case Opcode::kStatistics: return "Statistics";
    case Opcode::kMetadata: return "Metadata";
    case Opcode::kMetadataIndex: return "MetadataIndex";
    case Opcode::kSummaryOffset: return "SummaryOffset";
    case Opcode::kDataEnd: return "DataEnd";
  }
  char buf[16];
  std::snprintf(buf, sizeof(buf), "opcode 0x%02x", static_cast<unsigned>(opcode));
  return buf;
}

namespace {

/// Upper bound on a chunk's uncompressed size we are willing to allocate.
constexpr uint64_t kMaxChunkUncompressedBytes = uint64_t{4} << 30;

std::string at(uint64_t offset) { return " at offset " + std::to_string(offset); }

/// First output buffer of a chunk's decompression: the writer's default chunk (768 KiB) fits.
constexpr uint64_t kInitialDecompressBytes = uint64_t{1} << 20;

/// Decompresses the zstd frame(s) of a Chunk into exactly `uncompressed_size` bytes. The output
/// buffer grows with what the frames really produce (starting at 1 MiB, doubling), so a tiny
/// corrupt chunk whose header claims gigabytes cannot make the reader allocate them (found by
/// fuzz_mcap_reader: a 95-byte file allocated 4 GiB).
std::vector<uint8_t> decompress_zstd(const uint8_t* payload, uint64_t compressed_size,
                                     uint64_t uncompressed_size, uint64_t offset) {
  const auto fail = [&](const std::string& what) -> McapError {
    return McapError("zstd error in Chunk" + at(offset) + ": " + what, offset, "Chunk");
  };
  std::unique_ptr<ZSTD_DStream, size_t (*)(ZSTD_DStream*)> stream(ZSTD_createDStream(),
                                                                   ZSTD_freeDStream);
  if (!stream) throw fail("cannot create a decompression stream");
  // One byte more than expected: producing it proves the frame is too large.
  const uint64_t limit = uncompressed_size + 1;
  std::vector<uint8_t> out(std::min(limit, std::max(kInitialDecompressBytes, 16 * compressed_size)));
  ZSTD_inBuffer in{payload, compressed_size, 0};
  size_t produced = 0;
  while (true) {
    ZSTD_outBuffer buffer{out.data(), out.size(), produced};
    const size_t ret = ZSTD_decompressStream(stream.get(), &buffer, &in);
    if (ZSTD_isError(ret)) throw fail(ZSTD_getErrorName(ret));
    produced = buffer.pos;
    if (produced > uncompressed_size) {
      throw McapError("malformed Chunk" + at(offset) + ": decompresses to more than " +
                          "uncompressed_size " + std::to_string(uncompressed_size) + " bytes",
                      offset, "Chunk");
    }
    if (ret == 0 && in.pos == in.size) break;
    if (in.pos == in.size && buffer.pos < buffer.size) throw fail("truncated zstd frame");
    if (buffer.pos == buffer.size) out.resize(std::min<uint64_t>(limit, 2 * out.size()));
  }
  out.resize(produced);
  return out;
}

/// Read-only file with positional reads.
class File {
 public:
  explicit File(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) {
      throw std::system_error(errno, std::generic_category(), "cannot open MCAP file " + path);
    }
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
      const int err = errno;
      ::close(fd_);
      throw std::system_error(err, std::generic_category(), "cannot stat MCAP file " + path);
    }
    size_ = static_cast<uint64_t>(st.st_size);
  }
  ~File() { ::close(fd_); }
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  uint64_t size() const { return size_; }

  void read(uint64_t offset, size_t n, uint8_t* out) const {
    size_t done = 0;
    while (done < n) {
      const ssize_t r = ::pread(fd_, out + done, n - done, static_cast<off_t>(offset + done));
      if (r < 0) {
        if (errno == EINTR) continue;
        throw std::system_error(errno, std::generic_category(),
                                "cannot read MCAP file " + path_ + at(offset + done));
      }
      if (r == 0) {
        throw McapError("unexpected end of file " + path_ + at(offset + done), offset + done,
                        "file");
      }
      done += static_cast<size_t>(r);
    }
  }
  std::vector<uint8_t> read(uint64_t offset, size_t n) const {
    std::vector<uint8_t> v(n);
    read(offset, n, v.data());
    return v;
  }

 private:
  std::string path_;
  int fd_{-1};
  uint64_t size_{0};
};

/// Counts one more message logged at `log_time_ns` into `count` and the [first, last] log-time
/// range of the messages counted so far.
void count_log_time(uint64_t log_time_ns, uint64_t* count, uint64_t* first_ns, uint64_t* last_ns) {
  if (*count == 0) {
    *first_ns = *last_ns = log_time_ns;
  } else {
    *first_ns = std::min(*first_ns, log_time_ns);
    *last_ns = std::max(*last_ns, log_time_ns);
  }
  ++*count;
}

/// Adds `record` to `known` under its id unless that id is there already; returns false if the
/// record there is a different one.
template <class Record>
bool add_or_match(std::map<uint16_t, Record>& known, Record record) {
  const auto it = known.find(record.id);
  if (it == known.end()) {
    known.emplace(record.id, std::move(record));
    return true;
  }
  return it->second == record;
}

/// Adds a record of the data section (`record_name`: "Schema" or "Channel", found at `offset`)
/// to `known`; throws if an earlier one with the same id differs from it.
template <class Record>
void add_data_record(std::map<uint16_t, Record>& known, Record record, const char* record_name,
                     uint64_t offset) {
  const uint16_t id = record.id;
  if (!add_or_match(known, std::move(record))) {
    throw McapError(std::string(record_name) + " " + std::to_string(id) + at(offset) +
                        " differs from an earlier " + record_name + " with the same id",
                    offset, record_name);
  }
}

/// Adds the summary's records (`record_name`: "Schema" or "Channel", the summary starting at
/// `summary_start`) to those of the data section; throws if one differs from the data's.
template <class Record>
void add_summary_records(const std::map<uint16_t, Record>& summary,
                         std::map<uint16_t, Record>& data, const char* record_name,
                         uint64_t summary_start) {
  for (const auto& [id, record] : summary) {
    if (!add_or_match(data, record)) {
      throw McapError(std::string(record_name) + " " + std::to_string(id) + " in the summary" +
                          at(summary_start) + " differs from the data section",
                      summary_start, record_name);
    }
  }
}

}  // namespace

McapReader::McapReader(const std::string& path, McapReaderOptions options)
    : path_(path), options_(options) {
  {
    File file(path_);
    file_size_ = file.size();
    if (file_size_ < kMagic.size()) {
      throw McapError("not an MCAP file: bad magic at offset 0 (" + path_ + " is only " +
                          std::to_string(file_size_) + " bytes)",
                      0, "magic");
    }
    uint8_t magic[8];
    file.read(0, sizeof(magic), magic);
    if (std::memcmp(magic, kMagic.data(), kMagic.size()) != 0) {
      throw McapError("not an MCAP file: bad magic at offset 0 (" + path_ + ")", 0, "magic");
    }
  }
  read_footer_and_summary();
  scan(&data_, nullptr);
  check_summary_against_data();
}

void McapReader::read_footer_and_summary() {
  File file(path_);
  const uint64_t size = file.size();
  const uint64_t tail = detail::kFooterRecordSize + kMagic.size();
  if (size < kMagic.size() + tail) return;
  const std::vector<uint8_t> buf = file.read(size - tail, tail);
  if (std::memcmp(buf.data() + detail::kFooterRecordSize, kMagic.data(), kMagic.size()) != 0) {
    return;  // no trailing magic: cut short, the scan finds where
  }
  const uint64_t footer_offset = size - tail;
  if (buf[0] != static_cast<uint8_t>(Opcode::kFooter) ||
      detail::load_u64(buf.data() + 1) != detail::kFooterRecordSize - kRecordPrefixSize) {
    throw McapError("malformed Footer" + at(footer_offset) +
                        ": trailing magic present but no 20-byte Footer record before it",
                    footer_offset, "Footer");
  }
  has_footer_ = true;
  footer_offset_ = footer_offset;
  summary_start_ = detail::load_u64(buf.data() + 9);
  summary_offset_start_ = detail::load_u64(buf.data() + 17);
  const uint32_t summary_crc = detail::load_u32(buf.data() + 25);
  if (summary_start_ == 0) {
    if (summary_offset_start_ != 0) {
      throw McapError("malformed Footer" + at(footer_offset) +
                          ": summary_offset_start set without summary_start",
                      footer_offset, "Footer");
    }
    return;
  }
  if (summary_start_ < kMagic.size() || summary_start_ > footer_offset ||
      (summary_offset_start_ != 0 &&
       (summary_offset_start_ < summary_start_ || summary_offset_start_ > footer_offset))) {
    throw McapError("malformed Footer" + at(footer_offset) + ": summary_start " +
                        std::to_string(summary_start_) + " / summary_offset_start " +
                        std::to_string(summary_offset_start_) + " outside the file",
                    footer_offset, "Footer");
  }

  const std::vector<uint8_t> summary =
      file.read(summary_start_, footer_offset - summary_start_);
  if (options_.verify_crcs && summary_crc != 0) {
    uint32_t crc = detail::crc32_update(0, summary.data(), summary.size());
    crc = detail::crc32_update(crc, buf.data(), 1 + 8 + 8 + 8);
    if (crc != summary_crc) {
      throw McapError("CRC mismatch in summary section" + at(summary_start_) + " (Footer" +
                          at(footer_offset) + " stores " + detail::hex32(summary_crc) +
                          ", computed " + detail::hex32(crc) + ")",
                      summary_start_, "Summary");
    }
  }

  uint64_t pos = 0;
  while (pos < summary.size()) {
    const uint64_t file_pos = summary_start_ + pos;
    if (summary.size() - pos < kRecordPrefixSize) {
      throw McapError("truncated record header in summary section" + at(file_pos), file_pos,
                      "record");
    }
    const uint8_t op = summary[pos];
    const uint64_t len = detail::load_u64(summary.data() + pos + 1);
    const std::string name = opcode_name(op);
    if (len > summary.size() - pos - kRecordPrefixSize) {
      throw McapError("truncated " + name + at(file_pos) + " (length " + std::to_string(len) +
                          " overruns the summary section)",
                      file_pos, name);
    }
    Decoder d(summary.data() + pos + kRecordPrefixSize, len, file_pos, name);
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema: {
        Schema s = decode_fields<Schema>(d);
        if (s.id != 0) summary_schemas_[s.id] = std::move(s);
        break;
      }
      case Opcode::kChannel: {
        Channel c = decode_fields<Channel>(d);
        summary_channels_[c.id] = std::move(c);
        break;
      }
      case Opcode::kStatistics:
        if (summary_stats_) throw McapError("second Statistics record" + at(file_pos), file_pos, name);
        summary_stats_ = decode_fields<Statistics>(d);
        summary_statistics_offset_ = file_pos;
        break;
      case Opcode::kChunkIndex:
        chunk_indexes_.push_back(decode_fields<ChunkIndex>(d));
        break;
      case Opcode::kMetadataIndex:
        metadata_indexes_.push_back(decode_fields<MetadataIndex>(d));
        break;
      case Opcode::kSummaryOffset: {
        const auto [group_op, group_start, group_length] = decode_fields<SummaryOffset>(d);
        if (group_start < summary_start_ || group_start + group_length > footer_offset ||
            (group_length > 0 && summary[group_start - summary_start_] != group_op)) {
          throw McapError("SummaryOffset" + at(file_pos) + " for " + opcode_name(group_op) +
                              " points to offset " + std::to_string(group_start) +
                              ", which does not start that group",
                          file_pos, name);
        }
        break;
      }
      case Opcode::kAttachmentIndex:
        break;
      default:
        if (op < 0x80) {
          throw McapError("unexpected " + name + " in summary section" + at(file_pos), file_pos,
                          name);
        }
        break;  // application extension: ignored
    }
    pos += kRecordPrefixSize + len;
  }
  has_summary_ = true;
}

/// One pass over the data section (scan()): the Header, then record by record up to DataEnd,
/// with the record handlers shared by the data section and the contents of Chunks.
class McapReader::Scanner {
 public:
  Scanner(const McapReader& reader, ScanState* st, const std::function<void(const MessageView&)>* fn)
      : r_(reader),
        st_(st),
        fn_(fn),
        file_(reader.path_),
        size_(file_.size()),
        // Where the data section must end.
        limit_(reader.has_footer_
                   ? (reader.summary_start_ != 0 ? reader.summary_start_ : reader.footer_offset_)
                   : size_),
        data_crc_(detail::crc32_update(0, kMagic.data(), kMagic.size())) {}

  void run() {
    if (!read_header()) return;
    // A damaged record in a file cut short ends the usable data (salvage_damaged_tail).
    const bool salvage =
        r_.options_.salvage_damaged_tail && r_.options_.allow_truncated && !r_.has_footer_;
    while (pos_ < limit_) {
      const uint64_t record_offset = pos_;
      Step step = Step::kNext;
      try {
        step = read_record();
      } catch (const McapError& e) {
        if (!salvage) throw;
        st_->truncated = true;
        st_->damaged_tail = true;
        st_->truncation_offset = record_offset;
        st_->truncation_reason = std::string("damaged data from offset ") +
                                 std::to_string(record_offset) + " to the end (" +
                                 std::to_string(size_) + "): " + e.what();
        return;
      }
      if (step == Step::kStop) return;
      if (step == Step::kDataEnd) break;
    }
    if (!r_.has_footer_) {
      if (data_end_seen_) {
        // The data section is complete; the file was cut in the summary or footer.
        truncate("summary section (no Footer)", pos_);
      } else {
        truncate("file (no DataEnd/Footer)", pos_);
      }
    }
    st_->stats.schema_count = static_cast<uint16_t>(st_->schemas.size());
    st_->stats.channel_count = static_cast<uint32_t>(st_->channels.size());
  }

 private:
  enum class Step { kNext, kDataEnd, kStop };

  /// A record cut short: an error with a Footer or without allow_truncated, else the end of
  /// the usable data.
  void truncate(const std::string& what, uint64_t offset) {
    const std::string msg = "truncated " + what + at(offset) + " (" + r_.path_ + " ends at " +
                            std::to_string(size_) + ")";
    if (r_.has_footer_) {
      throw McapError(what + at(offset) + " overruns the data section, which ends at " +
                          std::to_string(limit_),
                      offset, what);
    }
    if (!r_.options_.allow_truncated) throw McapError(msg, offset, what);
    st_->truncated = true;
    st_->truncation_offset = offset;
    st_->truncation_reason = msg;
  }

  bool read_header();
  Step read_record();
  void on_data_record(uint8_t op, Decoder& d, const std::string& name);
  void on_schema(Decoder& d, uint64_t offset);
  void on_channel(Decoder& d, uint64_t offset);
  void on_message(Decoder& d, uint64_t offset, ChunkInfo* chunk);
  void on_chunk(const std::vector<uint8_t>& content, uint64_t offset);
  /// The records of a Chunk, decompressed into `decompressed` if needed and CRC-checked.
  const uint8_t* chunk_records(const ChunkInfo& info, const uint8_t* payload, uint32_t stored_crc,
                               std::vector<uint8_t>* decompressed) const;
  void on_attachment(Decoder& d, const std::string& name);

  const McapReader& r_;
  ScanState* st_;
  const std::function<void(const MessageView&)>* fn_;
  File file_;
  const uint64_t size_;
  const uint64_t limit_;
  uint32_t data_crc_;
  uint64_t pos_{kMagic.size()};
  bool data_end_seen_{false};
  std::vector<uint8_t> content_;  // of the current data-section record
};

bool McapReader::Scanner::read_header() {
  const uint64_t pos = pos_;
  if (limit_ - pos < kRecordPrefixSize) {
    truncate("Header", pos);
    return false;
  }
  uint8_t prefix[kRecordPrefixSize];
  file_.read(pos, sizeof(prefix), prefix);
  if (prefix[0] != static_cast<uint8_t>(Opcode::kHeader)) {
    throw McapError("expected Header" + at(pos) + ", found " + opcode_name(prefix[0]), pos,
                    "Header");
  }
  const uint64_t len = detail::load_u64(prefix + 1);
  if (len > limit_ - pos - kRecordPrefixSize) {
    truncate("Header", pos);
    return false;
  }
  const std::vector<uint8_t> content = file_.read(pos + kRecordPrefixSize, len);
  Decoder d(content.data(), content.size(), pos, "Header");
  st_->header.profile = d.string();
  st_->header.library = d.string();
  data_crc_ = detail::crc32_update(data_crc_, prefix, sizeof(prefix));
  data_crc_ = detail::crc32_update(data_crc_, content.data(), content.size());
  pos_ += kRecordPrefixSize + len;
  return true;
}

McapReader::Scanner::Step McapReader::Scanner::read_record() {
  const uint64_t pos = pos_;
  if (limit_ - pos < kRecordPrefixSize) {
    truncate("record header", pos);
    return Step::kStop;
  }
  uint8_t prefix[kRecordPrefixSize];
  file_.read(pos, sizeof(prefix), prefix);
  const uint8_t op = prefix[0];
  const uint64_t len = detail::load_u64(prefix + 1);
  const std::string name = opcode_name(op);
  if (op == 0 && !r_.has_footer_) {
    // A crash can leave a zero-filled tail (file extended, data never written).
    truncate("record (zero-filled tail)", pos);
    return Step::kStop;
  }
  if (len > limit_ - pos - kRecordPrefixSize) {
    truncate(name, pos);
    return Step::kStop;
  }
  content_.resize(len);
  file_.read(pos + kRecordPrefixSize, len, content_.data());
  Decoder d(content_.data(), content_.size(), pos, name);

  if (static_cast<Opcode>(op) == Opcode::kDataEnd) {
    const uint32_t stored = d.u32();
    if (r_.options_.verify_crcs && stored != 0 && stored != data_crc_) {
      throw McapError("CRC mismatch in data section: DataEnd" + at(pos) + " stores " +
                          detail::hex32(stored) + ", computed " + detail::hex32(data_crc_),
                      pos, name);
    }
    st_->data_end_offset = pos;
    data_end_seen_ = true;
    pos_ += kRecordPrefixSize + len;
    return Step::kDataEnd;
  }
  data_crc_ = detail::crc32_update(data_crc_, prefix, sizeof(prefix));
  data_crc_ = detail::crc32_update(data_crc_, content_.data(), content_.size());
  on_data_record(op, d, name);
  pos_ += kRecordPrefixSize + len;
  return Step::kNext;
}

void McapReader::Scanner::on_data_record(uint8_t op, Decoder& d, const std::string& name) {
  const uint64_t pos = pos_;
  switch (static_cast<Opcode>(op)) {
    case Opcode::kSchema: on_schema(d, pos); break;
    case Opcode::kChannel: on_channel(d, pos); break;
    case Opcode::kMessage: on_message(d, pos, nullptr); break;
    case Opcode::kChunk: on_chunk(content_, pos); break;
    case Opcode::kMessageIndex: {
      const uint16_t channel_id = d.u16();
      const uint32_t n = d.u32();
      if (n % 16 != 0 || n != d.remaining()) {
        throw McapError("malformed MessageIndex" + at(pos) + " for channel " +
                            std::to_string(channel_id) + ": array of " + std::to_string(n) +
                            " bytes",
                        pos, name);
      }
      break;
    }
    case Opcode::kAttachment: on_attachment(d, name); break;
    case Opcode::kMetadata: {
      Metadata m;
      m.name = d.string();
      m.entries = d.string_map();
      st_->metadata.push_back(std::move(m));
      ++st_->stats.metadata_count;
      break;
    }
    case Opcode::kHeader:
    case Opcode::kFooter:
    case Opcode::kChunkIndex:
    case Opcode::kAttachmentIndex:
    case Opcode::kStatistics:
    case Opcode::kMetadataIndex:
    case Opcode::kSummaryOffset:
      throw McapError("unexpected " + name + " in the data section" + at(pos), pos, name);
    default:
      if (op < 0x80) {
        throw McapError("invalid record " + name + at(pos), pos, name);
      }
      break;  // application extension: ignored
  }
}

void McapReader::Scanner::on_attachment(Decoder& d, const std::string& name) {
  const uint64_t pos = pos_;
  d.u64();  // log_time
  d.u64();  // create_time
  d.string();
  d.string();
  const uint64_t n = d.u64();
  d.view(n);
  const size_t covered = d.position();
  const uint32_t stored = d.u32();
  if (r_.options_.verify_crcs && stored != 0) {
    const uint32_t crc = detail::crc32_update(0, content_.data(), covered);
    if (crc != stored) {
      throw McapError("CRC mismatch in Attachment" + at(pos) + " (stored " +
                          detail::hex32(stored) + ", computed " + detail::hex32(crc) + ")",
                      pos, name);
    }
  }
  ++st_->stats.attachment_count;
}

void McapReader::Scanner::on_schema(Decoder& d, uint64_t offset) {
  Schema s = decode_fields<Schema>(d);
  if (s.id == 0) return;  // invalid per spec; ignored
  add_data_record(st_->schemas, std::move(s), "Schema", offset);
}

void McapReader::Scanner::on_channel(Decoder& d, uint64_t offset) {
  Channel c = decode_fields<Channel>(d);
  if (c.schema_id != 0 && st_->schemas.count(c.schema_id) == 0) {
    throw McapError("Channel " + std::to_string(c.id) + at(offset) +
                        " refers to unknown schema " + std::to_string(c.schema_id),
                    offset, "Channel");
  }
  add_data_record(st_->channels, std::move(c), "Channel", offset);
}

void McapReader::Scanner::on_message(Decoder& d, uint64_t offset, ChunkInfo* chunk) {
  Message m;
  m.channel_id = d.u16();
  m.sequence = d.u32();
  m.log_time_ns = d.u64();
  m.publish_time_ns = d.u64();
  auto ch = st_->channels.find(m.channel_id);
  if (ch == st_->channels.end()) {
    throw McapError("Message" + at(offset) + " refers to unknown channel " +
                        std::to_string(m.channel_id),
                    offset, "Message");
  }
  Statistics& s = st_->stats;
  count_log_time(m.log_time_ns, &s.message_count, &s.message_start_time_ns, &s.message_end_time_ns);
  ++s.channel_message_counts[m.channel_id];
  ChannelStats& cs = st_->channel_stats[m.channel_id];
  count_log_time(m.log_time_ns, &cs.message_count, &cs.first_log_time_ns, &cs.last_log_time_ns);
  if (chunk) ++chunk->message_count;
  if (fn_) {
    m.data = d.bytes(d.remaining());
    const Schema* schema = nullptr;
    if (ch->second.schema_id != 0) schema = &st_->schemas.at(ch->second.schema_id);
    (*fn_)(MessageView{m, ch->second, schema});
  }
}

const uint8_t* McapReader::Scanner::chunk_records(const ChunkInfo& info, const uint8_t* payload,
                                                  uint32_t stored_crc,
                                                  std::vector<uint8_t>* decompressed) const {
  const uint64_t offset = info.offset;
  const uint8_t* records = payload;
  if (info.compression.empty()) {
    if (info.compressed_size != info.uncompressed_size) {
      throw McapError("malformed Chunk" + at(offset) + ": uncompressed records are " +
                          std::to_string(info.compressed_size) +
                          " bytes but uncompressed_size says " +
                          std::to_string(info.uncompressed_size),
                      offset, "Chunk");
    }
  } else if (info.compression == "zstd") {
    if (info.uncompressed_size > kMaxChunkUncompressedBytes) {
      throw McapError("malformed Chunk" + at(offset) + ": uncompressed_size " +
                          std::to_string(info.uncompressed_size) + " is implausible",
                      offset, "Chunk");
    }
    // Check the frame's declared size before allocating (a corrupt header must not make us
    // allocate gigabytes).
    const unsigned long long declared = ZSTD_getFrameContentSize(payload, info.compressed_size);
    if (declared == ZSTD_CONTENTSIZE_ERROR) {
      throw McapError("zstd error in Chunk" + at(offset) + ": not a zstd frame", offset, "Chunk");
    }
    if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared != info.uncompressed_size) {
      throw McapError("malformed Chunk" + at(offset) + ": zstd frame holds " +
                          std::to_string(declared) + " bytes, uncompressed_size says " +
                          std::to_string(info.uncompressed_size),
                      offset, "Chunk");
    }
    *decompressed = decompress_zstd(payload, info.compressed_size, info.uncompressed_size, offset);
    const size_t n = decompressed->size();
    if (n != info.uncompressed_size) {
      throw McapError("malformed Chunk" + at(offset) + ": decompressed to " + std::to_string(n) +
                          " bytes, uncompressed_size says " +
                          std::to_string(info.uncompressed_size),
                      offset, "Chunk");
    }
    records = decompressed->data();
  } else {
    throw McapError("unsupported compression '" + info.compression + "' in Chunk" + at(offset),
                    offset, "Chunk");
  }
  if (r_.options_.verify_crcs && stored_crc != 0) {
    const uint32_t crc = detail::crc32_update(0, records, info.uncompressed_size);
    if (crc != stored_crc) {
      throw McapError("CRC mismatch in Chunk" + at(offset) + " (stored " +
                          detail::hex32(stored_crc) + ", computed " + detail::hex32(crc) + ")",
                      offset, "Chunk");
    }
  }
  return records;
}

void McapReader::Scanner::on_chunk(const std::vector<uint8_t>& content, uint64_t offset) {
  Decoder d(content.data(), content.size(), offset, "Chunk");
  ChunkInfo info;
  info.offset = offset;
  info.length = kRecordPrefixSize + content.size();
  info.message_start_time_ns = d.u64();
  info.message_end_time_ns = d.u64();
  info.uncompressed_size = d.u64();
  const uint32_t stored_crc = d.u32();
  info.compression = d.string();
  info.compressed_size = d.u64();
  const uint8_t* payload = d.view(info.compressed_size);
  std::vector<uint8_t> decompressed;
  const uint8_t* records = chunk_records(info, payload, stored_crc, &decompressed);

  uint64_t pos = 0;
  while (pos < info.uncompressed_size) {
    if (info.uncompressed_size - pos < kRecordPrefixSize) {
      throw McapError("malformed Chunk" + at(offset) + ": partial record header at inner offset " +
                          std::to_string(pos),
                      offset, "Chunk");
    }
    const uint8_t op = records[pos];
    const uint64_t len = detail::load_u64(records + pos + 1);
    if (len > info.uncompressed_size - pos - kRecordPrefixSize) {
      throw McapError("malformed Chunk" + at(offset) + ": " + opcode_name(op) +
                          " at inner offset " + std::to_string(pos) + " overruns the chunk",
                      offset, "Chunk");
    }
    Decoder inner(records + pos + kRecordPrefixSize, len, offset, opcode_name(op) + " in Chunk");
    switch (static_cast<Opcode>(op)) {
      case Opcode::kSchema: on_schema(inner, offset); break;
      case Opcode::kChannel: on_channel(inner, offset); break;
      case Opcode::kMessage: on_message(inner, offset, &info); break;
      default:
        throw McapError("unexpected " + opcode_name(op) + " record inside Chunk" + at(offset) +
                            " (inner offset " + std::to_string(pos) + ")",
                        offset, "Chunk");
    }
    pos += kRecordPrefixSize + len;
  }
  ++st_->stats.chunk_count;
  st_->chunks.push_back(std::move(info));
}

void McapReader::scan(ScanState* st, const std::function<void(const MessageView&)>* fn) const {
  Scanner(*this, st, fn).run();
}

void McapReader::check_summary_against_data() {
  if (!has_summary_) return;
  add_summary_records(summary_schemas_, data_.schemas, "Schema", summary_start_);
  add_summary_records(summary_channels_, data_.channels, "Channel", summary_start_);
  if (summary_stats_) {
    const Statistics& s = *summary_stats_;
    const Statistics& d = data_.stats;
    auto mismatch = [&](const char* field, uint64_t summary, uint64_t data) {
      throw McapError("Statistics" + at(summary_statistics_offset_) + ": " + field + " is " +
                          std::to_string(summary) + " but the data section has " +
                          std::to_string(data),
                      summary_statistics_offset_, "Statistics");
    };
    if (s.message_count != d.message_count) {
      mismatch("message_count", s.message_count, d.message_count);
    }
    if (s.chunk_count != d.chunk_count) mismatch("chunk_count", s.chunk_count, d.chunk_count);
    if (s.metadata_count != d.metadata_count) {
      mismatch("metadata_count", s.metadata_count, d.metadata_count);
    }
    if (!s.channel_message_counts.empty() && s.channel_message_counts != d.channel_message_counts) {
      mismatch("a channel_message_counts entry", s.channel_message_counts.size(),
               d.channel_message_counts.size());
    }
  }
  for (const ChunkIndex& ci : chunk_indexes_) {
    const auto it = std::find_if(data_.chunks.begin(), data_.chunks.end(), [&](const ChunkInfo& c) {
      return c.offset == ci.chunk_start_offset;
    });
    if (it == data_.chunks.end() || it->length != ci.chunk_length) {
      throw McapError("ChunkIndex points to offset " + std::to_string(ci.chunk_start_offset) +
                          ", which is not a Chunk record of length " +
                          std::to_string(ci.chunk_length),
                      ci.chunk_start_offset, "ChunkIndex");
    }
  }
}

void McapReader::for_each_message(const std::function<void(const MessageView&)>& fn) const {
  ScanState st;
  scan(&st, &fn);
}

std::vector<Message> McapReader::read_messages() const {
  std::vector<Message> out;
  out.reserve(data_.stats.message_count);
  for_each_message([&](const MessageView& v) { out.push_back(v.message); });
  return out;
}

}  // namespace hyfcq::mcap
