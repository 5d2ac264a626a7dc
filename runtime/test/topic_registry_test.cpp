// The topic registry on a table of this test's own (the runtime defines no topic).
#include "hyfcq/runtime/topic_registry.hpp"

#include <gtest/gtest.h>

namespace hyfcq::runtime {
namespace {

const TopicInfo kState{"state", "rt/robot/state", dds_type_name("robot_msgs", "State"), qos::sensor(), "state"};
const TopicInfo kDrive{"drive", "rt/robot/drive", dds_type_name("robot_msgs", "Drive"), qos::command(), "drive"};
const std::map<std::string, std::string> kIdl = {{"robot_msgs/robot.idl", "module robot_msgs {};"}};

TopicTable robot_table() {
  TopicTable t;
  t.topics = {&kState, &kDrive};
  t.command_topics = {&kDrive};
  t.command_prefixes = {"motors/in/"};
  t.idl_files = &kIdl;
  return t;
}

TEST(TopicRegistry, LooksUpRegisteredTopicsByLogicalAndDdsName) {
  register_topic_table(robot_table());
  register_topic_table(robot_table());  // a second registration adds nothing
  ASSERT_EQ(all_topics().size(), 2u);
  EXPECT_EQ(find_topic("state"), &kState);
  EXPECT_EQ(find_topic("rt/robot/state"), &kState);
  EXPECT_EQ(find_topic("robot/state"), &kState);
  EXPECT_EQ(find_topic("/robot/drive"), &kDrive);
  EXPECT_EQ(find_topic("odometry"), nullptr);
  EXPECT_EQ(kState.type_name, "robot_msgs::msg::dds_::State_");
  EXPECT_EQ(registered_idl().count("robot_msgs/robot.idl"), 1u);
}

TEST(TopicRegistry, CommandTopicsAndPrefixes) {
  register_topic_table(robot_table());
  EXPECT_TRUE(is_command_topic("drive"));
  EXPECT_TRUE(is_command_topic("rt/robot/drive"));
  EXPECT_TRUE(is_command_topic("motors/in/anything"));
  EXPECT_TRUE(is_command_topic("/rt/motors/in/anything"));
  EXPECT_FALSE(is_command_topic("state"));
  EXPECT_FALSE(is_command_topic("rt/motors/out/anything"));
  EXPECT_FALSE(is_command_topic("unknown"));
}

}  // namespace
}  // namespace hyfcq::runtime
