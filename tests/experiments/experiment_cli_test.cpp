// `hyfcq experiment circle --runs 2 --json` as a child process: the JSON parses and the errors
// are finite and within generous bounds (correctness of the pipeline, not the paper's goal);
// the plots are written.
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
  ASSERT_TRUE(hyfcq::testing::enter_source_dir()) << "HYFCQ_SOURCE_DIR unset or missing";
  const fs::path out = fs::temp_directory_path() / ("hyfcq_experiment_" + std::to_string(getpid()));
  testing::Child child({testing::bin("hyfcq"), "experiment", "circle", "--runs", "2", "--json",
                        "--out", out.string()});
  const int code = child.wait_exit(500'000);
  // Plots (tools/plot_experiment.py with Debian's matplotlib) and the per-run metrics.
  const bool have_matplotlib = std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0;
  if (have_matplotlib) {
    EXPECT_GT(fs::file_size(out / "circle" / "top_view.png"), 1000u);
    EXPECT_GT(fs::file_size(out / "circle" / "errors.png"), 1000u);
  }
  const YAML::Node run1 = YAML::LoadFile((out / "circle" / "seed1_metrics.json").string());
  fs::remove_all(out);
  ASSERT_EQ(code, 0) << child.output;
  // The lead-in is judged separately: the curve alone has at least as many samples as seconds
  // at 20 Hz, and the whole reference (with the lead-in's acceleration) is no better.
  EXPECT_GT(run1["lead_in_m"].as<double>(), 0.0);
  EXPECT_GE(run1["samples"].as<int>(), 20 * static_cast<int>(run1["duration_s"].as<double>()) - 2);
  EXPECT_GE(run1["E_mp_with_lead_in"].as<double>(), run1["E_mp"].as<double>());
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
  // Lockstep simulated time: deterministic per seed, independent of machine load. Measured
  // 0.028 / 0.035 m, 0.026 / 0.123 rad; the bounds keep Table II's goal (E_ap <= 0.046 m,
  // E_my below the paper's 0.239 rad) with a margin.
  EXPECT_LT(e_ap, 0.046) << json;
  EXPECT_LT(e_mp, 0.1) << json;
  EXPECT_LT(e_ay, 0.1) << json;
  EXPECT_LT(e_my, 0.239) << json;
  EXPECT_TRUE(m["success"].as<bool>()) << json;
  EXPECT_EQ(m["runs"].as<int>(), 2);
  EXPECT_EQ(m["collisions"].as<int>(), 0);
}

}  // namespace
}  // namespace hyfcq
