#pragma once
/// @file The one table of topics: logical name -> DDS name, type and QoS.
///
/// Components refer to topics only through the constants below (never by string literals).
/// DDS names follow ROS 2's mapping: topic "rt/<name>", type "<pkg>::msg::dds_::<Name>_", so
/// ROS 2 tools can read them; PX4 topics use PX4's exact names (fmu/in/..., fmu/out/...).
#include <string>
#include <string_view>
#include <vector>

#include "hyfcq/runtime/qos.hpp"
#include "hyfcq_msgs/commonPubSubTypes.h"
#include "hyfcq_msgs/controlPubSubTypes.h"
#include "hyfcq_msgs/diagnosticsPubSubTypes.h"
#include "hyfcq_msgs/hardwarePubSubTypes.h"
#include "hyfcq_msgs/mapPubSubTypes.h"
#include "hyfcq_msgs/missionPubSubTypes.h"
#include "hyfcq_msgs/planningPubSubTypes.h"
#include "hyfcq_msgs/sensingPubSubTypes.h"
#include "hyfcq_msgs/simPubSubTypes.h"
#include "hyfcq_msgs/statePubSubTypes.h"
#include "px4_msgs/px4PubSubTypes.h"
#include "foxglove/foxglovePubSubTypes.h"

namespace hyfcq::runtime {

/// Untyped description of a topic (what the CLI and the recorder see).
struct TopicInfo {
  std::string name;         ///< logical name used in configs and the CLI, e.g. "odometry"
  std::string dds_name;     ///< DDS topic name, e.g. "rt/hyfcq/odometry"
  std::string type_name;    ///< DDS type name, e.g. "hyfcq_msgs::msg::dds_::Odometry_"
  QosProfile qos;
  std::string description;
};

/// A typed handle on a table entry: binds the message class and its generated TopicDataType.
template <typename MsgT, typename PubSubT>
struct Topic {
  using Message = MsgT;
  using PubSubType = PubSubT;
  const TopicInfo* info;
};

/// DDS topic name for a logical project topic ("odometry" -> "rt/hyfcq/odometry").
std::string project_dds_name(std::string_view logical);
/// DDS type name of a generated type; the ROS 2 mapping (checked by the topic-table test).
std::string dds_type_name(std::string_view package, std::string_view type);

/// Every topic of the system.
const std::vector<const TopicInfo*>& all_topics();
/// Finds a topic by logical or DDS name (with or without the leading "rt/"); nullptr if none.
const TopicInfo* find_topic(std::string_view name);
/// True for topics that command or set the vehicle's motion (goals, plans, setpoints, actuator
/// and servo commands, every PX4 input fmu/in/*): `hyfcq replay` leaves them out unless asked.
bool is_command_topic(std::string_view name);

namespace topics {
namespace m = hyfcq_msgs::msg;
namespace px4 = px4_msgs::msg;

#define HYFCQ_TOPIC_DECL(ident, Msg) \
  extern const TopicInfo ident##_info; \
  inline const Topic<Msg, Msg##PubSubType> ident{&ident##_info};

// Mission and planning
HYFCQ_TOPIC_DECL(kGoal, m::Goal)
HYFCQ_TOPIC_DECL(kMissionStatus, m::MissionStatus)
HYFCQ_TOPIC_DECL(kPlanRequest, m::PlanRequest)
HYFCQ_TOPIC_DECL(kTrajectory, m::Trajectory)
HYFCQ_TOPIC_DECL(kPlannerStatus, m::PlannerStatus)
// Map and sensing
HYFCQ_TOPIC_DECL(kMap, m::OccupancyMap)
HYFCQ_TOPIC_DECL(kObstacleCloud, m::PointCloud)
HYFCQ_TOPIC_DECL(kDepthPoints, m::PointCloud)
// State
HYFCQ_TOPIC_DECL(kOdometry, m::Odometry)
HYFCQ_TOPIC_DECL(kImu, m::Imu)
HYFCQ_TOPIC_DECL(kAutopilotState, m::AutopilotState)
// Control
HYFCQ_TOPIC_DECL(kGroundSetpoint, m::GroundSetpoint)
HYFCQ_TOPIC_DECL(kAerialSetpoint, m::AerialSetpoint)
HYFCQ_TOPIC_DECL(kGroundCommand, m::ActuatorCommand)
HYFCQ_TOPIC_DECL(kAerialCommand, m::ActuatorCommand)
HYFCQ_TOPIC_DECL(kActiveTracker, m::ActiveTracker)
// Hardware
HYFCQ_TOPIC_DECL(kMorphCommand, m::MorphCommand)
HYFCQ_TOPIC_DECL(kMorphState, m::MorphState)
HYFCQ_TOPIC_DECL(kServoCommand, m::ServoCommand)
HYFCQ_TOPIC_DECL(kBridgeStatus, m::BridgeStatus)
// Simulation and diagnostics
HYFCQ_TOPIC_DECL(kSimStatus, m::SimStatus)
HYFCQ_TOPIC_DECL(kComponentStatus, m::ComponentStatus)
HYFCQ_TOPIC_DECL(kPing, m::Ping)
HYFCQ_TOPIC_DECL(kPong, m::Ping)
// PX4 v1.14 uXRCE-DDS interface
HYFCQ_TOPIC_DECL(kPx4OffboardControlMode, px4::OffboardControlMode)
HYFCQ_TOPIC_DECL(kPx4RatesSetpoint, px4::VehicleRatesSetpoint)
HYFCQ_TOPIC_DECL(kPx4VehicleCommand, px4::VehicleCommand)
HYFCQ_TOPIC_DECL(kPx4Odometry, px4::VehicleOdometry)
HYFCQ_TOPIC_DECL(kPx4Status, px4::VehicleStatus)
HYFCQ_TOPIC_DECL(kPx4SensorCombined, px4::SensorCombined)
// Foxglove visualization (viz component). Types are Foxglove's own schemas: DDS type names
// "foxglove::dds_::T_" (no "msg" module), MCAP schema names "foxglove::T".
namespace fg = ::foxglove;
HYFCQ_TOPIC_DECL(kFoxgloveScene, fg::SceneUpdate)
HYFCQ_TOPIC_DECL(kFoxgloveMapCloud, fg::PointCloud)
HYFCQ_TOPIC_DECL(kFoxglovePose, fg::PoseInFrame)
HYFCQ_TOPIC_DECL(kFoxgloveTf, fg::FrameTransform)

#undef HYFCQ_TOPIC_DECL
}  // namespace topics

}  // namespace hyfcq::runtime
