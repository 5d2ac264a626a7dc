#pragma once
/// @file The topic registry: what the runtime knows about topics, none of which it defines.
///
/// An application registers its topic table (logical name -> DDS name, type and QoS), which of
/// its topics command the vehicle, and the IDL text of its types, before it uses the runtime
/// (hyfcq's table: components/topics). The container, the CLI verbs (topic, record, replay,
/// bag, security) and the recorder look topics and schemas up here.
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "hyfcq/runtime/qos.hpp"

namespace hyfcq::runtime {

/// Untyped description of a topic (what the CLI and the recorder see).
struct TopicInfo {
  std::string name;         ///< logical name used in configs and the CLI, e.g. "odometry"
  std::string dds_name;     ///< DDS topic name, e.g. "rt/hyfcq/odometry"
  std::string type_name;    ///< DDS type name, e.g. "hyfcq_msgs::msg::dds_::Odometry_"
  QosProfile qos;
  std::string description;
};

/// A typed handle on a table entry: binds the message class and its generated TopicDataType
/// (the type support endpoints are made with).
template <typename MsgT, typename PubSubT>
struct Topic {
  using Message = MsgT;
  using PubSubType = PubSubT;
  const TopicInfo* info;
};

/// DDS type name of a generated type; the ROS 2 mapping "<pkg>::msg::dds_::<Type>_".
std::string dds_type_name(std::string_view package, std::string_view type);

/// What an application registers: entries and maps must live as long as the process.
struct TopicTable {
  /// Every topic of the table.
  std::vector<const TopicInfo*> topics;
  /// Topics that command or set the vehicle's motion: `replay` leaves them out unless asked.
  std::vector<const TopicInfo*> command_topics;
  /// Bare DDS-name prefixes (after "rt/") of command topics, in the table or not ("fmu/in/").
  std::vector<std::string> command_prefixes;
  /// IDL file name -> self-contained IDL text of the table's types (schemas for the recorder,
  /// decoding for `topic echo/pub`); nullptr if none.
  const std::map<std::string, std::string>* idl_files{nullptr};
};

/// Adds `table` to the registry; registering the same table again changes nothing. Register
/// before any lookup (at load time or first thing in main); lookups do not lock.
void register_topic_table(const TopicTable& table);

/// Every registered topic, in registration order.
const std::vector<const TopicInfo*>& all_topics();
/// Finds a topic by logical or DDS name (with or without the leading "rt/"); nullptr if none.
const TopicInfo* find_topic(std::string_view name);
/// True for registered command topics and names under a registered command prefix.
bool is_command_topic(std::string_view name);
/// The IDL files of every registered table (file name -> self-contained text).
const std::map<std::string, std::string>& registered_idl();

}  // namespace hyfcq::runtime
