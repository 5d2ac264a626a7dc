// `hyfcq experiment` as a child process, short versions: circle (2 runs): the JSON parses, the
// whole-run and curve-only errors are finite, whole >= curve for E_mp, within generous bounds
// (correctness of the pipeline, not the paper's goal), the plots are written; the held-out
// suite (first cases, 1 run each) completes every case; the Table III ablation (1 run per row)
// gives every row.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>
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

/// vehicle_sim profile of these runs: ideal (vehicle_sim's built-in values, no random draws), so
/// the bounds below are those measured without a profile.
constexpr const char* kProfile = "ideal";

fs::path out_dir(const std::string& what) {
  return fs::temp_directory_path() / ("hyfcq_experiment_" + what + "_" + std::to_string(getpid()));
}

/// Runs `hyfcq experiment ARGS --json --out DIR --profile kProfile`; returns the exit code and
/// sets `json` to the parsed last JSON line (Null if none).
int run_experiment(std::vector<std::string> args, const fs::path& out, YAML::Node& json, std::string& output) {
  std::vector<std::string> argv = {testing::bin("hyfcq"), "experiment"};
  argv.insert(argv.end(), args.begin(), args.end());
  for (const char* a : {"--json", "--profile", kProfile}) argv.push_back(a);
  argv.push_back("--out");
  argv.push_back(out.string());
  testing::Child child(argv);
  const int code = child.wait_exit(800'000);
  output = child.output;
  const std::string line = last_json_line(child.output);
  json = line.empty() ? YAML::Node() : YAML::Load(line);
  return code;
}

double finite_or_nan(const YAML::Node& n) { return n && !n.IsNull() ? n.as<double>() : std::nan(""); }

TEST(ExperimentCli, CircleGivesWholeRunAndCurveErrorsWithTheirSpread) {
  ASSERT_TRUE(hyfcq::testing::enter_source_dir()) << "HYFCQ_SOURCE_DIR unset or missing";
  const fs::path out = out_dir("circle");
  YAML::Node m;
  std::string output;
  const int code = run_experiment({"circle", "--runs", "2"}, out, m, output);
  // Plots (tools/plot_experiment.py with Debian's matplotlib) and the per-run metrics.
  const bool have_matplotlib = std::system("/usr/bin/python3 -c 'import matplotlib, numpy' 2>/dev/null") == 0;
  if (have_matplotlib) {
    EXPECT_GT(fs::file_size(out / "circle" / "top_view.png"), 1000u);
    EXPECT_GT(fs::file_size(out / "circle" / "errors.png"), 1000u);
  }
  const YAML::Node run1 = YAML::LoadFile((out / "circle" / "seed1_metrics.json").string());
  fs::remove_all(out);
  ASSERT_EQ(code, 0) << output;
  // The curve alone has at least as many samples as seconds at 20 Hz; the whole run (lead-in
  // from rest, lead-out to the stop) has more, and is no better.
  EXPECT_GT(run1["lead_in_m"].as<double>(), 0.0);
  EXPECT_GE(run1["samples_curve"].as<int>(), 20 * static_cast<int>(run1["duration_s"].as<double>()) - 2);
  EXPECT_GT(run1["samples"].as<int>(), run1["samples_curve"].as<int>());
  EXPECT_GE(run1["E_mp"].as<double>(), run1["E_mp_curve"].as<double>());
  ASSERT_TRUE(m.IsMap()) << output;
  for (const char* key : {"E_ap", "E_mp", "E_ay", "E_my", "E_ap_curve", "E_mp_curve", "E_ay_curve", "E_my_curve"}) {
    const std::string k = key;
    for (const std::string& full : {k, k + "_p90", k + "_worst"}) {
      ASSERT_TRUE(m[full]) << full << " missing in " << output;
      const double v = finite_or_nan(m[full]);
      EXPECT_TRUE(std::isfinite(v)) << full;
      EXPECT_GE(v, 0.0) << full;
    }
    // mean <= p90 <= worst over runs.
    EXPECT_LE(m[k].as<double>(), m[k + "_p90"].as<double>() + 1e-9) << k;
    EXPECT_LE(m[k + "_p90"].as<double>(), m[k + "_worst"].as<double>() + 1e-9) << k;
  }
  for (const char* key : {"success", "collisions", "runs", "profile", "per_run"}) {
    ASSERT_TRUE(m[key]) << key << " missing";
  }
  ASSERT_EQ(m["per_run"].size(), 2u);
  EXPECT_EQ(m["profile"].as<std::string>(), kProfile);
  for (const auto& r : m["per_run"]) {
    EXPECT_GE(r["E_mp"].as<double>(), r["E_mp_curve"].as<double>()) << "seed " << r["seed"].as<int>();
    // vehicle_sim's profile report, copied in: the values this run used.
    ASSERT_TRUE(r["profile_drawn"].IsMap()) << "seed " << r["seed"].as<int>();
    EXPECT_GT(r["profile_drawn"]["mass_kg"].as<double>(), 0.0);
  }
  EXPECT_GE(m["E_mp"].as<double>(), m["E_mp_curve"].as<double>());
  const double e_ap = m["E_ap_curve"].as<double>(), e_mp = m["E_mp_curve"].as<double>();
  const double e_ay = m["E_ay_curve"].as<double>(), e_my = m["E_my_curve"].as<double>();
  EXPECT_GT(e_ap, 0.0);  // a noisy, lagging robot never tracks perfectly
  EXPECT_LE(e_ap, e_mp);
  EXPECT_LE(e_ay, e_my);
  // Lockstep simulated time: deterministic per seed, independent of machine load. Measured
  // (curve only, vehicle_sim's own params) 0.028 / 0.035 m, 0.026 / 0.123 rad; the bounds keep
  // Table II's goal (E_ap <= 0.046 m, E_my below the paper's 0.239 rad) with a margin. The whole
  // run (start from rest, stop) only has a sanity bound.
  EXPECT_LT(e_ap, 0.046);
  EXPECT_LT(e_mp, 0.1);
  EXPECT_LT(e_ay, 0.1);
  EXPECT_LT(e_my, 0.239);
  EXPECT_LT(m["E_mp"].as<double>(), 0.5);
  EXPECT_TRUE(m["success"].as<bool>());
  EXPECT_EQ(m["runs"].as<int>(), 2);
  EXPECT_EQ(m["collisions"].as<int>(), 0);
}

TEST(ExperimentCli, HeldOutSuiteCompletesEveryCase) {
  ASSERT_TRUE(hyfcq::testing::enter_source_dir()) << "HYFCQ_SOURCE_DIR unset or missing";
  const fs::path out = out_dir("suite");
  YAML::Node m;
  std::string output;
  // The first 5 cases: a circle, a lemniscate, a random curve, a rear goal, a goal series.
  const int code = run_experiment({"suite", "--runs", "1", "--cases", "5", "--no-plots"}, out, m, output);
  const bool random_csv = fs::exists(out / "suite" / "random_1" / "seed1.csv");
  fs::remove_all(out);
  ASSERT_TRUE(m.IsMap()) << output;
  ASSERT_EQ(m["cases"].size(), 5u) << output;
  std::set<std::string> kinds;
  for (const auto& c : m["cases"]) {
    const std::string name = c["name"].as<std::string>();
    kinds.insert(c["kind"].as<std::string>());
    EXPECT_TRUE(c["success"].as<bool>()) << name << " in " << output;
    EXPECT_TRUE(std::isfinite(finite_or_nan(c["E_ap"]))) << name;
    EXPECT_EQ(c["runs"].as<int>(), 1) << name;
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"tracking", "mission"}));
  EXPECT_TRUE(random_csv);
  EXPECT_TRUE(m["circle"]["success"].as<bool>());
  EXPECT_GT(finite_or_nan(m["suite_mean_E_ap"]), 0.0);
  EXPECT_NEAR(finite_or_nan(m["ratio_suite_to_circle_E_ap"]),
              finite_or_nan(m["suite_mean_E_ap"]) / finite_or_nan(m["circle"]["E_ap"]), 1e-3);
  EXPECT_EQ(code, 0) << output;
}

TEST(ExperimentCli, ExploreRunsEverySceneFromAnEmptyMapAndThePrebuiltOne) {
  ASSERT_TRUE(hyfcq::testing::enter_source_dir()) << "HYFCQ_SOURCE_DIR unset or missing";
  const fs::path out = out_dir("explore");
  YAML::Node m;
  std::string output;
  run_experiment({"explore", "--runs", "1", "--no-plots"}, out, m, output);
  const bool explore_csv = fs::exists(out / "explore" / "scene1" / "explore" / "seed1.csv");
  const bool prebuilt_csv = fs::exists(out / "explore" / "scene1" / "prebuilt" / "seed1.csv");
  const bool box_from_start =
      fs::exists(out / "explore" / "appearing_box" / "prebuilt" / "scenario_boxes_from_start.yaml");
  fs::remove_all(out);
  ASSERT_TRUE(m.IsMap()) << output;
  EXPECT_DOUBLE_EQ(m["occupancy_threshold"].as<double>(), 0.7);
  EXPECT_DOUBLE_EQ(m["map_rate_hz"].as<double>(), 30.0);
  EXPECT_DOUBLE_EQ(m["extend_obstacles_upward_m"].as<double>(), 0.5);
  ASSERT_EQ(m["scenes"].size(), 4u) << output;
  const std::vector<std::string> names = {"scene1", "scene2", "random_field", "appearing_box"};
  for (size_t i = 0; i < names.size(); ++i) {
    const YAML::Node scene = m["scenes"][i];
    EXPECT_EQ(scene["scene"].as<std::string>(), names[i]);
    EXPECT_EQ(scene["explore"]["runs"].as<int>(), 1);
    EXPECT_EQ(scene["prebuilt"]["runs"].as<int>(), 1);
    EXPECT_TRUE(scene["prebuilt"]["success"].as<bool>()) << names[i] << " in " << output;
  }
  // Scene 1 from an empty map (profile ideal, seed 1): the robot sees the block and the wall in
  // time and reaches the goal.
  const YAML::Node scene1 = m["scenes"][0];
  EXPECT_TRUE(scene1["explore"]["success"].as<bool>()) << output;
  EXPECT_EQ(scene1["explore"]["collisions"].as<int>(), 0) << output;
  const double ratio = finite_or_nan(scene1["time_ratio_mean"]);
  EXPECT_GT(ratio, 0.5) << output;
  EXPECT_LT(ratio, 3.0) << output;
  const double path = finite_or_nan(scene1["path_ratio_mean"]);
  EXPECT_GT(path, 0.5) << output;
  EXPECT_LT(path, 3.0) << output;
  // The box that appears: the planner re-plans on the map that shows it, within 100 ms of the
  // depth frame (lockstep time), and the robot gets around it.
  const YAML::Node box = m["scenes"][3];
  EXPECT_TRUE(box["explore"]["success"].as<bool>()) << output;
  EXPECT_GE(finite_or_nan(box["map_replans_mean"]), 1.0) << output;
  EXPECT_LE(finite_or_nan(box["map_replan_latency_max_ms"]), 100.0) << output;
  EXPECT_TRUE(explore_csv);
  EXPECT_TRUE(prebuilt_csv);
  EXPECT_TRUE(box_from_start);
}

TEST(ExperimentCli, AblationGivesEveryRowOnLateralAndRearGoals) {
  ASSERT_TRUE(hyfcq::testing::enter_source_dir()) << "HYFCQ_SOURCE_DIR unset or missing";
  const fs::path out = out_dir("ablation");
  YAML::Node m;
  std::string output;
  const int code = run_experiment({"lateral-goal", "--ablation", "--runs", "1", "--no-plots"}, out, m, output);
  fs::remove_all(out);
  EXPECT_TRUE(code == 0 || code == 2) << output;  // 2: some variant failed a mission (reported)
  ASSERT_TRUE(m.IsMap()) << output;
  std::set<std::pair<std::string, std::string>> rows;
  for (const auto& r : m["rows"]) {
    rows.insert({r["goal"].as<std::string>(), r["variant"].as<std::string>()});
    EXPECT_EQ(r["runs"].as<int>(), 1);
    EXPECT_TRUE(r["E_ap"] && r["tabv_ratio_E_ap"]);
  }
  for (const char* goal : {"lateral", "rear"}) {
    for (const char* variant : {"tabv", "alpha", "alpha+rmin", "alpha+rmin+heading", "proposed", "alpha0", "alpha2",
                                "proposed_alpha0", "proposed_alpha2"}) {
      EXPECT_TRUE(rows.count({goal, variant})) << goal << " / " << variant << " missing in " << output;
    }
  }
  EXPECT_EQ(rows.size(), 18u);
}

}  // namespace
}  // namespace hyfcq
