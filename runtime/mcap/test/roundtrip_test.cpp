#include <gtest/gtest.h>

#include <system_error>

#include "hyfcq/mcap/reader.hpp"
#include "hyfcq/mcap/tools.hpp"
#include "hyfcq/mcap/writer.hpp"
#include "test_util.hpp"

namespace hyfcq::mcap {
namespace {

using test::Sample;
using test::TempDir;

McapWriterOptions small_chunks(Compression c) { return test::chunked(c, 8 * 1024); }

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, EverythingComesBackByteIdenticalInOrder) {
  TempDir dir;
  const std::string path = dir.file("a.mcap");
  const Sample sample = test::write_sample(path, small_chunks(GetParam()));

  const McapReader r(path);
  EXPECT_EQ(r.header().profile, "");
  EXPECT_EQ(r.header().library, "hyfcq");
  EXPECT_TRUE(r.has_summary());
  EXPECT_FALSE(r.truncated());

  ASSERT_EQ(r.schemas().size(), sample.schemas.size());
  for (const Schema& s : sample.schemas) EXPECT_EQ(r.schemas().at(s.id), s);
  ASSERT_EQ(r.channels().size(), sample.channels.size());
  for (const Channel& c : sample.channels) EXPECT_EQ(r.channels().at(c.id), c);
  EXPECT_EQ(r.metadata(), sample.metadata);

  const std::vector<Message> messages = r.read_messages();
  ASSERT_EQ(messages.size(), sample.messages.size());
  for (size_t i = 0; i < messages.size(); ++i) {
    ASSERT_EQ(messages[i], sample.messages[i]) << "message " << i;
  }

  // Views carry the right channel and schema.
  size_t n = 0;
  r.for_each_message([&](const MessageView& v) {
    EXPECT_EQ(v.channel.id, v.message.channel_id);
    if (v.channel.schema_id == 0) {
      EXPECT_EQ(v.schema, nullptr);
    } else {
      ASSERT_NE(v.schema, nullptr);
      EXPECT_EQ(v.schema->id, v.channel.schema_id);
    }
    ++n;
  });
  EXPECT_EQ(n, sample.messages.size());

  // Several chunks, all indexed; summary statistics agree with the data.
  EXPECT_GT(r.chunks().size(), 10u);
  EXPECT_EQ(r.chunk_indexes().size(), r.chunks().size());
  ASSERT_TRUE(r.summary_statistics().has_value());
  const Statistics& st = *r.summary_statistics();
  EXPECT_EQ(st.message_count, sample.messages.size());
  EXPECT_EQ(st.schema_count, 2);
  EXPECT_EQ(st.channel_count, 3u);
  EXPECT_EQ(st.metadata_count, 2u);
  EXPECT_EQ(st.chunk_count, r.chunks().size());
  EXPECT_EQ(st.message_start_time_ns, sample.messages.front().log_time_ns);
  EXPECT_EQ(st.message_end_time_ns, sample.messages.back().log_time_ns);
  EXPECT_EQ(st.channel_message_counts.at(1), 1000u);
  for (const ChunkInfo& c : r.chunks()) {
    EXPECT_EQ(c.compression, GetParam() == Compression::kZstd ? "zstd" : "");
    EXPECT_LE(c.message_start_time_ns, c.message_end_time_ns);
  }
  if (GetParam() == Compression::kNone) {
    for (const ChunkInfo& c : r.chunks()) EXPECT_EQ(c.compressed_size, c.uncompressed_size);
  }
}

TEST_P(RoundTrip, StrictReaderAcceptsCompleteFile) {
  TempDir dir;
  const std::string path = dir.file("a.mcap");
  test::write_sample(path, small_chunks(GetParam()), 500);
  McapReaderOptions strict;
  strict.allow_truncated = false;
  EXPECT_NO_THROW(McapReader(path, strict));
}

INSTANTIATE_TEST_SUITE_P(Compression, RoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kZstd),
                         test::compression_name);

TEST(McapWriter, ZstdActuallyCompresses) {
  TempDir dir;
  McapWriterOptions o;
  McapWriter w(dir.file("z.mcap"), o);
  const uint16_t ch = w.add_channel(w.add_schema("T", "struct T { octet d[100]; };"), "/t");
  std::vector<uint8_t> zeros(1000, 0);
  for (uint64_t i = 0; i < 1000; ++i) w.write(ch, static_cast<uint32_t>(i), i, i, zeros.data(), zeros.size());
  w.close();
  const McapInfo inf = info(dir.file("z.mcap"));
  EXPECT_EQ(inf.chunk_compression.at("zstd"), inf.chunk_count);
  EXPECT_LT(inf.chunk_compressed_bytes * 20, inf.chunk_uncompressed_bytes);
  EXPECT_LT(inf.file_size_bytes, 100'000u);
}

TEST(McapWriter, ChunksCloseOnLogTimeInterval) {
  TempDir dir;
  McapWriterOptions o;
  o.chunk_interval_ns = 1'000'000'000;  // default, stated
  McapWriter w(dir.file("t.mcap"), o);
  const uint16_t ch = w.add_channel(w.add_schema("T", "struct T { long a; };"), "/t");
  const uint8_t payload[4] = {1, 2, 3, 4};
  // 10 Hz for 5 s -> 5 chunks of 10 messages.
  for (int i = 0; i < 50; ++i) {
    const uint64_t t = 7'000'000'000ull + static_cast<uint64_t>(i) * 100'000'000ull;
    w.write(ch, static_cast<uint32_t>(i), t, t, payload, sizeof(payload));
  }
  w.close();
  const McapReader r(dir.file("t.mcap"));
  ASSERT_EQ(r.chunks().size(), 5u);
  for (const ChunkInfo& c : r.chunks()) {
    EXPECT_EQ(c.message_count, 10u);
    EXPECT_LT(c.message_end_time_ns - c.message_start_time_ns, 1'000'000'000u);
  }
}

TEST(McapWriter, FlushedChunksAreReadableWhileWriting) {
  TempDir dir;
  const std::string path = dir.file("live.mcap");
  McapWriter w(path);
  const uint16_t ch = w.add_channel(w.add_schema("T", "struct T { long a; };"), "/t");
  const uint8_t payload[2] = {9, 9};
  for (uint64_t i = 0; i < 10; ++i) w.write(ch, 0, i, i, payload, 2);
  w.flush();
  for (uint64_t i = 10; i < 15; ++i) w.write(ch, 0, i, i, payload, 2);  // still buffered
  // 1.5 s after the second chunk's first message: due.
  w.flush_if_due(10 + 500'000'000);
  {
    const McapReader r(path);  // as if the recorder were killed now
    EXPECT_TRUE(r.truncated());
    EXPECT_FALSE(r.has_summary());
    EXPECT_EQ(r.statistics().message_count, 10u);
  }
  w.flush_if_due(10 + 1'000'000'000);
  {
    const McapReader r(path);
    EXPECT_EQ(r.statistics().message_count, 15u);
    EXPECT_EQ(r.chunks().size(), 2u);
  }
  w.close();
  const McapReader r(path);
  EXPECT_FALSE(r.truncated());
  EXPECT_EQ(r.statistics().message_count, 15u);
}

TEST(McapWriter, EmptyRecordingIsValid) {
  TempDir dir;
  { McapWriter w(dir.file("e.mcap")); }  // destructor closes
  const McapReader r(dir.file("e.mcap"));
  EXPECT_TRUE(r.has_summary());
  EXPECT_FALSE(r.truncated());
  EXPECT_EQ(r.statistics().message_count, 0u);
  EXPECT_TRUE(r.chunks().empty());
}

TEST(McapWriter, RejectsUnknownIdsAndConflicts) {
  TempDir dir;
  McapWriter w(dir.file("x.mcap"));
  EXPECT_THROW(w.add_channel(7, "/t"), std::invalid_argument);
  const uint16_t s = w.add_schema("T", "struct T { long a; };");
  EXPECT_EQ(w.add_schema("T", "struct T { long a; };"), s);  // identical: same id
  Schema other{s, "U", "omgidl", {}};
  EXPECT_THROW(w.add_schema(other), std::invalid_argument);
  const uint16_t c = w.add_channel(s, "/t");
  Channel clash{c, s, "/other", "cdr", {}};
  EXPECT_THROW(w.add_channel(clash), std::invalid_argument);
  const uint8_t b = 0;
  EXPECT_THROW(w.write(99, 0, 0, 0, &b, 1), std::invalid_argument);
  w.close();
  EXPECT_FALSE(w.is_open());
  EXPECT_THROW(w.write(c, 0, 0, 0, &b, 1), std::logic_error);
}

TEST(McapWriter, UncreatableFileNamesThePath) {
  try {
    McapWriter w("/nonexistent-dir-hyfcq/x.mcap");
    FAIL();
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir-hyfcq/x.mcap"), std::string::npos);
  }
}

TEST(McapInfo, SummarizesChannelsRatesAndDuration) {
  TempDir dir;
  const std::string path = dir.file("i.mcap");
  test::write_sample(path, small_chunks(Compression::kZstd), 3001);
  const McapInfo inf = info(path);
  EXPECT_EQ(inf.message_count, 3001u);
  EXPECT_NEAR(inf.duration_s, 3.0, 1e-9);  // 1 kHz
  EXPECT_EQ(inf.library, "hyfcq");
  EXPECT_TRUE(inf.has_summary);
  EXPECT_FALSE(inf.truncated);
  EXPECT_EQ(inf.metadata_count, 2u);
  ASSERT_EQ(inf.channels.size(), 3u);
  EXPECT_EQ(inf.channels[0].topic, "/odometry");
  EXPECT_EQ(inf.channels[0].schema_name, "hyfcq::msg::Odometry");
  EXPECT_EQ(inf.channels[0].schema_encoding, "omgidl");
  EXPECT_EQ(inf.channels[0].message_encoding, "cdr");
  EXPECT_EQ(inf.channels[0].message_count, 1001u);
  EXPECT_NEAR(inf.channels[0].rate_hz, 1000.0 / 3.0, 1e-6);
  EXPECT_EQ(inf.channels[2].schema_name, "");
  EXPECT_EQ(inf.chunk_compression.at("zstd"), inf.chunk_count);
  EXPECT_EQ(inf.file_size_bytes, test::read_bytes(path).size());
  const std::string text = format_info(inf);
  EXPECT_NE(text.find("/odometry"), std::string::npos);
  EXPECT_NE(text.find("hyfcq::msg::Odometry"), std::string::npos);
}

}  // namespace
}  // namespace hyfcq::mcap
