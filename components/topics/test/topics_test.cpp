#include "hyfcq/topics/topics.hpp"

#include <gtest/gtest.h>

#include <set>

#include "hyfcq/runtime/participant.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace hyfcq::runtime {
namespace {

template <typename M, typename P>
void expect_type_matches(const Topic<M, P>& topic) {
  P type;
  EXPECT_EQ(topic.info->type_name, type.getName()) << topic.info->name;
}

TEST(TopicTable, NamesAreUniqueAndFollowRos2Mapping) {
  std::set<std::string> logical, dds;
  for (const TopicInfo* t : all_topics()) {
    EXPECT_TRUE(logical.insert(t->name).second) << "duplicate " << t->name;
    EXPECT_TRUE(dds.insert(t->dds_name).second) << "duplicate " << t->dds_name;
    EXPECT_EQ(t->dds_name.rfind("rt/", 0), 0u) << t->dds_name;
    // Foxglove's schemas have no `msg` module: foxglove::dds_::PointCloud_ (-> foxglove::PointCloud).
    const bool foxglove = t->type_name.rfind("foxglove::dds_::", 0) == 0;
    EXPECT_TRUE(foxglove || t->type_name.find("::msg::dds_::") != std::string::npos) << t->type_name;
    EXPECT_EQ(t->type_name.back(), '_');
    EXPECT_FALSE(t->description.empty()) << t->name;
  }
  EXPECT_GE(all_topics().size(), 30u);
}

TEST(TopicTable, TypeNamesMatchGeneratedTypes) {
  using namespace topics;
  expect_type_matches(kGoal);
  expect_type_matches(kMissionStatus);
  expect_type_matches(kPlanRequest);
  expect_type_matches(kTrajectory);
  expect_type_matches(kPlannerStatus);
  expect_type_matches(kMap);
  expect_type_matches(kObstacleCloud);
  expect_type_matches(kDepthPoints);
  expect_type_matches(kOdometry);
  expect_type_matches(kImu);
  expect_type_matches(kAutopilotState);
  expect_type_matches(kGroundSetpoint);
  expect_type_matches(kAerialSetpoint);
  expect_type_matches(kGroundCommand);
  expect_type_matches(kAerialCommand);
  expect_type_matches(kActiveTracker);
  expect_type_matches(kMorphCommand);
  expect_type_matches(kMorphState);
  expect_type_matches(kServoCommand);
  expect_type_matches(kBridgeStatus);
  expect_type_matches(kSimStatus);
  expect_type_matches(kComponentStatus);
  expect_type_matches(kPing);
  expect_type_matches(kPong);
  expect_type_matches(kPx4OffboardControlMode);
  expect_type_matches(kPx4RatesSetpoint);
  expect_type_matches(kPx4VehicleCommand);
  expect_type_matches(kPx4Odometry);
  expect_type_matches(kPx4Status);
  expect_type_matches(kPx4SensorCombined);
  expect_type_matches(kFoxgloveScene);
  expect_type_matches(kFoxgloveMapCloud);
  expect_type_matches(kFoxglovePose);
  expect_type_matches(kFoxgloveTf);
}

TEST(TopicTable, Px4TopicsUsePx4NamesAndBestEffort) {
  const TopicInfo* odom = find_topic("fmu/out/vehicle_odometry");
  ASSERT_NE(odom, nullptr);
  EXPECT_EQ(odom->dds_name, "rt/fmu/out/vehicle_odometry");
  EXPECT_EQ(odom->type_name, "px4_msgs::msg::dds_::VehicleOdometry_");
  EXPECT_EQ(odom->qos.reliability, Reliability::kBestEffort);
  const TopicInfo* rates = find_topic("/fmu/in/vehicle_rates_setpoint");
  ASSERT_NE(rates, nullptr);
  EXPECT_EQ(rates->qos.reliability, Reliability::kBestEffort);
}

TEST(TopicTable, FindByLogicalOrDdsName) {
  EXPECT_EQ(find_topic("odometry"), find_topic("rt/hyfcq/odometry"));
  EXPECT_EQ(find_topic("odometry"), find_topic("hyfcq/odometry"));
  EXPECT_EQ(find_topic("no_such_topic"), nullptr);
  EXPECT_EQ(find_topic("odometry")->type_name, "hyfcq_msgs::msg::dds_::Odometry_");
}

TEST(ParticipantQos, LocalhostOnlyByDefault) {
  const auto qos = make_localhost_participant_qos("t", TransportConfig{});
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 2u);
  bool saw_udp = false, saw_shm = false;
  for (const auto& d : qos.transport().user_transports) {
    EXPECT_GE(d->maxInitialPeersRange, 16u);
    if (auto shm = std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(d)) {
      saw_shm = true;
      // The port health check is what TransportConfig says, and no longer than the restart
      // back-off of deploy/faults (2 s): a restarted process must hear the others at once.
      EXPECT_EQ(shm->healthy_check_timeout_ms(), TransportConfig{}.shm_healthy_check_timeout_ms);
      EXPECT_LE(shm->healthy_check_timeout_ms(), 2000u);
      EXPECT_EQ(shm->port_queue_capacity(), TransportConfig{}.shm_port_queue_capacity);
    }
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(d)) {
      saw_udp = true;
      ASSERT_EQ(udp->interfaceWhiteList.size(), 1u);
      EXPECT_EQ(udp->interfaceWhiteList[0], "127.0.0.1");
    }
  }
  EXPECT_TRUE(saw_udp);
  EXPECT_TRUE(saw_shm);
  const auto& builtin = qos.wire_protocol().builtin;
  EXPECT_TRUE(builtin.metatrafficMulticastLocatorList.empty());
  EXPECT_TRUE(qos.wire_protocol().default_multicast_locator_list.empty());
  ASSERT_EQ(builtin.initialPeersList.size(), 1u);
  for (const auto& loc : builtin.initialPeersList) {
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(loc), "127.0.0.1");
  }
  for (const auto& loc : builtin.metatrafficUnicastLocatorList) {
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(loc), "127.0.0.1");
  }
}

TEST(ParticipantQos, DomainIdFromEnvironment) {
  setenv("HYFCQ_DOMAIN_ID", "42", 1);
  EXPECT_EQ(resolve_domain_id(-1), 42);
  EXPECT_EQ(resolve_domain_id(3), 3);
  setenv("HYFCQ_DOMAIN_ID", "abc", 1);
  EXPECT_THROW(resolve_domain_id(-1), std::invalid_argument);
  unsetenv("HYFCQ_DOMAIN_ID");
  EXPECT_EQ(resolve_domain_id(-1), 0);
  EXPECT_THROW(resolve_domain_id(500), std::invalid_argument);
}

TEST(Topics, CommandCategory) {
  for (const char* t : {"goal", "rt/hyfcq/trajectory", "ground_setpoint", "aerial_command", "servo_command",
                        "fmu/in/vehicle_command", "rt/fmu/in/offboard_control_mode", "/fmu/in/anything_new"}) {
    EXPECT_TRUE(is_command_topic(t)) << t;
  }
  for (const char* t : {"odometry", "map", "mission_status", "rt/fmu/out/vehicle_status", "viz/scene", "rt/other"}) {
    EXPECT_FALSE(is_command_topic(t)) << t;
  }
}

}  // namespace
}  // namespace hyfcq::runtime
