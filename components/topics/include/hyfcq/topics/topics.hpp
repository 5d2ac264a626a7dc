#pragma once
/// @file hyfcq's table of topics: logical name -> DDS name, type and QoS, registered with the
/// runtime's topic registry (hyfcq/runtime/topic_registry.hpp).
///
/// Components refer to topics only through the constants below (never by string literals).
/// DDS names follow ROS 2's mapping: topic "rt/<name>", type "<pkg>::msg::dds_::<Name>_", so
/// ROS 2 tools can read them; PX4 topics use PX4's exact names (fmu/in/..., fmu/out/...).
#include <string>
#include <string_view>

#include "hyfcq/runtime/topic_registry.hpp"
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

namespace hyfcq::topics {

using runtime::Topic;
using runtime::TopicInfo;

/// DDS topic name for a logical project topic ("odometry" -> "rt/hyfcq/odometry").
std::string project_dds_name(std::string_view logical);

/// Registers the table below (and the IDL of every hyfcq, PX4 and Foxglove type) with the
/// runtime's topic registry. Loading this library does it; calling it again changes nothing.
void register_topics();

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

// VIO odometry (world ENU / body FLU) that the bridge forwards to PX4's external vision input.
HYFCQ_TOPIC_DECL(kVioOdometry, m::Odometry)
// PX4 v1.14 subscribes fmu/in/vehicle_visual_odometry (dds_topics.yaml): EKF2 external vision.
HYFCQ_TOPIC_DECL(kPx4VisualOdometry, px4::VehicleOdometry)

#undef HYFCQ_TOPIC_DECL

}  // namespace hyfcq::topics

namespace hyfcq::runtime {
/// Component code written before the runtime split names the table `runtime::topics::k...`.
namespace topics = ::hyfcq::topics;
}  // namespace hyfcq::runtime
