// The simulated mission as a multi-process deployment (hyfcq launch deploy/sim.yaml), in real
// time: one process per component, discovery over DDS in a private network namespace.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <regex>

#include "support/child_process.hpp"

namespace {

using hyfcq::testing::bin;
using hyfcq::testing::Child;

TEST(LaunchMission, Scene1CompletesAcrossProcesses) {
  ASSERT_TRUE(hyfcq::testing::enter_source_dir()) << "HYFCQ_SOURCE_DIR unset or missing";
  Child launch({bin("hyfcq"), "launch", "deploy/sim.yaml"});
  const int code = launch.wait_exit(240000);
  ASSERT_NE(code, -1) << "deployment did not finish in 240 s:\n" << launch.output;
  EXPECT_EQ(code, 0) << launch.output;
  EXPECT_NE(launch.output.find("success          yes"), std::string::npos) << launch.output;
  EXPECT_NE(launch.output.find("collisions       0"), std::string::npos) << launch.output;
  EXPECT_NE(launch.output.find("TAKEOFF -> HOVER"), std::string::npos) << launch.output;
  std::smatch m;
  const std::regex error_re("E_ap ([0-9.]+) m, E_mp ([0-9.]+) m over");
  ASSERT_TRUE(std::regex_search(launch.output, m, error_re)) << launch.output;
  EXPECT_LT(std::stod(m[1]), 0.25);  // looser than the lockstep bound: real time, 2 busy cores
  // No process failed (the launcher says "<name> failed: stopping the deployment"); component
  // warnings such as a rejected re-plan attempt are fine.
  EXPECT_FALSE(std::regex_search(launch.output, std::regex("\\[launch\\] \\w+ failed")))
      << launch.output;
}

}  // namespace
