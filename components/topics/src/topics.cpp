#include "hyfcq/topics/topics.hpp"

#include "embedded_idl.hpp"
#include "hyfcq/runtime/clock.hpp"

namespace hyfcq::topics {

using runtime::dds_type_name;
using runtime::QosProfile;
using runtime::kNsPerMs;
namespace qos = runtime::qos;
using runtime::Durability;
using runtime::Reliability;

std::string project_dds_name(std::string_view logical) {
  return "rt/hyfcq/" + std::string(logical);
}

namespace {
TopicInfo project(const char* name, const char* type, QosProfile qos, const char* description) {
  return TopicInfo{name, project_dds_name(name), dds_type_name("hyfcq_msgs", type), qos,
                   description};
}
TopicInfo px4_topic(const char* name, const char* type, QosProfile qos, const char* description) {
  return TopicInfo{name, std::string("rt/") + name, dds_type_name("px4_msgs", type), qos,
                   description};
}
QosProfile large(QosProfile q) {
  q.large_data = true;
  return q;
}
// PX4's uXRCE-DDS writers are BEST_EFFORT + TRANSIENT_LOCAL, its readers BEST_EFFORT +
// VOLATILE. Our endpoints: best effort, volatile (matches both directions).
TopicInfo foxglove_topic(const char* name, const char* type, QosProfile qos, const char* description) {
  return TopicInfo{name, std::string("rt/") + name, std::string("foxglove::dds_::") + type + "_", qos,
                   description};
}
const QosProfile kPx4Qos{Reliability::kBestEffort, Durability::kVolatile, 5, 0, 0, false};
constexpr int64_t kPlannerLeaseNs = 500 * kNsPerMs;  // fault issue: detect a dead planner <= 0.5 s
constexpr int64_t kOdometryDeadlineNs = 100 * kNsPerMs;
}  // namespace

const TopicInfo kGoal_info = project("goal", "Goal", qos::latched(), "navigation goal (world frame)");
const TopicInfo kMissionStatus_info =
    project("mission_status", "MissionStatus", qos::events(5), "mode manager state and reasons");
const TopicInfo kPlanRequest_info =
    project("plan_request", "PlanRequest", qos::events(5), "start state + goal for the planner");
const TopicInfo kTrajectory_info =
    project("trajectory", "Trajectory", qos::latched(kPlannerLeaseNs), "hybrid B-spline trajectory");
const TopicInfo kPlannerStatus_info = project("planner_status", "PlannerStatus",
                                              qos::events(10, kPlannerLeaseNs),
                                              "outcome of each plan request; planner liveliness");
const TopicInfo kMap_info =
    project("map", "OccupancyMap", large(qos::latched()), "versioned OctoMap (binary)");
const TopicInfo kObstacleCloud_info =
    project("obstacle_cloud", "PointCloud", large(qos::latched()), "occupied voxels for viewing");
const TopicInfo kDepthPoints_info =
    project("depth_points", "PointCloud", large(qos::sensor(2)), "depth camera points + pose");
const TopicInfo kOdometry_info = project("odometry", "Odometry", qos::sensor(5, kOdometryDeadlineNs),
                                         "vehicle odometry, ENU/FLU");
const TopicInfo kVioOdometry_info =
    project("vio_odometry", "Odometry", qos::sensor(5, kOdometryDeadlineNs),
            "VIO odometry (world ENU / body FLU) for PX4's external vision input");
const TopicInfo kImu_info = project("imu", "Imu", qos::sensor(10), "IMU, body FLU");
const TopicInfo kAutopilotState_info =
    project("autopilot_state", "AutopilotState", qos::latched(), "PX4 arming/offboard state");
const TopicInfo kGroundSetpoint_info =
    project("ground_setpoint", "GroundSetpoint", qos::command(), "setpoint for the ground tracker");
const TopicInfo kAerialSetpoint_info =
    project("aerial_setpoint", "AerialSetpoint", qos::command(), "setpoint for the aerial tracker");
const TopicInfo kGroundCommand_info =
    project("ground_command", "ActuatorCommand", qos::command(), "ground tracker throttle + rates");
const TopicInfo kAerialCommand_info =
    project("aerial_command", "ActuatorCommand", qos::command(), "aerial tracker throttle + rates");
const TopicInfo kActiveTracker_info =
    project("active_tracker", "ActiveTracker", qos::latched(), "which tracker drives the motors");
const TopicInfo kMorphCommand_info =
    project("morph_command", "MorphCommand", qos::latched(), "requested configuration");
const TopicInfo kMorphState_info =
    project("morph_state", "MorphState", qos::latched(), "crawl / morphing / fly");
const TopicInfo kServoCommand_info =
    project("servo_command", "ServoCommand", qos::latched(), "servo angle to vehicle_sim");
const TopicInfo kBridgeStatus_info =
    project("bridge_status", "BridgeStatus", qos::events(5), "actuator bridge counters");
const TopicInfo kSimStatus_info =
    project("sim_status", "SimStatus", qos::events(10), "vehicle_sim ground truth + collisions");
const TopicInfo kComponentStatus_info =
    project("component_status", "ComponentStatus", qos::events(20), "component health");
const TopicInfo kPing_info = project("ping", "Ping", qos::events(10), "latency benchmark, request");
const TopicInfo kPong_info = project("pong", "Ping", qos::events(10), "latency benchmark, reply");
const TopicInfo kPx4OffboardControlMode_info = px4_topic(
    "fmu/in/offboard_control_mode", "OffboardControlMode", kPx4Qos, "PX4 offboard heartbeat");
const TopicInfo kPx4RatesSetpoint_info = px4_topic(
    "fmu/in/vehicle_rates_setpoint", "VehicleRatesSetpoint", kPx4Qos, "PX4 rates + thrust (FRD)");
const TopicInfo kPx4VehicleCommand_info =
    px4_topic("fmu/in/vehicle_command", "VehicleCommand", kPx4Qos, "PX4 vehicle command");
const TopicInfo kPx4Odometry_info =
    px4_topic("fmu/out/vehicle_odometry", "VehicleOdometry", kPx4Qos, "PX4 odometry (NED/FRD)");
const TopicInfo kPx4Status_info =
    px4_topic("fmu/out/vehicle_status", "VehicleStatus", kPx4Qos, "PX4 vehicle status");
const TopicInfo kPx4SensorCombined_info =
    px4_topic("fmu/out/sensor_combined", "SensorCombined", kPx4Qos, "PX4 IMU (FRD)");
const TopicInfo kPx4VisualOdometry_info =
    px4_topic("fmu/in/vehicle_visual_odometry", "VehicleOdometry", kPx4Qos,
              "PX4 external vision input (EKF2, NED/FRD)");
const TopicInfo kFoxgloveScene_info = foxglove_topic("viz/scene", "SceneUpdate", large(qos::latched()),
                                                     "Foxglove scene: trajectory, obstacles, robot");
const TopicInfo kFoxgloveMapCloud_info = foxglove_topic("viz/map_cloud", "PointCloud", large(qos::latched()),
                                                        "Foxglove point cloud of occupied voxels");
const TopicInfo kFoxglovePose_info =
    foxglove_topic("viz/pose", "PoseInFrame", qos::sensor(5), "Foxglove robot pose in world");
const TopicInfo kFoxgloveTf_info =
    foxglove_topic("viz/tf", "FrameTransform", qos::sensor(5), "Foxglove transform world -> base_link");
namespace {
const std::vector<const TopicInfo*> kTable = {
    &kGoal_info, &kMissionStatus_info, &kPlanRequest_info, &kTrajectory_info,
    &kPlannerStatus_info, &kMap_info, &kObstacleCloud_info, &kDepthPoints_info,
    &kOdometry_info, &kVioOdometry_info, &kImu_info, &kAutopilotState_info, &kGroundSetpoint_info,
    &kAerialSetpoint_info, &kGroundCommand_info, &kAerialCommand_info, &kActiveTracker_info,
    &kMorphCommand_info, &kMorphState_info, &kServoCommand_info, &kBridgeStatus_info,
    &kSimStatus_info, &kComponentStatus_info, &kPing_info, &kPong_info,
    &kPx4OffboardControlMode_info, &kPx4RatesSetpoint_info, &kPx4VehicleCommand_info,
    &kPx4Odometry_info, &kPx4Status_info, &kPx4SensorCombined_info,
    &kPx4VisualOdometry_info,
    &kFoxgloveScene_info, &kFoxgloveMapCloud_info, &kFoxglovePose_info, &kFoxgloveTf_info};
// What makes the vehicle move when it arrives: mission input, plans, setpoints, commands.
const std::vector<const TopicInfo*> kCommands = {
    &kGoal_info, &kPlanRequest_info, &kTrajectory_info, &kGroundSetpoint_info,
    &kAerialSetpoint_info, &kGroundCommand_info, &kAerialCommand_info, &kActiveTracker_info,
    &kMorphCommand_info, &kServoCommand_info};
}  // namespace

void register_topics() {
  runtime::TopicTable table;
  table.topics = kTable;
  table.command_topics = kCommands;
  table.command_prefixes = {"fmu/in/"};  // every PX4 input, in the table or not
  table.idl_files = &hyfcq::idl::embedded_idl();
  runtime::register_topic_table(table);
}

namespace {
// Loading the library registers the table (defined after every entry of this file).
[[maybe_unused]] const bool kRegistered = (register_topics(), true);
}  // namespace

}  // namespace hyfcq::topics
