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
#include <type_traits>
#include <vector>

#include "hyfcq/runtime/validate.hpp"

namespace hyfcq::runtime {

/// Thrown for every parameter problem; the message names component, key and source.
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Numeric range of a parameter: inclusive {min, max} (the shared validation bounds).
using Range = validate::Bounds;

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

/// `bind` for any class with the declare_* calls of Parameters (CRTP): binds a parameter to
/// a config field. The field's value is the default and receives the value read, so each
/// field is named once: `p.bind("k_y", cfg.yaw_gain_k_y, {0, 50}, "1/s", "K_y: ...")`.
template <class Derived>
class ParameterBinding {
 public:
  void bind(const std::string& name, double& field, Range range, const std::string& unit,
            const std::string& description) {
    field = self().declare_double(name, field, range, unit, description);
  }
  void bind(const std::string& name, bool& field, const std::string& description) {
    field = self().declare_bool(name, field, description);
  }
  void bind(const std::string& name, std::string& field, const std::string& description,
            const std::vector<std::string>& allowed = {}) {
    field = self().declare_string(name, field, description, allowed);
  }
  /// Integer fields of any width; the range is checked before the narrowing cast.
  template <typename Integer, typename = std::enable_if_t<std::is_integral_v<Integer> &&
                                                          !std::is_same_v<Integer, bool>>>
  void bind(const std::string& name, Integer& field, Range range, const std::string& unit,
            const std::string& description) {
    const int64_t value =
        self().declare_int(name, static_cast<int64_t>(field), range, unit, description);
    bool fits = false;
    if constexpr (std::is_signed_v<Integer>) {
      fits = value >= static_cast<int64_t>(std::numeric_limits<Integer>::min()) &&
             value <= static_cast<int64_t>(std::numeric_limits<Integer>::max());
    } else {
      fits = value >= 0 && static_cast<uint64_t>(value) <= std::numeric_limits<Integer>::max();
    }
    if (!fits) {
      throw ParameterError(self().owner() + ": parameter '" + name +
                           "' = " + std::to_string(value) + " does not fit the field's type");
    }
    field = static_cast<Integer>(value);
  }

 private:
  Derived& self() { return static_cast<Derived&>(*this); }
};

/// The parameters of one component instance.
class Parameters : public ParameterBinding<Parameters> {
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
  /// declare_double and declare_int: `type` for describe, `expected` for the type error.
  template <typename Number>
  Number declare_number(const std::string& name, Number default_value, Range range,
                        const std::string& unit, const std::string& description,
                        const char* type, const char* expected);

  std::string owner_;
  YAML::Node values_;
  std::string source_;
  std::vector<ParameterDescriptor> declared_;
};

}  // namespace hyfcq::runtime
