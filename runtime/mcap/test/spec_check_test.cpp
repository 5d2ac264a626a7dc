/// Files written by McapWriter must pass the independent, spec-written checker of
/// spec_checker.hpp (and the checker must reject a corrupt file).
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "hyfcq/mcap/writer.hpp"
#include "spec_checker.hpp"
#include "test_util.hpp"

namespace hyfcq::mcap {
namespace {

using test::TempDir;

using namespace spec;

class SpecCheck : public ::testing::TestWithParam<Compression> {};

TEST_P(SpecCheck, WriterOutputPassesIndependentChecker) {
  TempDir dir;
  McapWriterOptions o;
  o.compression = GetParam();
  o.chunk_size_bytes = 5000;
  const test::Sample sample = test::write_sample(dir.file("a.mcap"), o, 2500);
  SpecReport rep;
  try {
    rep = spec_check(test::read_bytes(dir.file("a.mcap")));
  } catch (const std::exception& e) {
    FAIL() << "spec check failed: " << e.what();
  }
  std::map<uint16_t, uint64_t> expected;
  for (const Message& m : sample.messages) ++expected[m.channel_id];
  EXPECT_EQ(rep.messages_per_channel, expected);
  EXPECT_GT(rep.chunks, 10u);
  EXPECT_EQ(rep.chunk_indexes, rep.chunks);
  EXPECT_EQ(rep.message_indexes, rep.chunks * 3);  // 3 channels interleaved in every chunk
  EXPECT_EQ(rep.metadata, 2u);
  EXPECT_EQ(rep.library, "hyfcq");
  EXPECT_EQ(rep.compressions,
            std::set<std::string>{GetParam() == Compression::kZstd ? "zstd" : ""});
}

TEST_P(SpecCheck, EmptyAndSingleMessageFilesPass) {
  TempDir dir;
  McapWriterOptions o;
  o.compression = GetParam();
  { McapWriter w(dir.file("e.mcap"), o); }
  EXPECT_NO_THROW(spec_check(test::read_bytes(dir.file("e.mcap"))));
  {
    McapWriter w(dir.file("one.mcap"), o);
    const uint16_t ch = w.add_channel(w.add_schema("T", "struct T { long a; };"), "/t");
    const uint8_t d[4] = {1, 2, 3, 4};
    w.write(ch, 1, 5, 5, d, 4);
  }
  const SpecReport rep = spec_check(test::read_bytes(dir.file("one.mcap")));
  EXPECT_EQ(rep.messages_per_channel.at(1), 1u);
}

TEST(SpecCheckSelfTest, RejectsFlippedChunkByte) {
  // The checker itself must catch corruption, or the tests above prove nothing.
  TempDir dir;
  McapWriterOptions o;
  o.compression = Compression::kNone;
  test::write_sample(dir.file("a.mcap"), o, 200);
  std::vector<uint8_t> f = test::read_bytes(dir.file("a.mcap"));
  f[f.size() / 2] ^= 0x04;
  EXPECT_THROW(spec_check(f), std::runtime_error);
}

INSTANTIATE_TEST_SUITE_P(Compression, SpecCheck,
                         ::testing::Values(Compression::kNone, Compression::kZstd),
                         test::compression_name);

}  // namespace
}  // namespace hyfcq::mcap
