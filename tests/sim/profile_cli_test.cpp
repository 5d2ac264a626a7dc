// vehicle_sim `profile` / `profile_report_file` through `hyfcq run`: the drawn vehicle is
// reported and reproducible, bad profiles stop the start with file, key and allowed range.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hyfcq/vehicle_sim/vehicle_profile.hpp"
#include "support/child_process.hpp"

namespace hyfcq::vehicle_sim {
namespace {

namespace fs = std::filesystem;
using hyfcq::testing::bin;
using hyfcq::testing::Child;

std::string write_file(const std::string& name, const std::string& text) {
  return hyfcq::testing::write_temp_file("hyfcq_profile_cli", name, text);
}

/// Path of a (not yet written) file next to the test's files.
std::string temp_path(const std::string& name) {
  return (fs::path(write_file(".keep", "")).parent_path() / name).string();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs vehicle_sim alone for 0.3 s of simulated time with the given `set:` entries.
Child run_sim(const std::string& set_entries) {
  const std::string system = write_file("system.yaml", R"(
name: profile_cli_test
executor: lockstep
rate: 0
duration_s: 0.3
components:
  - name: vehicle_sim
    plugin: vehicle_sim
    params: )" + (fs::current_path() / "config" / "vehicle_sim.yaml").string() + R"(
    set: {)" + set_entries + R"(}
)");
  return Child({bin("hyfcq"), "run", system});
}

class ProfileCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!hyfcq::testing::enter_source_dir()) GTEST_SKIP() << "HYFCQ_SOURCE_DIR not set";
  }
};

TEST_F(ProfileCli, NominalDrawIsReportedInRangeAndReproducible) {
  const std::string report = temp_path("report.json");
  const auto run_seed = [&](int seed) {
    Child run = run_sim("seed: " + std::to_string(seed) +
                        ", profile: nominal, profile_report_file: " + report);
    const int status = run.wait_exit(60000);
    EXPECT_EQ(status, 0) << run.output;
    EXPECT_NE(run.output.find("profile 'nominal'"), std::string::npos) << run.output;
    return read_file(report);
  };
  const std::string first = run_seed(5);
  const std::string again = run_seed(5);
  const std::string other = run_seed(6);
  EXPECT_EQ(first, again);
  EXPECT_NE(first, other);
  const YAML::Node json = YAML::Load(first);
  EXPECT_EQ(json["profile"].as<std::string>(), "nominal");
  EXPECT_EQ(json["seed"].as<int>(), 5);
  const ProfileRanges ranges = load_profile("config/profiles/nominal.yaml");
  ASSERT_EQ(json["drawn"].size(), ranges.entries.size());
  for (const ProfileRange& r : ranges.entries) {
    const double v = json["drawn"][r.key].as<double>();
    EXPECT_GE(v, r.min) << r.key;
    EXPECT_LE(v, r.max) << r.key;
  }
}

TEST_F(ProfileCli, BadProfilesStopTheStartNamingFileKeyAndRange) {
  const std::string unknown = write_file("unknown.yaml", "crawl_sped_gain_mps: 6.0\n");
  Child a = run_sim("profile: " + unknown);
  EXPECT_NE(a.wait_exit(60000), 0);
  EXPECT_NE(a.output.find(unknown), std::string::npos) << a.output;
  EXPECT_NE(a.output.find("'crawl_sped_gain_mps'"), std::string::npos) << a.output;

  const std::string outside =
      write_file("outside.yaml", "crawl_track_efficiency: {min: 0.05, max: 0.9}\n");
  Child b = run_sim("profile: " + outside);
  EXPECT_NE(b.wait_exit(60000), 0);
  EXPECT_NE(b.output.find("'crawl_track_efficiency'"), std::string::npos) << b.output;
  EXPECT_NE(b.output.find("allowed range [0.1, 1.5]"), std::string::npos) << b.output;

  const std::string reversed = write_file("reversed.yaml", "mass_kg: {min: 1.7, max: 1.5}\n");
  Child c = run_sim("profile: " + reversed);
  EXPECT_NE(c.wait_exit(60000), 0);
  EXPECT_NE(c.output.find("min > max"), std::string::npos) << c.output;

  Child d = run_sim("profile: /nonexistent/robot.yaml");
  EXPECT_NE(d.wait_exit(60000), 0);
  EXPECT_NE(d.output.find("/nonexistent/robot.yaml"), std::string::npos) << d.output;
}

TEST_F(ProfileCli, IdealProfileDrawsTodaysValues) {
  const std::string report = temp_path("ideal.json");
  Child run = run_sim("seed: 3, profile: ideal, profile_report_file: " + report);
  ASSERT_EQ(run.wait_exit(60000), 0) << run.output;
  const YAML::Node drawn = YAML::Load(read_file(report))["drawn"];
  const YAML::Node today = YAML::LoadFile("config/vehicle_sim.yaml");
  for (const auto& kv : drawn) {
    const std::string key = kv.first.as<std::string>();
    ASSERT_TRUE(today[key]) << key << " is not in config/vehicle_sim.yaml";
    EXPECT_EQ(kv.second.as<double>(), today[key].as<double>()) << key;
  }
}

}  // namespace
}  // namespace hyfcq::vehicle_sim
