#include "hyfcq/runtime/topic_registry.hpp"

#include <algorithm>
#include <mutex>
#include <sstream>

namespace hyfcq::runtime {

std::string dds_type_name(std::string_view package, std::string_view type) {
  return std::string(package) + "::msg::dds_::" + std::string(type) + "_";
}

std::string QosProfile::describe() const {
  std::ostringstream out;
  out << (reliability == Reliability::kReliable ? "reliable" : "best_effort") << ", "
      << (durability == Durability::kTransientLocal ? "transient_local" : "volatile")
      << ", depth " << history_depth;
  if (deadline_ns > 0) out << ", deadline " << deadline_ns / 1e6 << " ms";
  if (liveliness_lease_ns > 0) out << ", lease " << liveliness_lease_ns / 1e6 << " ms";
  if (large_data) out << ", large";
  return out.str();
}

namespace {

/// The registered tables, merged.
struct Registry {
  std::mutex mutex;  // registration only
  std::vector<const TopicInfo*> topics;
  std::vector<const TopicInfo*> command_topics;
  std::vector<std::string> command_prefixes;
  std::map<std::string, std::string> idl_files;
};

Registry& registry() {
  static Registry r;
  return r;
}

template <typename T>
void append_new(std::vector<T>& to, const std::vector<T>& from) {
  for (const T& x : from) {
    if (std::find(to.begin(), to.end(), x) == to.end()) to.push_back(x);
  }
}

/// `name` without a leading "/".
std::string_view without_slash(std::string_view name) {
  if (name.substr(0, 1) == "/") name.remove_prefix(1);
  return name;
}

}  // namespace

void register_topic_table(const TopicTable& table) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  append_new(r.topics, table.topics);
  append_new(r.command_topics, table.command_topics);
  append_new(r.command_prefixes, table.command_prefixes);
  if (table.idl_files != nullptr) r.idl_files.insert(table.idl_files->begin(), table.idl_files->end());
}

const std::vector<const TopicInfo*>& all_topics() { return registry().topics; }

const TopicInfo* find_topic(std::string_view name) {
  const std::string_view bare = without_slash(name);
  for (const TopicInfo* t : all_topics()) {
    if (t->name == bare || t->dds_name == bare || t->dds_name == "rt/" + std::string(bare)) {
      return t;
    }
  }
  return nullptr;
}

bool is_command_topic(std::string_view name) {
  const Registry& r = registry();
  const TopicInfo* info = find_topic(name);
  if (info != nullptr &&
      std::find(r.command_topics.begin(), r.command_topics.end(), info) != r.command_topics.end()) {
    return true;
  }
  std::string_view bare = without_slash(name);
  if (bare.substr(0, 3) == "rt/") bare.remove_prefix(3);
  for (const std::string& prefix : r.command_prefixes) {
    if (bare.substr(0, prefix.size()) == prefix) return true;
  }
  return false;
}

const std::map<std::string, std::string>& registered_idl() { return registry().idl_files; }

}  // namespace hyfcq::runtime
