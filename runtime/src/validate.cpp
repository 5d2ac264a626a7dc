#include "hyfcq/runtime/validate.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace hyfcq::runtime::validate {

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", value);
  return buf;
}

std::string format_bounds(const Bounds& b) {
  return std::string(b.min_exclusive || std::isinf(b.min) ? "(" : "[") + format_number(b.min) + ", " +
         format_number(b.max) + (std::isinf(b.max) ? ")" : "]");
}

namespace {
std::string with_unit(std::string text, const std::string& unit) {
  return unit.empty() ? text : text + " " + unit;
}
}  // namespace

std::optional<std::string> problem(double value, const Bounds& b, const std::string& unit, bool integer) {
  if (!std::isfinite(value)) return format_number(value) + " is not a finite number";
  const bool below = b.min_exclusive ? !(value > b.min) : value < b.min;
  if (below || value > b.max) {
    return with_unit(format_number(value) + " is outside " + format_bounds(b), unit);
  }
  if (integer && std::floor(value) != value) return format_number(value) + " is not a whole number";
  return std::nullopt;
}

std::optional<std::string> problem(const std::string& text, const Bounds& b, const std::string& unit,
                                   bool integer) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0') return "'" + text + "' is not a number";
  if (errno == ERANGE && std::isinf(value)) return "'" + text + "' is not a finite number";
  return problem(value, b, unit, integer);
}

double check(const std::string& source, const std::string& key, double value, const Bounds& b,
             const std::string& unit) {
  if (auto p = problem(value, b, unit)) throw ValueError(source + ": " + key + " = " + *p);
  return value;
}

int64_t check_integer(const std::string& source, const std::string& key, double value, const Bounds& b,
                      const std::string& unit) {
  if (auto p = problem(value, b, unit, true)) throw ValueError(source + ": " + key + " = " + *p);
  return static_cast<int64_t>(value);
}

namespace {
std::string node_text(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  return "nothing";
}

/// The scalar `node` read as a double, else "<source>: <key> must be <what>, got ...".
double yaml_scalar_number(const YAML::Node& node, const std::string& source, const std::string& key,
                          const char* what) {
  try {
    if (!node.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "not a scalar");
    return node.as<double>();
  } catch (const YAML::Exception&) {
    throw ValueError(source + ": " + key + " must be " + what + ", got " + node_text(node));
  }
}
}  // namespace

double yaml_number(const YAML::Node& node, const std::string& source, const std::string& key,
                   const Bounds& b, const std::string& unit) {
  return check(source, key, yaml_scalar_number(node, source, key, "a number"), b, unit);
}

int64_t yaml_integer(const YAML::Node& node, const std::string& source, const std::string& key,
                     const Bounds& b, const std::string& unit) {
  return check_integer(source, key, yaml_scalar_number(node, source, key, "an integer"), b, unit);
}

bool yaml_bool(const YAML::Node& node, const std::string& source, const std::string& key) {
  try {
    if (node.IsScalar()) return node.as<bool>();
  } catch (const YAML::Exception&) {
  }
  throw ValueError(source + ": " + key + " must be true or false, got " + node_text(node));
}

std::string yaml_string(const YAML::Node& node, const std::string& source, const std::string& key) {
  if (!node.IsScalar()) throw ValueError(source + ": " + key + " must be a string, got " + node_text(node));
  return node.Scalar();
}

std::vector<std::string> yaml_strings(const YAML::Node& node, const std::string& source,
                                      const std::string& key) {
  if (!node.IsSequence()) throw ValueError(source + ": " + key + " must be a list of strings, got " + node_text(node));
  std::vector<std::string> out;
  for (size_t i = 0; i < node.size(); ++i) {
    out.push_back(yaml_string(node[i], source, key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

YAML::Node load_yaml_file(const std::string& path, const std::string& kind) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw std::runtime_error(kind + " file '" + path + "' not found");
  if (!fs::is_regular_file(path)) {
    throw std::runtime_error(kind + " file '" + path + "' is not a regular file");
  }
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": invalid YAML: " + e.what());
  }
}

namespace {
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}
}  // namespace

std::vector<std::string> nearest(const std::string& name, const std::vector<std::string>& candidates,
                                 size_t max_results) {
  const size_t limit = std::max<size_t>(2, name.size() / 3);
  std::vector<std::pair<size_t, std::string>> scored;
  for (const auto& c : candidates) {
    const size_t d = edit_distance(name, c);
    if (d <= limit) scored.emplace_back(d, c);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (const auto& [d, c] : scored) {
    if (out.size() >= max_results) break;
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  }
  return out;
}

std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates) {
  const auto near = nearest(name, candidates, 3);
  if (near.empty()) return "";
  std::string text = " (did you mean ";
  for (size_t i = 0; i < near.size(); ++i) {
    text += (i == 0 ? "'" : (i + 1 == near.size() ? " or '" : ", '")) + near[i] + "'";
  }
  return text + "?)";
}

}  // namespace hyfcq::runtime::validate
