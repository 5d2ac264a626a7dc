// Fuzz target: arbitrary bytes as an MCAP file, through everything that reads recordings:
// McapReader (scan + messages, with and without CRC checks), info() and recover().
//
// Expected outcome for bad input: McapError. When the reader accepts the file (as `hyfcq bag
// recover` reads it: truncation allowed, CRCs checked), recover() must succeed and write a
// complete file that reads back without truncation and holds the same number of messages.
// Anything else (another exception type, a crash, a sanitizer report, a hang, an allocation
// beyond the fuzzer's limit) is a bug.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <system_error>

#include "fuzz_support.hpp"
#include "hyfcq/mcap/reader.hpp"
#include "hyfcq/mcap/tools.hpp"

namespace {
namespace fs = std::filesystem;
using namespace hyfcq::mcap;

/// Reads everything the reader offers; returns the number of messages.
uint64_t read_all(const McapReader& reader) {
  uint64_t visited = 0;
  reader.for_each_message([&](const MessageView& v) {
    hyfcq::fuzz::expect(v.channel.id == v.message.channel_id, "message on the wrong channel");
    ++visited;
  });
  hyfcq::fuzz::expect(reader.read_messages().size() == visited,
                      "read_messages and for_each_message disagree");
  return visited;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path in = hyfcq::fuzz::scratch_dir() / "input.mcap";
  const fs::path out = hyfcq::fuzz::scratch_dir() / "recovered.mcap";
  hyfcq::fuzz::write_file(in, data, size);

  // Without CRC checks the fuzzer gets past chunks it mutated (deeper record parsing).
  try {
    McapReaderOptions unchecked;
    unchecked.verify_crcs = false;
    read_all(McapReader(in.string(), unchecked));
  } catch (const McapError&) {
  }

  uint64_t messages = 0;
  try {
    const McapReader reader(in.string());
    messages = read_all(reader);
    hyfcq::fuzz::expect(reader.statistics().message_count == messages,
                        "scanned statistics disagree with the messages read");
    format_info(info(in.string()));
  } catch (const McapError&) {
    return 0;
  }

  std::error_code ec;
  fs::remove(out, ec);
  RecoverResult result;
  try {
    result = recover(in.string(), out.string());
  } catch (const McapError& e) {
    hyfcq::fuzz::bug(std::string("recover failed on a file the reader accepts: ") + e.what());
  }
  hyfcq::fuzz::expect(result.messages == messages, "recover lost or invented messages");
  McapReaderOptions strict;
  strict.allow_truncated = false;
  try {
    const McapReader recovered(out.string(), strict);
    hyfcq::fuzz::expect(read_all(recovered) == messages, "recovered file has other messages");
  } catch (const McapError& e) {
    hyfcq::fuzz::bug(std::string("recovered file is not valid MCAP: ") + e.what());
  }
  return 0;
}
