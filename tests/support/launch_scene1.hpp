#pragma once
/// @file Test helper: scene 1 as a real-time multi-process deployment (`hyfcq launch`).
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include "support/child_process.hpp"

namespace hyfcq::testing {

/// Runs `hyfcq launch <launch_args>` and checks that the mission completes: exit 0 within
/// 240 s, success, no collision, a take-off, E_ap < 0.25 m (looser than the lockstep bound:
/// real time, 2 busy cores) and no process failed (the launcher says "<name> failed: stopping
/// the deployment"; component warnings such as a rejected re-plan attempt are fine).
/// `output` receives what the deployment printed.
inline void launch_scene1(const std::vector<std::string>& launch_args, std::string* output) {
  std::vector<std::string> args{bin("hyfcq"), "launch"};
  args.insert(args.end(), launch_args.begin(), launch_args.end());
  Child launch(args);
  const int code = launch.wait_exit(240000);
  *output = launch.output;
  ASSERT_NE(code, -1) << "deployment did not finish in 240 s:\n" << launch.output;
  EXPECT_EQ(code, 0) << launch.output;
  EXPECT_NE(launch.output.find("success          yes"), std::string::npos) << launch.output;
  EXPECT_NE(launch.output.find("collisions       0"), std::string::npos) << launch.output;
  EXPECT_NE(launch.output.find("TAKEOFF -> HOVER"), std::string::npos) << launch.output;
  std::smatch m;
  const std::regex error_re("E_ap ([0-9.]+) m, E_mp ([0-9.]+) m over");
  ASSERT_TRUE(std::regex_search(launch.output, m, error_re)) << launch.output;
  EXPECT_LT(std::stod(m[1]), 0.25);
  EXPECT_FALSE(std::regex_search(launch.output, std::regex("\\[launch\\] \\w+ failed")))
      << launch.output;
}

}  // namespace hyfcq::testing
