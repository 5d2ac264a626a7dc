// `hyfcq experiment circle --runs 2 --json` as a child process: the JSON parses and the errors
// are finite and within generous bounds (correctness of the pipeline, not the paper's goal).
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "support/child_process.hpp"

namespace hyfcq {
namespace {

namespace fs = std::filesystem;

/// The last line of `output` that looks like a JSON object.
std::string last_json_line(const std::string& output) {
  std::istringstream in(output);
  std::string line, found;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '{' && line.back() == '}') found = line;
  }
  return found;
}

TEST(ExperimentCli, CircleJsonHasFiniteErrorsWithinGenerousBounds) {
  const char* src = std::getenv("HYFCQ_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  ASSERT_EQ(chdir(src), 0);  // the experiment reads config/ relative to the repository root
  const fs::path out = fs::temp_directory_path() / ("hyfcq_experiment_" + std::to_string(getpid()));
  testing::Child child({testing::bin("hyfcq"), "experiment", "circle", "--runs", "2", "--json",
                        "--out", out.string()});
  const int code = child.wait_exit(500'000);
  fs::remove_all(out);
  ASSERT_EQ(code, 0) << child.output;
  const std::string json = last_json_line(child.output);
  ASSERT_FALSE(json.empty()) << child.output;
  const YAML::Node m = YAML::Load(json);
  ASSERT_TRUE(m.IsMap()) << json;
  for (const char* key : {"E_ap", "E_mp", "E_ay", "E_my", "success", "collisions"}) {
    ASSERT_TRUE(m[key]) << key << " missing in " << json;
  }
  const double e_ap = m["E_ap"].as<double>(), e_mp = m["E_mp"].as<double>();
  const double e_ay = m["E_ay"].as<double>(), e_my = m["E_my"].as<double>();
  for (double v : {e_ap, e_mp, e_ay, e_my}) {
    EXPECT_TRUE(std::isfinite(v)) << json;
    EXPECT_GE(v, 0.0) << json;
  }
  EXPECT_GT(e_ap, 0.0) << json;  // a noisy, lagging robot never tracks perfectly
  EXPECT_LE(e_ap, e_mp);
  EXPECT_LE(e_ay, e_my);
  EXPECT_LT(e_ap, 0.3) << json;
  EXPECT_LT(e_mp, 0.8) << json;
  EXPECT_LT(e_ay, 0.5) << json;
  EXPECT_LT(e_my, 1.5) << json;
  EXPECT_TRUE(m["success"].as<bool>()) << json;
  EXPECT_EQ(m["runs"].as<int>(), 2);
  EXPECT_EQ(m["collisions"].as<int>(), 0);
}

}  // namespace
}  // namespace hyfcq
