// Fuzz target: arbitrary text as a system file (load_system_file) or a deployment file
// (load_deployment_file); byte 0 picks which (even: system, odd: deployment), the rest is the
// file. The file is written into a scratch copy of the repository layout (config/systems/ and
// deploy/ next to links to the real config/ and deploy/ files), so relative paths such as
// `params: ../mapper.yaml` resolve as they do in the repository.
//
// Expected outcome for bad input (both loaders document it): std::runtime_error whose message
// names the file. Anything else (another exception type, a message without the file name, a
// crash, a sanitizer report, a hang) is a bug.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>

#include "fuzz_support.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/runtime/launcher.hpp"

namespace {
namespace fs = std::filesystem;

/// Scratch directories of the two kinds of input, inside a copy of the repository layout.
struct Layout {
  fs::path system_file;
  fs::path deployment_file;
  fs::path bin_dir;
};

/// Creates `root/dir` as a real directory holding symbolic links to every entry of
/// `source/dir` except those in `real_subdirs` (created as real directories).
void mirror(const fs::path& source, const fs::path& root, const std::string& dir,
            const std::set<std::string>& real_subdirs) {
  fs::create_directories(root / dir);
  if (!fs::is_directory(source / dir)) return;
  for (const auto& entry : fs::directory_iterator(source / dir)) {
    const std::string name = entry.path().filename().string();
    if (real_subdirs.count(name) != 0) continue;
    fs::create_symlink(entry.path(), root / dir / name);
  }
}

const Layout& layout() {
  static const Layout l = [] {
    const fs::path source = HYFCQ_FUZZ_SOURCE_DIR;
    const fs::path root = hyfcq::fuzz::scratch_dir();
    mirror(source, root, "config", {"systems"});
    mirror(source, root, "config/systems", {});
    mirror(source, root, "deploy", {});
    Layout out;
    out.system_file = root / "config/systems/fuzz_input.yaml";
    out.deployment_file = root / "deploy/fuzz_input.yaml";
    out.bin_dir = root / "bin";
    return out;
  }();
  return l;
}

void expect_names_file(const std::exception& e, const fs::path& file) {
  const std::string what = e.what();
  hyfcq::fuzz::expect(what.find(file.string()) != std::string::npos,
                      "error does not name the file " + file.string() + ": " + what);
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  layout();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const Layout& l = layout();
  const bool deployment = (data[0] & 1) != 0;
  const fs::path& file = deployment ? l.deployment_file : l.system_file;
  hyfcq::fuzz::write_file(file, data + 1, size - 1);
  try {
    if (deployment) {
      const auto config = hyfcq::runtime::load_deployment_file(file.string(), l.bin_dir.string());
      hyfcq::fuzz::expect(!config.processes.empty(), "deployment without processes accepted");
    } else {
      const auto config = hyfcq::runtime::load_system_file(file.string());
      hyfcq::fuzz::expect(!config.components.empty(), "system without components accepted");
    }
  } catch (const std::runtime_error& e) {
    expect_names_file(e, file);
  }
  return 0;
}
