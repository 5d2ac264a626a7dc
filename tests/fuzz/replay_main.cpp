// Standalone driver of the fuzz targets for builds without libFuzzer: feeds every file named on
// the command line (directories: every regular file in them, in name order) to
// LLVMFuzzerTestOneInput once. A bug aborts the process, so CTest reports the failing input from
// the "replay:" line printed before each file. Like libFuzzer's -rss_limit_mb, the heap is
// limited (2 GiB, RLIMIT_DATA; not under ASan, which reserves its own shadow memory), so an
// input that makes the code under test allocate gigabytes fails with std::bad_alloc.
#include <sys/resource.h>

#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

namespace {
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kUnderAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kUnderAsan = true;
#else
constexpr bool kUnderAsan = false;
#endif
#else
constexpr bool kUnderAsan = false;
#endif
/// Heap limit of a replay (libFuzzer's default -rss_limit_mb is 2048 too).
constexpr rlim_t kHeapLimitBytes = rlim_t{2} << 30;
}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (!kUnderAsan) {
    const rlimit limit{kHeapLimitBytes, kHeapLimitBytes};
    setrlimit(RLIMIT_DATA, &limit);
  }
  if (LLVMFuzzerInitialize != nullptr) LLVMFuzzerInitialize(&argc, &argv);
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const fs::path arg(argv[i]);
    if (fs::is_directory(arg)) {
      std::vector<fs::path> files;
      for (const auto& entry : fs::directory_iterator(arg)) {
        if (entry.is_regular_file()) files.push_back(entry.path());
      }
      std::sort(files.begin(), files.end());
      inputs.insert(inputs.end(), files.begin(), files.end());
    } else if (fs::is_regular_file(arg)) {
      inputs.push_back(arg);
    } else {
      std::fprintf(stderr, "replay: '%s' is neither a file nor a directory\n", argv[i]);
      return 2;
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR_OR_FILE...  (no input found)\n", argv[0]);
    return 2;
  }
  for (const auto& path : inputs) {
    std::fprintf(stderr, "replay: %s\n", path.c_str());
    const std::string bytes = hyfcq::fuzz::read_file(path);
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("replayed %zu input(s) without a bug\n", inputs.size());
  return 0;
}
