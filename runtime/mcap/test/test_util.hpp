#pragma once
/// @file Helpers for the MCAP tests: temp files and a reproducible sample recording.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "hyfcq/mcap/writer.hpp"

namespace hyfcq::mcap::test {

/// Writer options with small chunks (many chunks from a short sample).
inline McapWriterOptions chunked(Compression c, uint64_t chunk_size_bytes) {
  McapWriterOptions o;
  o.compression = c;
  o.chunk_size_bytes = chunk_size_bytes;
  return o;
}

/// Test name suffix of a suite run for both compressions ("none", "zstd").
inline std::string compression_name(const ::testing::TestParamInfo<Compression>& info) {
  return info.param == Compression::kZstd ? "zstd" : "none";
}

/// A fresh private directory under $TMPDIR (or /tmp), removed by the destructor.
class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base ? base : "/tmp") + "/hyfcq_mcap_test_XXXXXX";
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

inline std::vector<uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

inline void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes,
                        size_t count) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(count));
}
inline void write_bytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  write_bytes(path, bytes, bytes.size());
}

/// What a sample recording contains.
struct Sample {
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<Message> messages;
  std::vector<Metadata> metadata;
};

/// Writes a reproducible recording: 2 schemas, 3 channels (one without schema), `n` messages
/// at 1 kHz of log time with random sizes/content, 2 metadata records.
inline Sample write_sample(const std::string& path, McapWriterOptions options, int n = 3000,
                           uint32_t seed = 1) {
  Sample s;
  McapWriter w(path, options);
  const std::string idl_a =
      "module hyfcq { module msg { struct Odometry { int64 stamp_ns; double x_m; }; }; };";
  const uint16_t sa = w.add_schema("hyfcq::msg::Odometry", idl_a);
  Schema binary;
  binary.name = "hyfcq::msg::Blob";
  binary.encoding = "omgidl";
  binary.data = {0x00, 0xff, 0x10, 0x00, 0x7f};
  const uint16_t sb = w.add_schema(binary);
  const uint16_t c1 = w.add_channel(sa, "/odometry", {{"qos", "reliability: best_effort"}});
  const uint16_t c2 = w.add_channel(sb, "/blob");
  const uint16_t c3 = w.add_channel(0, "/raw", {{"a", "1"}, {"b", "2"}}, "x-raw");
  s.schemas.push_back(Schema{sa, "hyfcq::msg::Odometry", "omgidl",
                             std::vector<uint8_t>(idl_a.begin(), idl_a.end())});
  binary.id = sb;
  s.schemas.push_back(binary);
  s.channels.push_back(Channel{c1, sa, "/odometry", "cdr", {{"qos", "reliability: best_effort"}}});
  s.channels.push_back(Channel{c2, sb, "/blob", "cdr", {}});
  s.channels.push_back(Channel{c3, 0, "/raw", "x-raw", {{"a", "1"}, {"b", "2"}}});

  Metadata m1{"run", {{"robot_id", "hyfcq-01"}, {"seed", std::to_string(seed)}}};
  w.write_metadata(m1);
  s.metadata.push_back(m1);

  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> size_dist(0, 300);
  std::uniform_int_distribution<int> byte_dist(0, 255);
  const uint16_t ids[3] = {c1, c2, c3};
  uint32_t seq[3] = {0, 0, 0};
  for (int i = 0; i < n; ++i) {
    Message m;
    const int k = i % 3;
    m.channel_id = ids[k];
    m.sequence = seq[k]++;
    m.log_time_ns = 1'000'000'000ull + static_cast<uint64_t>(i) * 1'000'000ull;
    m.publish_time_ns = m.log_time_ns - 12345;
    m.data.resize(static_cast<size_t>(size_dist(rng)));
    for (auto& b : m.data) b = static_cast<uint8_t>(byte_dist(rng));
    w.write(m);
    s.messages.push_back(std::move(m));
  }
  Metadata m2{"end", {{"status", "ok"}}};
  w.write_metadata(m2);
  s.metadata.push_back(m2);
  w.close();
  return s;
}

}  // namespace hyfcq::mcap::test
