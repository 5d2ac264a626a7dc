#include "hyfcq/mcap/tools.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "hyfcq/mcap/reader.hpp"

namespace hyfcq::mcap {
namespace {

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return a == b;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace

RecoverResult recover(const std::string& in_path, const std::string& out_path,
                      McapWriterOptions options) {
  if (same_file(in_path, out_path)) {
    throw std::invalid_argument("mcap recover: output " + out_path + " is the input file");
  }
  McapReaderOptions ropts;
  ropts.allow_truncated = true;
  ropts.salvage_damaged_tail = true;
  const McapReader reader(in_path, ropts);

  RecoverResult result;
  result.input_truncated = reader.truncated();
  result.input_damaged = reader.damaged_tail();
  result.input_reason = reader.truncation_reason();
  result.input_usable_bytes = reader.truncated() ? reader.truncation_offset() : reader.file_size();
  result.input_dropped_bytes = reader.file_size() - result.input_usable_bytes;
  result.chunks_read = reader.chunks().size();

  options.profile = reader.header().profile;
  McapWriter writer(out_path, options);
  for (const auto& [id, schema] : reader.schemas()) {
    writer.add_schema(schema);
    ++result.schemas;
  }
  for (const auto& [id, channel] : reader.channels()) {
    writer.add_channel(channel);
    ++result.channels;
  }
  for (const Metadata& m : reader.metadata()) {
    writer.write_metadata(m);
    ++result.metadata;
  }
  reader.for_each_message([&](const MessageView& v) {
    writer.write(v.message);
    ++result.messages;
  });
  writer.close();
  return result;
}

McapInfo info(const std::string& path) {
  const McapReader reader(path);
  McapInfo out;
  out.path = path;
  out.file_size_bytes = reader.file_size();
  out.profile = reader.header().profile;
  out.library = reader.header().library;
  const Statistics& st = reader.statistics();
  out.message_count = st.message_count;
  out.start_time_ns = st.message_start_time_ns;
  out.end_time_ns = st.message_end_time_ns;
  out.duration_s = static_cast<double>(st.message_end_time_ns - st.message_start_time_ns) * 1e-9;
  out.metadata_count = reader.metadata().size();
  out.has_summary = reader.has_summary();
  out.truncated = reader.truncated();
  for (const ChunkInfo& c : reader.chunks()) {
    ++out.chunk_compression[c.compression.empty() ? "none" : c.compression];
    ++out.chunk_count;
    out.chunk_compressed_bytes += c.compressed_size;
    out.chunk_uncompressed_bytes += c.uncompressed_size;
  }
  for (const auto& [id, ch] : reader.channels()) {
    ChannelInfo ci;
    ci.id = id;
    ci.topic = ch.topic;
    ci.message_encoding = ch.message_encoding;
    if (auto s = reader.schemas().find(ch.schema_id); s != reader.schemas().end()) {
      ci.schema_name = s->second.name;
      ci.schema_encoding = s->second.encoding;
    }
    if (auto cs = reader.channel_stats().find(id); cs != reader.channel_stats().end()) {
      ci.message_count = cs->second.message_count;
      ci.first_log_time_ns = cs->second.first_log_time_ns;
      ci.last_log_time_ns = cs->second.last_log_time_ns;
      const uint64_t span_ns = ci.last_log_time_ns - ci.first_log_time_ns;
      if (ci.message_count >= 2 && span_ns > 0) {
        ci.rate_hz = static_cast<double>(ci.message_count - 1) / (static_cast<double>(span_ns) * 1e-9);
      }
    }
    out.channels.push_back(std::move(ci));
  }
  return out;
}

std::string format_info(const McapInfo& info) {
  std::ostringstream os;
  char buf[256];
  os << "path:        " << info.path << "\n";
  os << "size:        " << info.file_size_bytes << " bytes"
     << (info.truncated ? " (TRUNCATED: no footer; run recover)" : "") << "\n";
  os << "library:     " << info.library << "\n";
  os << "profile:     " << (info.profile.empty() ? "\"\"" : info.profile) << "\n";
  os << "messages:    " << info.message_count << "\n";
  std::snprintf(buf, sizeof(buf), "duration:    %.3f s\n", info.duration_s);
  os << buf;
  os << "start:       " << info.start_time_ns << " ns\nend:         " << info.end_time_ns
     << " ns\n";
  os << "chunks:      " << info.chunk_count;
  for (const auto& [name, n] : info.chunk_compression) os << " [" << name << ": " << n << "]";
  if (info.chunk_uncompressed_bytes > 0) {
    std::snprintf(buf, sizeof(buf), " ratio %.2f",
                  static_cast<double>(info.chunk_compressed_bytes) /
                      static_cast<double>(info.chunk_uncompressed_bytes));
    os << buf;
  }
  os << "\nmetadata:    " << info.metadata_count << "\nsummary:     "
     << (info.has_summary ? "yes" : "no") << "\nchannels:\n";
  for (const ChannelInfo& c : info.channels) {
    std::snprintf(buf, sizeof(buf), "  (%u) %-40s %8llu msgs (%.2f Hz) : %s [%s/%s]\n",
                  static_cast<unsigned>(c.id), c.topic.c_str(),
                  static_cast<unsigned long long>(c.message_count), c.rate_hz,
                  c.schema_name.empty() ? "<no schema>" : c.schema_name.c_str(),
                  c.schema_encoding.c_str(), c.message_encoding.c_str());
    os << buf;
  }
  return os.str();
}

}  // namespace hyfcq::mcap
