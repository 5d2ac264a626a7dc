#pragma once
/// @file One validation of numbers for every source (command line, file, message): finite,
/// within a range, integral; one error text for all of them:
///   "<source>: <key> = <value> is outside [min, max] <unit>"
/// e.g. "config/systems/sim.yaml: rate = -1 is outside [0, 1000]" or
/// "command line: --rate = 0 is outside [0.01, 1000] Hz". Numbers are printed compactly
/// (%.6g: 1e308, not a 309-digit number).
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hyfcq::runtime::validate {

/// A value that failed validation; what() is the full uniform text.
class ValueError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Inclusive bounds; an open bound is written as a strict one (e.g. "> 0").
struct Bounds {
  double min{-std::numeric_limits<double>::infinity()};
  double max{std::numeric_limits<double>::infinity()};
  bool min_exclusive{false};  ///< value must be > min (not >= min)
};

/// Bounds shared by the command line and the files, so both accept the same values.
namespace limits {
/// DDS domain ids: RTPS ports are 7400 + 250 * domain + offsets, which must stay below 65536.
inline const Bounds kDomainId{0, 232};
/// Lockstep real-time factor (0 = as fast as possible); 1000x is beyond any useful replay.
inline const Bounds kRealTimeFactor{0, 1000};
/// Run durations [s]: 0 = until stopped; 1e6 s (11.6 days) keeps every ns count far from int64's end.
inline const Bounds kDurationS{0, 1e6};
/// Delays and timeouts of the launcher and the campaigns [s] (same int64-ns margin).
inline const Bounds kDelayS{0, 1e6};
}  // namespace limits

/// Compact text of a number: %.6g, "inf", "-inf", "nan".
std::string format_number(double value);
/// "[0, 1000]", "(0, 1000]", "[0, inf)".
std::string format_bounds(const Bounds& bounds);

/// Why `value` is not acceptable ("nan is not a finite number", "0 is outside (0, 1000] Hz"),
/// or nullopt if it is. Integers: `integer` requires a whole number.
std::optional<std::string> problem(double value, const Bounds& bounds, const std::string& unit = "",
                                   bool integer = false);
/// The same for a text (command-line argument): also "'abc' is not a number".
std::optional<std::string> problem(const std::string& text, const Bounds& bounds,
                                   const std::string& unit = "", bool integer = false);

/// Throws ValueError "<source>: <key> = <value> ..." unless `value` is finite and within.
double check(const std::string& source, const std::string& key, double value, const Bounds& bounds,
             const std::string& unit = "");
/// Integer version (also whole-number check); returns the value as int64.
int64_t check_integer(const std::string& source, const std::string& key, double value,
                      const Bounds& bounds, const std::string& unit = "");

/// Typed reads of a YAML node with the file and key in every error:
///   "<source>: <key> must be a number, got 'abc'", then the range check above.
double yaml_number(const YAML::Node& node, const std::string& source, const std::string& key,
                   const Bounds& bounds, const std::string& unit = "");
int64_t yaml_integer(const YAML::Node& node, const std::string& source, const std::string& key,
                     const Bounds& bounds, const std::string& unit = "");
/// "<source>: <key> must be true or false, got 'x'".
bool yaml_bool(const YAML::Node& node, const std::string& source, const std::string& key);
/// "<source>: <key> must be a string (scalar), got a map".
std::string yaml_string(const YAML::Node& node, const std::string& source, const std::string& key);
/// "<source>: <key> must be a list of strings".
std::vector<std::string> yaml_strings(const YAML::Node& node, const std::string& source,
                                      const std::string& key);

/// The YAML file at `path`, a `kind` file ("system", "deployment") in the errors:
/// "<kind> file '<path>' not found" / "... is not a regular file", "<path>: invalid YAML: ...".
/// @throws std::runtime_error
YAML::Node load_yaml_file(const std::string& path, const std::string& kind);

/// The entries of `candidates` closest to `name` (edit distance <= max(2, |name| / 3)), best
/// first, for "did you mean ...?" hints.
std::vector<std::string> nearest(const std::string& name, const std::vector<std::string>& candidates,
                                 size_t max_results = 3);
/// " (did you mean 'odometry'?)" or "" when nothing is close.
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace hyfcq::runtime::validate
