// Vehicle model profiles: parsing, checks, seeded draws, path resolution and the report.
#include "hyfcq/vehicle_sim/vehicle_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace hyfcq::vehicle_sim {
namespace {

const char* const kProfile = R"yaml(
description: test profile
crawl_speed_gain_mps: {min: 5.9, max: 7.5, unit: m/s, source: "paper 6.838 +- 12 % (est.)"}
crawl_speed_offset_mps: {min: -0.02, max: 0.03, unit: m/s, source: est.}
crawl_min_turn_radius_m: 0.3
crawl_track_width_m: {value: 0.26, unit: m, source: paper}
camera_width_px: {min: 100, max: 200}
)yaml";

const std::map<std::string, ProfileLimit> kLimits{
    {"crawl_speed_gain_mps", {0, 50, false}},   {"crawl_speed_offset_mps", {-1, 1, false}},
    {"crawl_min_turn_radius_m", {0, 10, false}}, {"crawl_track_width_m", {0.05, 2, false}},
    {"camera_width_px", {2, 1920, true}},
};

std::string error_of(const std::string& text) {
  try {
    parse_profile(text, "bad.yaml");
  } catch (const ProfileError& e) {
    return e.what();
  }
  return "";
}

TEST(VehicleProfile, ParsesRangesFixedValuesAndDocumentation) {
  const ProfileRanges r = parse_profile(kProfile, "test.yaml");
  EXPECT_EQ(r.description, "test profile");
  ASSERT_EQ(r.entries.size(), 5u);
  EXPECT_EQ(r.entries[0].key, "crawl_speed_gain_mps");
  EXPECT_EQ(r.entries[0].min, 5.9);
  EXPECT_EQ(r.entries[0].max, 7.5);
  EXPECT_EQ(r.entries[0].unit, "m/s");
  EXPECT_EQ(r.entries[0].source, "paper 6.838 +- 12 % (est.)");
  ASSERT_NE(r.find("crawl_min_turn_radius_m"), nullptr);
  EXPECT_EQ(r.find("crawl_min_turn_radius_m")->min, 0.3);
  EXPECT_EQ(r.find("crawl_min_turn_radius_m")->max, 0.3);
  EXPECT_EQ(r.find("crawl_track_width_m")->max, 0.26);
  EXPECT_EQ(r.find("nope"), nullptr);
  EXPECT_NO_THROW(check_profile(r, kLimits));
}

TEST(VehicleProfile, DrawsStayInRangeAndFixedValuesAreExact) {
  const ProfileRanges r = parse_profile(kProfile, "test.yaml");
  for (uint64_t seed = 0; seed < 2000; ++seed) {
    const DrawnProfile d = draw_profile(r, seed, kLimits);
    ASSERT_EQ(d.values.size(), r.entries.size());
    EXPECT_EQ(d.seed, seed);
    for (size_t i = 0; i < d.values.size(); ++i) {
      EXPECT_EQ(d.values[i].first, r.entries[i].key);
      EXPECT_GE(d.values[i].second, r.entries[i].min);
      EXPECT_LE(d.values[i].second, r.entries[i].max);
    }
    EXPECT_EQ(*d.value("crawl_min_turn_radius_m"), 0.3);
    EXPECT_EQ(*d.value("crawl_track_width_m"), 0.26);
    const double px = *d.value("camera_width_px");
    EXPECT_EQ(px, std::round(px));
  }
}

TEST(VehicleProfile, SameSeedSameDrawOtherSeedsDiffer) {
  const ProfileRanges r = parse_profile(kProfile, "test.yaml");
  const DrawnProfile a = draw_profile(r, 42);
  const DrawnProfile b = draw_profile(r, 42);
  const DrawnProfile c = draw_profile(r, 43);
  EXPECT_EQ(a.values, b.values);
  EXPECT_NE(*a.value("crawl_speed_gain_mps"), *c.value("crawl_speed_gain_mps"));
  EXPECT_NE(*a.value("crawl_speed_offset_mps"), *c.value("crawl_speed_offset_mps"));
  // Spread over the range: over many seeds the draws cover most of it, mean near the middle.
  double lo = 1e9;
  double hi = -1e9;
  double sum = 0.0;
  for (uint64_t seed = 0; seed < 1000; ++seed) {
    const double v = *draw_profile(r, seed).value("crawl_speed_gain_mps");
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    sum += v;
  }
  EXPECT_LT(lo, 5.95);
  EXPECT_GT(hi, 7.45);
  EXPECT_NEAR(sum / 1000.0, 6.7, 0.06);
  // A key's draw does not depend on the other keys of the file.
  const ProfileRanges alone =
      parse_profile("crawl_speed_gain_mps: {min: 5.9, max: 7.5}", "alone.yaml");
  EXPECT_EQ(*draw_profile(alone, 42).value("crawl_speed_gain_mps"),
            *a.value("crawl_speed_gain_mps"));
}

TEST(VehicleProfile, BadFilesGiveClearErrors) {
  struct BadFile {
    const char* text;
    const char* error_part;  ///< a substring of the error it must give
  };
  const BadFile kBadFiles[] = {
      {"a: {min: 2, max: 1}", "bad.yaml: key 'a': min > max in [2, 1]"},
      {"a: {min: 1, max: x}", "key 'a': max must be a number"},
      {"a: {min: 1}", "needs either {min, max} or {value}"},
      {"a: {value: 1, min: 0, max: 2}", "needs either"},
      {"a: {min: 1, max: 2, sigma: 3}", "unknown field 'sigma'"},
      {"a: [1, 2]", "must be a number or a map"},
      {"a: .nan", "must be finite"},
      {"- 1", "must be a YAML map"},
      {"a: {min: 1, max: 2, dist: normal}", "dist must be 'uniform'"},
  };
  for (const BadFile& bad : kBadFiles) {
    EXPECT_NE(error_of(bad.text).find(bad.error_part), std::string::npos) << bad.text;
  }
  try {
    load_profile("/nonexistent/profile.yaml");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const ProfileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profile.yaml"), std::string::npos);
  }
}

TEST(VehicleProfile, CheckNamesUnknownKeysAndRangesOutsideTheParameter) {
  const auto check_error = [](const std::string& text) {
    try {
      check_profile(parse_profile(text, "p.yaml"), kLimits);
    } catch (const ProfileError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(check_error("crawl_sped_gain: 1").find("p.yaml: key 'crawl_sped_gain': is not a "
                                                   "numeric vehicle_sim parameter"),
            std::string::npos);
  const std::string out = check_error("crawl_track_width_m: {min: 0.01, max: 0.3}");
  EXPECT_NE(out.find("key 'crawl_track_width_m'"), std::string::npos);
  EXPECT_NE(out.find("range [0.01, 0.3] is outside the parameter's allowed range [0.05, 2]"),
            std::string::npos)
      << out;
  EXPECT_EQ(check_error("crawl_track_width_m: {min: 0.05, max: 2}"), "");
}

TEST(VehicleProfile, ResolvesNamedProfilesInTheSearchDirectories) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hyfcq_profile_test";
  std::filesystem::create_directories(dir / "b");
  std::ofstream(dir / "b" / "nominal.yaml") << "crawl_track_width_m: 0.26\n";
  const std::vector<std::string> dirs{(dir / "a").string(), (dir / "b").string()};
  EXPECT_EQ(resolve_profile_path("nominal", dirs), (dir / "b" / "nominal.yaml").string());
  EXPECT_EQ(resolve_profile_path("my/robot.yaml", dirs), "my/robot.yaml");
  EXPECT_EQ(resolve_profile_path("nominal2", dirs), "nominal2");  // not a name: a path
  try {
    resolve_profile_path("harsh", dirs);
    ADD_FAILURE() << "no error for a missing named profile";
  } catch (const ProfileError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "a" / "harsh.yaml").string()), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST(VehicleProfile, ReportIsJsonWithEveryDrawnValue) {
  DrawnProfile d;
  d.seed = 7;
  d.values = {{"crawl_speed_gain_mps", 6.5}, {"odometry_latency_s", 0.1}};
  EXPECT_EQ(profile_report_json("nom\"inal", d),
            "{\"profile\": \"nom\\\"inal\", \"seed\": 7, \"drawn\": {\"crawl_speed_gain_mps\": "
            "6.5, \"odometry_latency_s\": 0.1}}\n");
}

TEST(VehicleProfile, TheRepositoryProfilesLoad) {
  const char* source = std::getenv("HYFCQ_SOURCE_DIR");
  if (source == nullptr) GTEST_SKIP() << "HYFCQ_SOURCE_DIR not set (run through ctest)";
  for (const char* name : {"ideal", "nominal", "harsh"}) {
    const std::string path = resolve_profile_path(
        name, {(std::filesystem::path(source) / "config" / "profiles").string()});
    const ProfileRanges r = load_profile(path);
    EXPECT_GT(r.entries.size(), 10u) << path;
    EXPECT_FALSE(r.description.empty()) << path;
    // Every range documents its unit or source.
    for (const ProfileRange& e : r.entries) {
      if (e.min != e.max) {
        EXPECT_FALSE(e.source.empty()) << path << ": " << e.key;
      }
    }
  }
}

}  // namespace
}  // namespace hyfcq::vehicle_sim
