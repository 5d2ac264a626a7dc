#pragma once
/// @file Test helper: ending a `hyfcq record` child the way an operator does.
#include <signal.h>

#include <chrono>
#include <string>
#include <thread>

#include "support/child_process.hpp"

namespace hyfcq::testing {

/// What a recorder printed and returned.
struct RecorderExit {
  int code{-1};
  std::string output;
};

/// Lets the last samples in flight arrive (0.5 s), then stops the recorder with SIGINT (Ctrl-C:
/// it closes the file) and waits up to 60 s for it.
inline RecorderExit stop_recorder(Child& recorder) {
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  recorder.signal(SIGINT);
  RecorderExit out;
  out.code = recorder.wait_exit(60000);
  out.output = recorder.output;
  return out;
}

}  // namespace hyfcq::testing
