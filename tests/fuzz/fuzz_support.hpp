#pragma once
/// @file Shared helpers of the fuzz targets: a private scratch directory, file writing and the
/// one way a target reports a bug (print, then abort so libFuzzer and the replay driver both
/// record a crash).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace hyfcq::fuzz {

/// Reports a violated expectation (a bug in the code under test) and aborts.
[[noreturn]] inline void bug(std::string_view what) {
  std::fprintf(stderr, "FUZZ BUG: %.*s\n", static_cast<int>(what.size()), what.data());
  std::fflush(stderr);
  std::abort();
}

/// Aborts with `what` unless `condition` holds.
inline void expect(bool condition, std::string_view what) {
  if (!condition) bug(what);
}

/// A scratch directory private to this process, removed at exit. Loaders that take a path read
/// the fuzz input from files in it.
class ScratchDir {
 public:
  ScratchDir() {
    std::string templ =
        (std::filesystem::temp_directory_path() / "hyfcq_fuzz_XXXXXX").string();
    if (mkdtemp(templ.data()) == nullptr) bug("cannot create a scratch directory");
    path_ = templ;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// The scratch directory of the process (created on first use).
inline const std::filesystem::path& scratch_dir() {
  static ScratchDir dir;
  return dir.path();
}

/// Writes `size` bytes to `path` (replacing it).
inline void write_file(const std::filesystem::path& path, const std::uint8_t* data,
                       std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) bug("cannot write " + path.string());
}

/// Reads a whole file.
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) bug("cannot read " + path.string());
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace hyfcq::fuzz
