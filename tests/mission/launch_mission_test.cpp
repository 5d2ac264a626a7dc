// The simulated mission as a multi-process deployment (hyfcq launch deploy/sim.yaml), in real
// time: one process per component, discovery over DDS in a private network namespace.
#include <gtest/gtest.h>

#include <string>

#include "support/launch_scene1.hpp"

namespace {

TEST(LaunchMission, Scene1CompletesAcrossProcesses) {
  ASSERT_TRUE(hyfcq::testing::enter_source_dir()) << "HYFCQ_SOURCE_DIR unset or missing";
  std::string output;
  hyfcq::testing::launch_scene1({"deploy/sim.yaml"}, &output);
}

}  // namespace
