#include "hyfcq/runtime/params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <optional>
#include <sstream>

#include "hyfcq/runtime/validate.hpp"


namespace hyfcq::runtime {
namespace {
using validate::format_number;
std::string number_text(double v) { return format_number(v); }
std::string number_text(int64_t v) { return std::to_string(v); }
std::string format_range(Range r) {
  return (r.min_exclusive ? "(" : "[") + format_number(r.min) + ", " + format_number(r.max) + "]";
}

/// `node` as a T, `fallback` when absent; nullopt when it is given but is no T.
template <typename T>
std::optional<T> value_as(const YAML::Node& node, T fallback) {
  if (!node) return fallback;
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}
}  // namespace

Parameters::Parameters(std::string owner, YAML::Node values, std::string source)
    : owner_(std::move(owner)), values_(std::move(values)), source_(std::move(source)) {
  if (values_ && !values_.IsNull() && !values_.IsMap()) {
    throw ParameterError("component '" + owner_ + "': parameters in " + source_ +
                         " must be a YAML map of key: value");
  }
}

void Parameters::fail(const std::string& name, const std::string& what) const {
  throw ParameterError("component '" + owner_ + "': parameter '" + name + "' " + what + " (" +
                       source_ + ")");
}

YAML::Node Parameters::lookup(const std::string& name) {
  if (std::any_of(declared_.begin(), declared_.end(),
                  [&](const ParameterDescriptor& d) { return d.name == name; })) {
    fail(name, "declared twice");
  }
  if (!values_ || !values_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node node = values_[name];
  if (node && node.IsNull()) fail(name, "has no value");
  return node;
}

void Parameters::check_range(const std::string& name, double value, Range range,
                             const std::string& unit) const {
  // The shared number validation (hyfcq/runtime/validate.hpp): finite, within [min, max].
  if (auto problem = validate::problem(value, range, unit)) {
    fail(name, "= " + *problem);
  }
}

template <typename Number>
Number Parameters::declare_number(const std::string& name, Number default_value, Range range,
                                  const std::string& unit, const std::string& description,
                                  const char* type, const char* expected) {
  const YAML::Node node = lookup(name);
  const std::optional<Number> parsed = value_as(node, default_value);
  if (!parsed) fail(name, std::string("must be ") + expected + ", got '" + YAML::Dump(node) + "'");
  const Number value = *parsed;
  check_range(name, static_cast<double>(value), range, unit);
  declared_.push_back({name, type, number_text(default_value), number_text(value), range, unit,
                       description});
  return value;
}

double Parameters::declare_double(const std::string& name, double default_value, Range range,
                                  const std::string& unit, const std::string& description) {
  return declare_number(name, default_value, range, unit, description, "double", "a number");
}

int64_t Parameters::declare_int(const std::string& name, int64_t default_value, Range range,
                                const std::string& unit, const std::string& description) {
  return declare_number(name, default_value, range, unit, description, "int", "an integer");
}

bool Parameters::declare_bool(const std::string& name, bool default_value,
                              const std::string& description) {
  const YAML::Node node = lookup(name);
  const std::optional<bool> parsed = value_as(node, default_value);
  if (!parsed) fail(name, "must be true or false, got '" + YAML::Dump(node) + "'");
  const bool value = *parsed;
  declared_.push_back({name, "bool", default_value ? "true" : "false", value ? "true" : "false",
                       Range{}, "", description});
  return value;
}

std::string Parameters::declare_string(const std::string& name, const std::string& default_value,
                                       const std::string& description,
                                       const std::vector<std::string>& allowed) {
  YAML::Node node = lookup(name);
  std::string value = default_value;
  if (node) {
    if (!node.IsScalar()) fail(name, "must be a string");
    value = node.as<std::string>();
  }
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(name, "= '" + value + "' is not one of {" + list + "}");
  }
  declared_.push_back({name, "string", default_value, value, Range{}, "", description});
  return value;
}

std::vector<double> Parameters::declare_doubles(const std::string& name,
                                                const std::vector<double>& default_value,
                                                Range range, const std::string& unit,
                                                const std::string& description) {
  const YAML::Node node = lookup(name);
  if (node && !node.IsSequence()) fail(name, "must be a list of numbers");
  const std::optional<std::vector<double>> parsed = value_as(node, default_value);
  if (!parsed) fail(name, "must be a list of numbers, got '" + YAML::Dump(node) + "'");
  const std::vector<double>& value = *parsed;
  for (double v : value) check_range(name, v, range, unit);
  auto text = [](const std::vector<double>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
    return s + "]";
  };
  declared_.push_back({name, "double[]", text(default_value), text(value), range, unit,
                       description});
  return value;
}

void Parameters::check_unknown_keys() const {
  if (!values_ || !values_.IsMap()) return;
  for (const auto& kv : values_) {
    // A key that is not a plain scalar (`? [.nan, 110] :`, found by fuzz_yaml_params) cannot
    // name a parameter; as<std::string>() would throw yaml-cpp's error without the file.
    if (!kv.first.IsScalar()) {
      throw ParameterError("component '" + owner_ + "': a parameter name must be a plain string (" +
                           source_ + ")");
    }
    const std::string key = kv.first.as<std::string>();
    const bool known = std::any_of(declared_.begin(), declared_.end(),
                                   [&](const ParameterDescriptor& d) { return d.name == key; });
    if (!known) {
      std::string names;
      for (const auto& d : declared_) names += (names.empty() ? "" : ", ") + d.name;
      // Control characters (a NUL cuts the message short) are shown escaped (fuzz_yaml_params).
      std::string shown;
      for (const char ch : key) {
        const auto u = static_cast<unsigned char>(ch);
        if (u < 0x20 || u == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\x%02x", u);
          shown += buf;
        } else {
          shown += ch;
        }
      }
      throw ParameterError("component '" + owner_ + "': unknown parameter '" + shown + "' (" +
                           source_ + "); known parameters: " + (names.empty() ? "none" : names));
    }
  }
}

std::string Parameters::describe() const {
  std::ostringstream out;
  out << std::left << std::setw(28) << "parameter" << std::setw(10) << "type" << std::setw(14)
      << "default" << std::setw(22) << "range" << std::setw(10) << "unit"
      << "description\n";
  for (const auto& d : declared_) {
    const bool numeric = d.type == "double" || d.type == "int" || d.type == "double[]";
    out << std::left << std::setw(28) << d.name << std::setw(10) << d.type << std::setw(14)
        << d.default_text << std::setw(22) << (numeric ? format_range(d.range) : "") << std::setw(10)
        << d.unit << d.description << "\n";
  }
  return out.str();
}

}  // namespace hyfcq::runtime
