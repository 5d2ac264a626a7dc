#include "hyfcq/vehicle_sim/vehicle_profile.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "hyfcq/vehicle_sim/sensors.hpp"

namespace hyfcq::vehicle_sim {
namespace {

constexpr const char* kNamedProfiles[] = {"ideal", "nominal", "harsh"};

[[noreturn]] void fail(const std::string& origin, const std::string& key, const std::string& what) {
  throw ProfileError("profile " + origin + (key.empty() ? "" : ": key '" + key + "'") + ": " +
                     what);
}

/// Shortest of 15 or 17 significant digits that reads back as the same double.
std::string number_text(double v) {
  for (const int digits : {15, std::numeric_limits<double>::max_digits10}) {
    std::ostringstream out;
    out << std::setprecision(digits) << v;
    if (std::stod(out.str()) == v || digits > 15) return out.str();
  }
  return {};
}

std::string range_text(double min, double max) {
  return "[" + number_text(min) + ", " + number_text(max) + "]";
}

double as_number(const YAML::Node& node, const std::string& origin, const std::string& key,
                 const char* field) {
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(origin, key, std::string(field) + " must be a number, got '" + YAML::Dump(node) + "'");
  }
  if (!std::isfinite(v)) fail(origin, key, std::string(field) + " must be finite");
  return v;
}

/// FNV-1a of the key: the per-key stream id.
uint64_t key_hash(const std::string& key) {
  uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : key) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string json_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      std::ostringstream hex;
      hex << "\\u" << std::hex << std::setw(4) << std::setfill('0') << static_cast<int>(c);
      out += hex.str();
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

const ProfileRange* ProfileRanges::find(const std::string& key) const {
  const auto it = std::find_if(entries.begin(), entries.end(),
                               [&](const ProfileRange& r) { return r.key == key; });
  return it == entries.end() ? nullptr : &*it;
}

std::optional<double> DrawnProfile::value(const std::string& key) const {
  for (const auto& [k, v] : values) {
    if (k == key) return v;
  }
  return std::nullopt;
}

ProfileRanges parse_profile(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    fail(origin, "", std::string("invalid YAML: ") + e.what());
  }
  if (!root.IsMap()) fail(origin, "", "must be a YAML map of parameter: range");
  ProfileRanges out;
  out.origin = origin;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    if (key == "description") {
      if (!v.IsScalar()) fail(origin, key, "must be a string");
      out.description = v.as<std::string>();
      continue;
    }
    if (out.find(key)) fail(origin, key, "given twice");
    ProfileRange r;
    r.key = key;
    if (v.IsScalar()) {
      r.min = r.max = as_number(v, origin, key, "value");
    } else if (v.IsMap()) {
      for (const auto& field : v) {
        const std::string name = field.first.as<std::string>();
        if (name != "min" && name != "max" && name != "value" && name != "unit" &&
            name != "source" && name != "dist") {
          fail(origin, key, "unknown field '" + name + "' (allowed: min, max, value, unit, "
                            "source, dist)");
        }
      }
      if (v["dist"] && v["dist"].as<std::string>() != "uniform") {
        fail(origin, key, "dist must be 'uniform'");
      }
      const bool has_value = static_cast<bool>(v["value"]);
      const bool has_range = v["min"] || v["max"];
      if (has_value == has_range || (has_range && !(v["min"] && v["max"]))) {
        fail(origin, key, "needs either {min, max} or {value}");
      }
      if (has_value) {
        r.min = r.max = as_number(v["value"], origin, key, "value");
      } else {
        r.min = as_number(v["min"], origin, key, "min");
        r.max = as_number(v["max"], origin, key, "max");
      }
      if (v["unit"]) r.unit = v["unit"].as<std::string>();
      if (v["source"]) r.source = v["source"].as<std::string>();
    } else {
      fail(origin, key, "must be a number or a map {min, max, unit, source}");
    }
    if (r.min > r.max) fail(origin, key, "min > max in " + range_text(r.min, r.max));
    out.entries.push_back(std::move(r));
  }
  return out;
}

ProfileRanges load_profile(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path, "", "file not found or not readable");
  std::stringstream text;
  text << in.rdbuf();
  return parse_profile(text.str(), path);
}

void check_profile(const ProfileRanges& ranges,
                   const std::map<std::string, ProfileLimit>& allowed) {
  for (const ProfileRange& r : ranges.entries) {
    const auto it = allowed.find(r.key);
    if (it == allowed.end()) {
      fail(ranges.origin, r.key, "is not a numeric vehicle_sim parameter a profile may set");
    }
    const ProfileLimit& limit = it->second;
    if (r.min < limit.min || r.max > limit.max) {
      fail(ranges.origin, r.key,
           "range " + range_text(r.min, r.max) + " is outside the parameter's allowed range " +
               range_text(limit.min, limit.max));
    }
  }
}

DrawnProfile draw_profile(const ProfileRanges& ranges, uint64_t seed,
                          const std::map<std::string, ProfileLimit>& limits) {
  DrawnProfile out;
  out.seed = seed;
  const uint64_t profile_seed = derive_seed(seed, kProfileStream);
  for (const ProfileRange& r : ranges.entries) {
    NoiseSource noise(derive_seed(profile_seed, key_hash(r.key)));
    const double u = noise.uniform01();
    double v = r.min == r.max ? r.min : std::clamp(r.min + u * (r.max - r.min), r.min, r.max);
    const auto limit = limits.find(r.key);
    if (limit != limits.end() && limit->second.integer) {
      // Round inside the range (a range narrower than one integer keeps its lower end).
      v = std::round(v);
      if (v < r.min) v = std::ceil(r.min);
      if (v > r.max) v = std::floor(r.max);
    }
    out.values.emplace_back(r.key, v);
  }
  return out;
}

std::string resolve_profile_path(const std::string& value,
                                 const std::vector<std::string>& search_dirs) {
  const bool named = std::find(std::begin(kNamedProfiles), std::end(kNamedProfiles), value) !=
                     std::end(kNamedProfiles);
  if (!named) return value;
  std::string tried;
  for (const std::string& dir : search_dirs) {
    const std::filesystem::path candidate = std::filesystem::path(dir) / (value + ".yaml");
    if (std::filesystem::is_regular_file(candidate)) return candidate.string();
    tried += (tried.empty() ? "" : ", ") + candidate.string();
  }
  fail(value, "", "named profile not found (tried " + tried + ")");
}

std::string profile_report_json(const std::string& name, const DrawnProfile& drawn) {
  std::string out = "{\"profile\": \"" + json_escape(name) +
                    "\", \"seed\": " + std::to_string(drawn.seed) + ", \"drawn\": {";
  for (size_t i = 0; i < drawn.values.size(); ++i) {
    out += (i ? ", " : "") + std::string("\"") + json_escape(drawn.values[i].first) +
           "\": " + number_text(drawn.values[i].second);
  }
  return out + "}}\n";
}

}  // namespace hyfcq::vehicle_sim
