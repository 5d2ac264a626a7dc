#include "hyfcq/runtime/fault.hpp"

#include <functional>
#include <sstream>
#include <stdexcept>

#include "hyfcq/runtime/clock.hpp"

namespace hyfcq::runtime {
namespace {
double parse_probability(const std::string& key, const std::string& value) {
  size_t used = 0;
  double p = 0.0;
  try {
    p = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || !(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument("fault '" + key + "' must be a probability in [0, 1], got '" +
                                value + "'");
  }
  return p;
}
double parse_nonnegative(const std::string& key, const std::string& value) {
  size_t used = 0;
  double v = -1.0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != value.size() || !(v >= 0.0)) {
    throw std::invalid_argument("fault '" + key + "' must be a number >= 0, got '" + value + "'");
  }
  return v;
}
void set_field(FaultSpec& spec, const std::string& key, const std::string& value) {
  if (key == "drop") {
    spec.drop_probability = parse_probability(key, value);
  } else if (key == "duplicate") {
    spec.duplicate_probability = parse_probability(key, value);
  } else if (key == "corrupt") {
    spec.corrupt_probability = parse_probability(key, value);
  } else if (key == "delay_ms") {
    spec.delay_ns = static_cast<int64_t>(parse_nonnegative(key, value) * kNsPerMs);
  } else if (key == "jitter_ms") {
    spec.jitter_ns = static_cast<int64_t>(parse_nonnegative(key, value) * kNsPerMs);
  } else if (key == "seed") {
    spec.seed = static_cast<uint64_t>(parse_nonnegative(key, value));
  } else {
    throw std::invalid_argument("unknown fault '" + key +
                                "' (use drop, delay_ms, jitter_ms, duplicate, corrupt, seed)");
  }
}
}  // namespace

FaultSpec parse_fault_flag(const std::string& text) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos || colon == 0) {
    throw std::invalid_argument("fault '" + text +
                                "' must look like TOPIC[@COMPONENT]:drop=0.3,delay_ms=50");
  }
  FaultSpec spec;
  std::string target = text.substr(0, colon);
  const size_t at = target.find('@');
  if (at != std::string::npos) {
    spec.component = target.substr(at + 1);
    target = target.substr(0, at);
  }
  spec.topic = target;
  std::stringstream parts(text.substr(colon + 1));
  std::string part;
  while (std::getline(parts, part, ',')) {
    const size_t eq = part.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument("fault part '" + part + "' must be key=value");
    }
    set_field(spec, part.substr(0, eq), part.substr(eq + 1));
  }
  return spec;
}

FaultSpec parse_fault_yaml(const YAML::Node& node, const std::string& origin) {
  if (!node.IsMap()) throw std::invalid_argument(origin + ": each fault must be a map");
  FaultSpec spec;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string value = kv.second.as<std::string>();
    try {
      if (key == "topic") {
        spec.topic = value;
      } else if (key == "component") {
        spec.component = value;
      } else {
        set_field(spec, key, value);
      }
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(origin + ": " + e.what());
    }
  }
  if (spec.topic.empty()) throw std::invalid_argument(origin + ": a fault needs 'topic'");
  return spec;
}

const FaultSpec* FaultPlan::find(const std::string& logical_topic, const std::string& dds_topic,
                                 const std::string& component) const {
  for (const FaultSpec& s : specs) {
    const bool topic_match = s.topic == "*" || s.topic == logical_topic || s.topic == dds_topic;
    const bool component_match = s.component.empty() || s.component == component;
    if (topic_match && component_match && s.active()) return &s;
  }
  return nullptr;
}

FaultInjector::FaultInjector(FaultSpec spec, const std::string& salt)
    : spec_(std::move(spec)), rng_(spec_.seed ^ std::hash<std::string>{}(salt)) {}

FaultDecision FaultInjector::decide() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  FaultDecision d;
  if (spec_.drop_probability > 0 && unit(rng_) < spec_.drop_probability) {
    d.drop = true;
    ++dropped_;
    return d;
  }
  if (spec_.duplicate_probability > 0 && unit(rng_) < spec_.duplicate_probability) {
    d.copies = 2;
    ++duplicated_;
  }
  if (spec_.delay_ns > 0 || spec_.jitter_ns > 0) {
    const double jitter = spec_.jitter_ns > 0 ? (unit(rng_) * 2.0 - 1.0) * spec_.jitter_ns : 0.0;
    d.delay_ns = std::max<int64_t>(0, spec_.delay_ns + static_cast<int64_t>(jitter));
    ++delayed_;
  }
  if (spec_.corrupt_probability > 0 && unit(rng_) < spec_.corrupt_probability) {
    d.corrupt = true;
    ++corrupted_;
  }
  return d;
}

void FaultInjector::corrupt(uint8_t* data, size_t size) {
  constexpr size_t kHeaderBytes = 4;
  if (size <= kHeaderBytes) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::uniform_int_distribution<size_t> where(kHeaderBytes, size - 1);
  std::uniform_int_distribution<int> count(1, 4), bit(0, 7);
  const int flips = count(rng_);
  for (int i = 0; i < flips; ++i) data[where(rng_)] ^= static_cast<uint8_t>(1u << bit(rng_));
}

}  // namespace hyfcq::runtime
