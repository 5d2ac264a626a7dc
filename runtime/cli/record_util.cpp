#include "record_util.hpp"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <stdexcept>

#include "hyfcq/introspection/type_registry.hpp"
#include "hyfcq/runtime/topic_registry.hpp"

namespace hyfcq::cli::record {

namespace rt = hyfcq::runtime;
namespace in = hyfcq::introspection;

TopicSelection::TopicSelection(std::vector<std::string> topics, bool all, const std::string& exclude)
    : all_(all) {
  for (const auto& t : topics) {
    if (const rt::TopicInfo* info = rt::find_topic(t)) wanted_.push_back(info->dds_name);
    wanted_.push_back(t);
    if (t.rfind("rt/", 0) != 0) wanted_.push_back("rt/" + t);
  }
  if (!exclude.empty()) {
    try {
      exclude_ = std::regex(exclude, std::regex::ECMAScript);
    } catch (const std::regex_error& e) {
      throw std::invalid_argument("--exclude '" + exclude + "' is not a valid regular expression: " + e.what());
    }
    has_exclude_ = true;
  }
}

bool TopicSelection::matches(const std::string& dds_name) const {
  if (dds_name.empty()) return false;
  if (has_exclude_ && std::regex_search(dds_name, exclude_)) return false;
  if (all_) return true;
  for (const auto& w : wanted_) {
    if (w == dds_name) return true;
  }
  return false;
}

std::vector<std::string> TopicSelection::table_topics() const {
  std::vector<std::string> out;
  for (const rt::TopicInfo* info : rt::all_topics()) {
    if (matches(info->dds_name)) out.push_back(info->dds_name);
  }
  return out;
}

std::string format_qos(const ChannelQos& qos) {
  return std::string("{reliability: ") + (qos.reliable ? "reliable" : "best_effort") +
         ", durability: " + (qos.transient_local ? "transient_local" : "volatile") +
         ", depth: " + std::to_string(qos.depth) + "}";
}

ChannelQos parse_qos(const std::string& text) {
  ChannelQos qos;
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("channel qos '" + text + "' is not YAML: " + e.what());
  }
  if (!node.IsMap()) throw std::runtime_error("channel qos '" + text + "' is not a map");
  try {
    if (node["reliability"]) {
      const auto v = node["reliability"].as<std::string>();
      if (v != "reliable" && v != "best_effort") throw std::runtime_error("reliability '" + v + "'");
      qos.reliable = v == "reliable";
    }
    if (node["durability"]) {
      const auto v = node["durability"].as<std::string>();
      if (v != "transient_local" && v != "volatile") throw std::runtime_error("durability '" + v + "'");
      qos.transient_local = v == "transient_local";
    }
    if (node["depth"]) qos.depth = std::max(1, node["depth"].as<int32_t>());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("channel qos '" + text + "': " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("channel qos '" + text + "': unknown " + e.what());
  }
  return qos;
}

rt::QosProfile to_profile(const ChannelQos& qos) {
  rt::QosProfile p;
  p.reliability = qos.reliable ? rt::Reliability::kReliable : rt::Reliability::kBestEffort;
  p.durability = qos.transient_local ? rt::Durability::kTransientLocal : rt::Durability::kVolatile;
  p.history_depth = qos.depth;
  return p;
}

ChannelQos from_profile(const rt::QosProfile& profile) {
  return {profile.reliability == rt::Reliability::kReliable,
          profile.durability == rt::Durability::kTransientLocal, profile.history_depth};
}

std::optional<SchemaText> find_schema(const in::TypeRegistry& registry,
                                      const std::map<std::string, std::string>& idl_files,
                                      const std::string& dds_type_name) {
  const in::StructDef* def = registry.find(dds_type_name);
  if (def == nullptr) return std::nullopt;
  const auto it = idl_files.find(def->source);
  if (it == idl_files.end()) return std::nullopt;
  return SchemaText{def->name, "omgidl", it->second};
}

const in::TypeRegistry& embedded_registry() {
  static const in::TypeRegistry registry = [] {
    in::TypeRegistry r;
    r.add_idl_bundle(rt::registered_idl());
    return r;
  }();
  return registry;
}

std::string split_path(const std::string& path, unsigned index) {
  const std::string ext = ".mcap";
  std::string stem = path;
  if (stem.size() > ext.size() && stem.compare(stem.size() - ext.size(), ext.size(), ext) == 0) {
    stem.resize(stem.size() - ext.size());
  }
  return stem + "_" + std::to_string(index) + ext;
}

uint64_t wall_now_ns() {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                   std::chrono::system_clock::now().time_since_epoch())
                                   .count());
}

}  // namespace hyfcq::cli::record
