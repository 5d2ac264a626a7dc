#pragma once
/// @file Vehicle model profiles: files of parameter ranges (config/profiles/*.yaml) from which
/// each run draws one vehicle with its seed. Pure (yaml-cpp, no DDS).
///
/// File format: a map of vehicle_sim parameter names to either a plain number (fixed) or
///   key: {min: 5.9, max: 7.5, unit: m/s, source: "paper regression 6.838 +- 12 % (est.)"}
///   key: {value: 0.26, unit: m, source: "..."}         # fixed, documented
/// plus an optional top-level `description` string. Values are drawn uniformly in [min, max],
/// each key from its own stream derive_seed(derive_seed(seed, kProfileStream), hash(key)), so
/// the same seed draws the same vehicle and adding a key does not change the other draws.
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hyfcq::vehicle_sim {

/// Stream id of the profile draw (differs from every noise stream of the simulator).
inline constexpr uint64_t kProfileStream = 100;

/// Thrown for every profile problem; the message names the file, the key and the range.
class ProfileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One parameter's range in a profile.
struct ProfileRange {
  std::string key;
  double min{0.0};
  double max{0.0};
  std::string unit;
  std::string source;  ///< where the range comes from
};

/// A loaded profile.
struct ProfileRanges {
  std::string origin;  ///< file path (for messages)
  std::string description;
  std::vector<ProfileRange> entries;  ///< in file order
  const ProfileRange* find(const std::string& key) const;
};

/// Values drawn for one run.
struct DrawnProfile {
  uint64_t seed{0};
  std::vector<std::pair<std::string, double>> values;  ///< in file order
  std::optional<double> value(const std::string& key) const;
};

/// What a profile key may be: the parameter's declared range and whether it is an integer.
struct ProfileLimit {
  double min{0.0};
  double max{0.0};
  bool integer{false};
};

/// @throws ProfileError on bad YAML, a non-number, min > max, non-finite or unknown sub-keys.
ProfileRanges parse_profile(const std::string& yaml_text, const std::string& origin);
/// @throws ProfileError if the file is missing or bad.
ProfileRanges load_profile(const std::string& path);
/// @throws ProfileError on a key not in `allowed` or a range outside its limit.
void check_profile(const ProfileRanges& ranges, const std::map<std::string, ProfileLimit>& allowed);
/// Draws every value uniformly in its range (integers rounded, still inside the range).
DrawnProfile draw_profile(const ProfileRanges& ranges, uint64_t seed,
                          const std::map<std::string, ProfileLimit>& limits = {});

/// Named profiles ("ideal", "nominal", "harsh") -> <dir>/<name>.yaml for the first of
/// `search_dirs` that has it; any other value is returned as a path unchanged.
/// @throws ProfileError for a named profile found in none of the directories.
std::string resolve_profile_path(const std::string& value,
                                 const std::vector<std::string>& search_dirs);

/// JSON object {"profile": name, "seed": N, "drawn": {key: value, ...}} (values round-trip).
std::string profile_report_json(const std::string& name, const DrawnProfile& drawn);

}  // namespace hyfcq::vehicle_sim
