#pragma once
/// @file Typed component parameters read from YAML, with defaults, ranges and units.
///
/// A component declares each parameter in its constructor; the value comes from its YAML
/// params (file or inline map) or the default. A value outside its range, of the wrong type,
/// or a key nobody declared fails start-up with a message naming the key, the file and the
/// allowed range.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hyfcq::runtime {

/// Thrown for every parameter problem; the message names component, key and source.
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Inclusive numeric range of a parameter.
struct Range {
  double min{-std::numeric_limits<double>::infinity()};
  double max{std::numeric_limits<double>::infinity()};
};

/// What was declared (for --describe and docs).
struct ParameterDescriptor {
  std::string name;
  std::string type;         ///< "double", "int", "bool", "string", "double[]"
  std::string default_text;
  std::string value_text;
  Range range;
  std::string unit;
  std::string description;
};

class Parameters {
 public:
  /// @param owner component instance name, for messages.
  /// @param values YAML map of this component's parameters (may be null/undefined).
  /// @param source where the values came from (file path or "inline"), for messages.
  Parameters(std::string owner, YAML::Node values, std::string source);

  double declare_double(const std::string& name, double default_value, Range range,
                        const std::string& unit, const std::string& description);
  int64_t declare_int(const std::string& name, int64_t default_value, Range range,
                      const std::string& unit, const std::string& description);
  bool declare_bool(const std::string& name, bool default_value, const std::string& description);
  /// @param allowed if not empty, the value must be one of these.
  std::string declare_string(const std::string& name, const std::string& default_value,
                             const std::string& description,
                             const std::vector<std::string>& allowed = {});
  std::vector<double> declare_doubles(const std::string& name,
                                      const std::vector<double>& default_value, Range range,
                                      const std::string& unit, const std::string& description);

  /// Throws ParameterError if the YAML holds a key that was never declared.
  void check_unknown_keys() const;

  const std::vector<ParameterDescriptor>& declared() const { return declared_; }
  /// Human-readable table of the declared parameters.
  std::string describe() const;
  const std::string& owner() const { return owner_; }
  const std::string& source() const { return source_; }

 private:
  YAML::Node lookup(const std::string& name);
  [[noreturn]] void fail(const std::string& name, const std::string& what) const;
  void check_range(const std::string& name, double value, Range range, const std::string& unit) const;

  std::string owner_;
  YAML::Node values_;
  std::string source_;
  std::vector<ParameterDescriptor> declared_;
};

}  // namespace hyfcq::runtime
