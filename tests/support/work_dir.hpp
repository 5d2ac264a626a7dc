#pragma once
/// @file Test helper: one fresh scratch directory per test process.
#include <errno.h>  // program_invocation_short_name (glibc)

#include <filesystem>
#include <string>

#include "support/child_process.hpp"

namespace hyfcq::testing {

/// A fresh directory <temp>/hyfcq_<test executable>_XXXXXX for this test process, made on the
/// first call; later calls return the same one. It is left behind for inspection.
inline const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir =
      make_unique_temp_dir(std::string("hyfcq_") + program_invocation_short_name);
  return dir;
}

}  // namespace hyfcq::testing
