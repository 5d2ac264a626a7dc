// The IDL subset parser on hyfcq's own IDL (the text embedded in hyfcq_msgs).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>

#include "embedded_idl.hpp"
#include "hyfcq/introspection/introspection.hpp"
#include "hyfcq_msgs/control.h"
#include "hyfcq_msgs/hardware.h"
#include "hyfcq_msgs/mission.h"
#include "hyfcq_msgs/planning.h"

namespace hyfcq::introspection {
namespace {

TEST(IdlParser, ParsesEveryEmbeddedFile) {
  const auto& files = hyfcq::idl::embedded_idl();
  ASSERT_FALSE(files.empty());
  for (const auto& [name, text] : files) {
    TypeRegistry alone;
    EXPECT_NO_THROW(alone.add_idl(text, name)) << name;
    EXPECT_GT(alone.size(), 0u) << name;
  }
  TypeRegistry all;
  all.add_idl_bundle(files);  // common.idl is inlined in most files: duplicates are fine
  for (const char* t :
       {"hyfcq_msgs::msg::Vector3", "hyfcq_msgs::msg::Header", "hyfcq_msgs::msg::Odometry",
        "hyfcq_msgs::msg::Trajectory", "hyfcq_msgs::msg::MissionStatus",
        "hyfcq_msgs::msg::ComponentStatus", "hyfcq_msgs::msg::OccupancyMap",
        "hyfcq_msgs::msg::Ping", "px4_msgs::msg::VehicleStatus", "px4_msgs::msg::VehicleOdometry",
        "px4_msgs::msg::SensorCombined"}) {
    EXPECT_TRUE(all.contains(t)) << t;
  }
}

TEST(IdlParser, OdometryLayout) {
  TypeRegistry r;
  r.add_idl_bundle(hyfcq::idl::embedded_idl());
  const StructDef& odom = r.at("hyfcq_msgs::msg::Odometry");
  ASSERT_EQ(odom.fields.size(), 9u);
  EXPECT_EQ(odom.fields[0].name, "header");
  EXPECT_EQ(odom.fields[0].type.kind, TypeSpec::Kind::kStruct);
  EXPECT_EQ(odom.fields[0].type.struct_name, "hyfcq_msgs::msg::Header");
  EXPECT_EQ(odom.fields[5].name, "position_variance_m2");
  EXPECT_EQ(odom.fields[5].type.to_string(), "double[3]");
  EXPECT_EQ(odom.fields[5].comment, "world x, y, z [m^2]; NaN = unknown");
  EXPECT_EQ(odom.fields[8].type.to_string(), "uint8");
  EXPECT_EQ(odom.short_name(), "Odometry");
  EXPECT_EQ(odom.source, "hyfcq_msgs/state.idl");
  const StructDef& traj = r.at("hyfcq_msgs::msg::Trajectory");
  EXPECT_EQ(traj.find_field("control_points_m")->type.to_string(),
            "sequence<hyfcq_msgs::msg::Vector3>");
  EXPECT_EQ(r.at("hyfcq_msgs::msg::ComponentStatus").find_field("counter_names")->type.to_string(),
            "sequence<string>");
}

TEST(IdlParser, MessageCodesAreTheGeneratedConstants) {
  namespace hm = hyfcq_msgs::msg;
  TypeRegistry r;
  r.add_idl_bundle(hyfcq::idl::embedded_idl());
  const std::pair<const char*, std::uint8_t> codes[] = {
      {"TRACKER_NONE", hm::TRACKER_NONE},
      {"TRACKER_GROUND", hm::TRACKER_GROUND},
      {"TRACKER_AERIAL", hm::TRACKER_AERIAL},
      {"MORPH_TARGET_CRAWL", hm::MORPH_TARGET_CRAWL},
      {"MORPH_TARGET_FLY", hm::MORPH_TARGET_FLY},
      {"MORPH_STATE_CRAWL", hm::MORPH_STATE_CRAWL},
      {"MORPH_STATE_MORPHING", hm::MORPH_STATE_MORPHING},
      {"MORPH_STATE_FLY", hm::MORPH_STATE_FLY},
      {"SEGMENT_MODE_GROUND", hm::SEGMENT_MODE_GROUND},
      {"SEGMENT_MODE_AIR", hm::SEGMENT_MODE_AIR},
      {"PLANNER_STATUS_SOLVED", hm::PLANNER_STATUS_SOLVED},
      {"PLANNER_STATUS_REJECTED", hm::PLANNER_STATUS_REJECTED},
      {"COMPONENT_LEVEL_OK", hm::COMPONENT_LEVEL_OK},
      {"COMPONENT_LEVEL_ERROR", hm::COMPONENT_LEVEL_ERROR},
  };
  for (const auto& [name, value] : codes) {
    const std::string scoped = std::string("hyfcq_msgs::msg::") + name;
    EXPECT_EQ(r.find_constant(scoped).value_or(-1), value) << name;
  }
  // Constants are no part of a layout: the coded fields keep their type.
  EXPECT_EQ(r.at("hyfcq_msgs::msg::ActiveTracker").find_field("tracker")->type.to_string(),
            "uint8");
  EXPECT_EQ(r.at("hyfcq_msgs::msg::MorphState").fields.size(), 4u);
}

TEST(IdlParser, LookupByDdsTypeName) {
  TypeRegistry r;
  r.add_idl_bundle(hyfcq::idl::embedded_idl());
  EXPECT_EQ(r.find("hyfcq_msgs::msg::dds_::Odometry_"), r.find("hyfcq_msgs::msg::Odometry"));
  EXPECT_NE(r.find("px4_msgs::msg::dds_::VehicleOdometry_"), nullptr);
  EXPECT_NE(r.find("::hyfcq_msgs::msg::Odometry"), nullptr);
  EXPECT_EQ(r.find("hyfcq_msgs::msg::Odometry_"), nullptr);
  EXPECT_EQ(r.find("Odometry"), nullptr);
  try {
    r.at("some::msg::Odometry");
    FAIL();
  } catch (const UnknownTypeError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean hyfcq_msgs::msg::Odometry"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hyfcq::introspection
