#pragma once
/// @file Pure helpers of `hyfcq record` / `hyfcq replay` (no DDS): topic selection, channel QoS
/// metadata, MCAP schema lookup from the embedded IDL, split-file names.
#include <cstdint>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "hyfcq/runtime/qos.hpp"

namespace hyfcq::introspection {
class TypeRegistry;
}

namespace hyfcq::cli::record {

/// Which topics a recording takes: listed names (logical or DDS, with or without "rt/"), or
/// every topic with `all`, minus the DDS names matching `exclude` (ECMAScript, regex_search).
class TopicSelection {
 public:
  /// @throws std::invalid_argument for a bad regular expression (message names it).
  TopicSelection(std::vector<std::string> topics, bool all, const std::string& exclude);
  /// True if the DDS topic `dds_name` is recorded.
  bool matches(const std::string& dds_name) const;
  /// DDS names of the topic-table entries the selection takes (subscribed before discovery).
  std::vector<std::string> table_topics() const;
  bool all() const { return all_; }

 private:
  std::vector<std::string> wanted_;  ///< DDS-name candidates of the listed topics
  bool all_{false};
  bool has_exclude_{false};
  std::regex exclude_;
};

/// The QoS of a recorded channel, as stored in its metadata.
struct ChannelQos {
  bool reliable{true};
  bool transient_local{false};
  int32_t depth{10};
};

/// `{reliability: reliable, durability: volatile, depth: 10}` (YAML flow map).
std::string format_qos(const ChannelQos& qos);
/// Inverse of format_qos; missing keys keep their defaults.
/// @throws std::runtime_error naming the text when it is not such a map.
ChannelQos parse_qos(const std::string& text);
/// ChannelQos -> a topic-table QosProfile (deadline/liveliness off).
runtime::QosProfile to_profile(const ChannelQos& qos);
/// A topic-table QosProfile's reliability, durability and depth.
ChannelQos from_profile(const runtime::QosProfile& profile);

/// An MCAP schema for a DDS type.
struct SchemaText {
  std::string name;      ///< scoped IDL name, e.g. "hyfcq_msgs::msg::Ping"
  std::string encoding;  ///< "omgidl"
  std::string data;      ///< self-contained IDL text of the file that defines the type
};

/// Looks the DDS type name ("pkg::msg::dds_::T_", or a plain scoped name) up in `registry`
/// and returns its schema, the IDL text coming from `idl_files` (file name -> flattened text,
/// i.e. runtime::registered_idl()). nullopt for types no registered table defines.
std::optional<SchemaText> find_schema(const introspection::TypeRegistry& registry,
                                      const std::map<std::string, std::string>& idl_files,
                                      const std::string& dds_type_name);

/// The registry of every registered IDL file (built once, on first use).
const introspection::TypeRegistry& embedded_registry();

/// Name of split part `index`: "run.mcap" -> "run_3.mcap" ("run" -> "run_3.mcap").
std::string split_path(const std::string& path, unsigned index);

/// Nanoseconds of wall-clock time (CLOCK_REALTIME).
uint64_t wall_now_ns();

}  // namespace hyfcq::cli::record
