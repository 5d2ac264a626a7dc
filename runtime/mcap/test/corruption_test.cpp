#include <gtest/gtest.h>

#include <random>

#include "hyfcq/mcap/reader.hpp"
#include "hyfcq/mcap/tools.hpp"
#include "test_util.hpp"

namespace hyfcq::mcap {
namespace {

using test::TempDir;

McapWriterOptions options(Compression c) { return test::chunked(c, 6 * 1024); }

/// Expects `fn` to throw an McapError whose message contains `needle`.
template <typename Fn>
void expect_mcap_error(Fn&& fn, const std::string& needle) {
  try {
    fn();
    ADD_FAILURE() << "expected McapError containing '" << needle << "'";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << needle;
  }
}

/// Writes a sample of `messages` messages to <dir>/a.mcap and returns its path.
std::string sample_file(const TempDir& dir, Compression compression, int messages) {
  const std::string path = dir.file("a.mcap");
  test::write_sample(path, options(compression), messages);
  return path;
}

/// sample_file() after `damage(bytes, intact)` has changed its bytes (`intact` reads the file as
/// written).
template <typename Damage>
std::string damaged_sample(const TempDir& dir, Compression compression, int messages,
                           Damage&& damage) {
  const std::string path = sample_file(dir, compression, messages);
  std::vector<uint8_t> bytes = test::read_bytes(path);
  damage(bytes, McapReader(path));
  test::write_bytes(path, bytes);
  return path;
}

class Truncation : public ::testing::TestWithParam<Compression> {};

/// Cut the file at every chunk start, in the middle of every chunk, right after every chunk
/// record and inside the summary: the reader returns exactly the messages of the complete
/// chunks, and recover() turns each cut into a valid indexed file with the same messages.
TEST_P(Truncation, AtEveryChunkBoundaryAndMiddle) {
  TempDir dir;
  const std::string full = dir.file("full.mcap");
  const test::Sample sample = test::write_sample(full, options(GetParam()), 1200);
  const std::vector<uint8_t> bytes = test::read_bytes(full);
  const McapReader whole(full);
  const std::vector<ChunkInfo> chunks = whole.chunks();
  ASSERT_GE(chunks.size(), 5u);

  struct Cut {
    uint64_t size;
    uint64_t expected_messages;
    bool mid_chunk;
  };
  std::vector<Cut> cuts;
  uint64_t before = 0;
  for (const ChunkInfo& c : chunks) {
    cuts.push_back({c.offset, before, false});                 // at the boundary
    cuts.push_back({c.offset + c.length / 2, before, true});   // in the middle
    cuts.push_back({c.offset + c.length, before + c.message_count, false});  // just after
    before += c.message_count;
  }
  cuts.push_back({bytes.size() - 50, before, false});  // inside the summary/footer
  cuts.push_back({bytes.size() - 1, before, false});   // last magic byte missing

  for (const Cut& cut : cuts) {
    SCOPED_TRACE("cut at " + std::to_string(cut.size) + " of " + std::to_string(bytes.size()));
    const std::string cut_path = dir.file("cut.mcap");
    test::write_bytes(cut_path, bytes, cut.size);

    const McapReader r(cut_path);
    EXPECT_TRUE(r.truncated());
    EXPECT_FALSE(r.has_summary());
    const std::vector<Message> got = r.read_messages();
    ASSERT_EQ(got.size(), cut.expected_messages);
    for (size_t i = 0; i < got.size(); ++i) ASSERT_EQ(got[i], sample.messages[i]) << i;

    McapReaderOptions strict;
    strict.allow_truncated = false;
    if (cut.mid_chunk) {
      // Cut inside chunk k: the strict error names that chunk's offset.
      uint64_t chunk_offset = 0;
      for (const ChunkInfo& c : chunks) {
        if (c.offset < cut.size) chunk_offset = c.offset;
      }
      expect_mcap_error([&] { McapReader r(cut_path, strict); },
                        "truncated Chunk at offset " + std::to_string(chunk_offset));
    } else {
      EXPECT_THROW(McapReader(cut_path, strict), McapError);
    }

    const std::string fixed = dir.file("fixed.mcap");
    const RecoverResult res = recover(cut_path, fixed);
    EXPECT_TRUE(res.input_truncated);
    EXPECT_EQ(res.messages, cut.expected_messages);
    EXPECT_EQ(res.input_usable_bytes + res.input_dropped_bytes, cut.size);
    const McapReader rr(fixed, strict);
    EXPECT_TRUE(rr.has_summary());
    EXPECT_FALSE(rr.truncated());
    const std::vector<Message> rec = rr.read_messages();
    ASSERT_EQ(rec.size(), cut.expected_messages);
    for (size_t i = 0; i < rec.size(); ++i) ASSERT_EQ(rec[i], sample.messages[i]) << i;
    // Schemas/channels survive with their ids when the first chunk (which holds them) survived.
    if (cut.size > chunks[0].offset + chunks[0].length) {
      for (const Channel& c : sample.channels) EXPECT_EQ(rr.channels().at(c.id), c);
      for (const Schema& s : sample.schemas) EXPECT_EQ(rr.schemas().at(s.id), s);
    }
  }
}

TEST_P(Truncation, RecoverOfCompleteFileKeepsEverything) {
  TempDir dir;
  const test::Sample sample = test::write_sample(dir.file("a.mcap"), options(GetParam()), 900);
  const RecoverResult res = recover(dir.file("a.mcap"), dir.file("b.mcap"));
  EXPECT_FALSE(res.input_truncated);
  EXPECT_EQ(res.input_dropped_bytes, 0u);
  EXPECT_EQ(res.messages, 900u);
  EXPECT_EQ(res.metadata, 2u);
  const McapReader r(dir.file("b.mcap"));
  EXPECT_EQ(r.read_messages(), sample.messages);
  EXPECT_EQ(r.metadata(), sample.metadata);
}

INSTANTIATE_TEST_SUITE_P(Compression, Truncation,
                         ::testing::Values(Compression::kNone, Compression::kZstd),
                         test::compression_name);

class FlippedByte : public ::testing::TestWithParam<Compression> {};

TEST_P(FlippedByte, InChunkIsCrcErrorNamingItsOffset) {
  TempDir dir;
  const std::string path = sample_file(dir, GetParam(), 600);
  const McapReader whole(path);
  std::vector<uint8_t> bytes = test::read_bytes(path);
  for (size_t k : {size_t{0}, whole.chunks().size() / 2, whole.chunks().size() - 1}) {
    const ChunkInfo& c = whole.chunks()[k];
    std::vector<uint8_t> bad = bytes;
    bad[c.offset + c.length - 10] ^= 0x20;  // inside the records payload
    const std::string bad_path = dir.file("bad.mcap");
    test::write_bytes(bad_path, bad);
    // Compressed chunks may already fail to decompress; either way the chunk is named.
    const std::string needle = GetParam() == Compression::kNone
                                   ? "CRC mismatch in Chunk at offset " + std::to_string(c.offset)
                                   : "Chunk at offset " + std::to_string(c.offset);
    expect_mcap_error([&] { McapReader r(bad_path); }, needle);
    // recover() refuses to launder corrupt data.
    expect_mcap_error([&] { recover(bad_path, dir.file("out.mcap")); }, needle);
  }
}

TEST_P(FlippedByte, InChunkOfTruncatedFileIsStillAnError) {
  TempDir dir;
  const std::string path = sample_file(dir, GetParam(), 600);
  const McapReader whole(path);
  std::vector<uint8_t> bytes = test::read_bytes(path);
  const ChunkInfo& c = whole.chunks()[1];
  bytes[c.offset + c.length - 10] ^= 0x01;
  test::write_bytes(dir.file("bad.mcap"), bytes, whole.chunks()[3].offset + 5);
  expect_mcap_error([&] { McapReader r(dir.file("bad.mcap")); },
                    "Chunk at offset " + std::to_string(c.offset));
}

INSTANTIATE_TEST_SUITE_P(Compression, FlippedByte,
                         ::testing::Values(Compression::kNone, Compression::kZstd),
                         test::compression_name);

TEST(Corruption, FlippedByteInSummaryIsSummaryCrcError) {
  TempDir dir;
  const std::string path = damaged_sample(
      dir, Compression::kZstd, 300, [](std::vector<uint8_t>& bytes, const McapReader&) {
        bytes[bytes.size() - 8 - 29 - 20] ^= 0x01;  // in the SummaryOffset records
      });
  expect_mcap_error([&] { McapReader r(path); }, "CRC mismatch in summary section at offset ");
}

TEST(Corruption, FlippedByteInHeaderIsDataSectionCrcError) {
  TempDir dir;
  // Header: magic(8) + opcode(1) + len(8) + profile len(4) "" + library len(4) "hyfcq".
  constexpr size_t kLibraryNameAt = 8 + 9 + 4 + 4;
  const auto capitalize_library_name = [](std::vector<uint8_t>& bytes, const McapReader&) {
    ASSERT_EQ(bytes[kLibraryNameAt], 'h');
    bytes[kLibraryNameAt] = 'H';
  };
  const std::string path = damaged_sample(dir, Compression::kZstd, 300, capitalize_library_name);
  ASSERT_FALSE(HasFatalFailure());
  expect_mcap_error([&] { McapReader r(path); }, "CRC mismatch in data section: DataEnd at offset");
}

TEST(Corruption, ChunkLengthOverrunInCompleteFile) {
  TempDir dir;
  uint64_t offset = 0;
  const std::string path = damaged_sample(
      dir, Compression::kNone, 300, [&](std::vector<uint8_t>& bytes, const McapReader& intact) {
        offset = intact.chunks()[0].offset;
        bytes[offset + 6] = 0x7f;  // length becomes huge
      });
  expect_mcap_error([&] { McapReader r(path); },
                    "Chunk at offset " + std::to_string(offset) + " overruns the data section");
}

TEST(Corruption, NotAnMcapFile) {
  TempDir dir;
  const std::string text = dir.file("notes.txt");
  const std::string hello = "hello, this is not a recording\n";
  test::write_bytes(text, std::vector<uint8_t>(hello.begin(), hello.end()));
  expect_mcap_error([&] { McapReader r(text); }, "not an MCAP file: bad magic at offset 0");
  test::write_bytes(dir.file("empty"), {});
  expect_mcap_error([&] { McapReader r(dir.file("empty")); }, "not an MCAP file: bad magic");
  expect_mcap_error([&] { recover(text, dir.file("out.mcap")); }, "not an MCAP file");
  EXPECT_THROW(McapReader(dir.file("missing.mcap")), std::system_error);
}

TEST(Corruption, ZeroFilledTailIsTruncation) {
  TempDir dir;
  const std::string path = sample_file(dir, Compression::kZstd, 600);
  const McapReader whole(path);
  std::vector<uint8_t> bytes = test::read_bytes(path);
  // Keep chunks 0..2 and their indexes, then 4 KiB of zeros (delayed allocation after a crash).
  bytes.resize(whole.chunks()[3].offset);
  bytes.resize(bytes.size() + 4096, 0);
  test::write_bytes(path, bytes);
  const McapReader r(path);
  EXPECT_TRUE(r.truncated());
  EXPECT_EQ(r.truncation_offset(), whole.chunks()[3].offset);
  uint64_t expected = 0;
  for (int k = 0; k <= 2; ++k) expected += whole.chunks()[k].message_count;
  EXPECT_EQ(r.statistics().message_count, expected);
  EXPECT_EQ(recover(path, dir.file("b.mcap")).messages, expected);
}

TEST(Corruption, RandomDamageGivesDataOrMcapErrorNeverCrash) {
  TempDir dir;
  const std::string path = dir.file("a.mcap");
  for (Compression comp : {Compression::kNone, Compression::kZstd}) {
    McapWriterOptions o = options(comp);
    o.chunk_size_bytes = 1024;
    test::write_sample(path, o, 150);
    const std::vector<uint8_t> bytes = test::read_bytes(path);
    std::mt19937 rng(123);
    std::uniform_int_distribution<size_t> where(0, bytes.size() - 1);
    const std::string bad = dir.file("bad.mcap");
    for (int i = 0; i < 300; ++i) {
      std::vector<uint8_t> damaged = bytes;
      const int flips = 1 + i % 3;
      for (int f = 0; f < flips; ++f) damaged[where(rng)] ^= static_cast<uint8_t>(1 + rng() % 255);
      test::write_bytes(bad, damaged, i % 2 == 0 ? damaged.size() : where(rng));
      try {
        const McapReader r(bad);
        r.read_messages();
      } catch (const McapError&) {
        // expected for most damage
      }
    }
  }
}

TEST(Corruption, MagicOnlyFileIsTruncatedHeader) {
  TempDir dir;
  test::write_bytes(dir.file("m"), std::vector<uint8_t>(kMagic.begin(), kMagic.end()));
  const McapReader r(dir.file("m"));
  EXPECT_TRUE(r.truncated());
  EXPECT_EQ(r.truncation_offset(), 8u);
  McapReaderOptions strict;
  strict.allow_truncated = false;
  expect_mcap_error([&] { McapReader r(dir.file("m"), strict); }, "truncated Header at offset 8");
}

/// A power loss can leave zeros or garbage over the end of the last chunks (the file was
/// extended, its data never written): salvage keeps every complete chunk before the damage;
/// the strict default still reports it; recover() says how much it dropped.
TEST_P(FlippedByte, DamagedTailIsSalvagedOnlyWhenAsked) {
  TempDir dir;
  const std::string path = dir.file("a.mcap");
  test::write_sample(path, options(GetParam()), 600);
  const McapReader whole(path);
  ASSERT_GE(whole.chunks().size(), 4u);
  const size_t k = whole.chunks().size() / 2;
  const ChunkInfo& c = whole.chunks()[k];
  uint64_t expected = 0;
  for (size_t i = 0; i < k; ++i) expected += whole.chunks()[i].message_count;
  for (const bool garbage : {false, true}) {
    std::vector<uint8_t> bytes = test::read_bytes(path);
    std::mt19937 rng(7);
    for (size_t i = c.offset + c.length / 2; i < bytes.size(); ++i) bytes[i] = garbage ? static_cast<uint8_t>(rng()) : 0;
    const std::string bad = dir.file(garbage ? "garbage.mcap" : "zeros.mcap");
    test::write_bytes(bad, bytes);
    expect_mcap_error([&] { McapReader r(bad); }, "Chunk at offset " + std::to_string(c.offset));
    McapReaderOptions salvage;
    salvage.salvage_damaged_tail = true;
    const McapReader r(bad, salvage);
    EXPECT_TRUE(r.truncated());
    EXPECT_TRUE(r.damaged_tail());
    EXPECT_EQ(r.truncation_offset(), c.offset);
    EXPECT_NE(r.truncation_reason().find("Chunk at offset " + std::to_string(c.offset)), std::string::npos)
        << r.truncation_reason();
    EXPECT_EQ(r.statistics().message_count, expected);
    const RecoverResult res = recover(bad, dir.file("out.mcap"));
    EXPECT_TRUE(res.input_damaged);
    EXPECT_EQ(res.messages, expected);
    EXPECT_EQ(res.input_dropped_bytes, bytes.size() - c.offset);
    EXPECT_EQ(McapReader(dir.file("out.mcap")).statistics().message_count, expected);
  }
}

TEST(Corruption, ExclusiveWriterRefusesAnExistingFile) {
  TempDir dir;
  test::write_sample(dir.file("a.mcap"), options(Compression::kZstd), 10);
  const auto before = test::read_bytes(dir.file("a.mcap"));
  McapWriterOptions o;
  o.exclusive = true;
  EXPECT_THROW(McapWriter(dir.file("a.mcap"), o), std::system_error);
  EXPECT_EQ(test::read_bytes(dir.file("a.mcap")), before);
  McapWriter fresh(dir.file("b.mcap"), o);
  fresh.close();
}

TEST(Corruption, RecoverRefusesToOverwriteItsInput) {
  TempDir dir;
  test::write_sample(dir.file("a.mcap"), options(Compression::kZstd), 10);
  EXPECT_THROW(recover(dir.file("a.mcap"), dir.file("a.mcap")), std::invalid_argument);
}

}  // namespace
}  // namespace hyfcq::mcap
