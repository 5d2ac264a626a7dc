// The codec against the code fastddsgen generates: bytes written by the generated
// PubSubType::serialize must decode to the values put in, and bytes the codec encodes must
// deserialize with the generated PubSubType to the values asked for. Fast DDS headers are used
// here only, to get the generated serializer; the library itself has none.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "embedded_idl.hpp"
#include "hyfcq/introspection/introspection.hpp"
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
#include "introspection_edgePubSubTypes.h"
#include "px4_msgs/px4PubSubTypes.h"

namespace hyfcq::introspection {
namespace {

using Bytes = std::vector<std::uint8_t>;
namespace hm = hyfcq_msgs::msg;
namespace px = px4_msgs::msg;

const TypeRegistry& registry() {
  static const TypeRegistry r = [] {
    TypeRegistry reg;
    reg.add_idl_bundle(hyfcq::idl::embedded_idl());
    std::ifstream in(HYFCQ_INTROSPECTION_EDGE_IDL);
    std::stringstream text;
    text << in.rdbuf();
    reg.add_idl(text.str(), "introspection_edge.idl");
    return reg;
  }();
  return r;
}

/// Serializes with the generated type support; the result includes the encapsulation header.
template <class PubSub, class T>
Bytes serialize_generated(T& sample) {
  PubSub support;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      support.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(support.serialize(&sample, &payload));
  return Bytes(payload.data, payload.data + payload.length);
}

/// Deserializes with the generated type support.
template <class PubSub, class T>
T deserialize_generated(const Bytes& bytes) {
  PubSub support;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  T out;
  EXPECT_TRUE(support.deserialize(&payload, &out));
  return out;
}

template <class PubSub>
std::string dds_name() {
  PubSub support;
  return support.getName();
}

/// decode(bytes) then encode must give the same bytes; every truncation must throw.
template <class PubSub>
Value check_bytes(const Bytes& bytes) {
  const std::string name = dds_name<PubSub>();
  const Value v = decode(registry(), name, bytes);
  EXPECT_EQ(encode(registry(), v), bytes) << name;
  // Through YAML text and back as well.
  const Value again = from_yaml(registry(), name, YAML::Load(to_yaml(v)));
  EXPECT_EQ(encode(registry(), again), bytes) << name << "\n" << to_yaml(v);
  for (std::size_t len = 0; len < bytes.size(); ++len) {
    EXPECT_THROW(decode(registry(), name, bytes.data(), len), DecodeError)
        << name << " truncated to " << len << " bytes";
  }
  return v;
}

/// Random byte corruption: decode either succeeds (and the result re-encodes) or throws
/// DecodeError; nothing else, no crash (run under ASan too).
template <class PubSub>
void fuzz(const Bytes& bytes) {
  const std::string name = dds_name<PubSub>();
  std::mt19937 rng{42};
  int failures = 0;
  for (int iter = 0; iter < 400; ++iter) {
    Bytes b = bytes;
    const int changes = 1 + iter % 4;
    for (int k = 0; k < changes; ++k) {
      b[4 + rng() % (b.size() - 4)] = static_cast<std::uint8_t>(rng());
    }
    try {
      const Value v = decode(registry(), name, b);
      EXPECT_NO_THROW(encode(registry(), v)) << name;
    } catch (const DecodeError&) {
      ++failures;
    }
  }
  SCOPED_TRACE(name + ": " + std::to_string(failures) + " of 400 corruptions rejected");
}

TEST(GeneratedRoundTrip, DdsTypeNamesOfGeneratedCodeResolve) {
  EXPECT_EQ(dds_name<hm::OdometryPubSubType>(), "hyfcq_msgs::msg::dds_::Odometry_");
  EXPECT_EQ(registry().at(dds_name<hm::OdometryPubSubType>()).name, "hyfcq_msgs::msg::Odometry");
  EXPECT_EQ(registry().at(dds_name<px::VehicleStatusPubSubType>()).name,
            "px4_msgs::msg::VehicleStatus");
}

/// Default-constructed generated sample == default_value, and decode/encode are exact.
template <class PubSub, class T>
void check_default() {
  T sample;
  const Bytes bytes = serialize_generated<PubSub>(sample);
  const std::string name = dds_name<PubSub>();
  SCOPED_TRACE(name);
  EXPECT_EQ(encode(registry(), default_value(registry(), name)), bytes);
  check_bytes<PubSub>(bytes);
}

TEST(GeneratedRoundTrip, EveryProjectTypeAtDefaults) {
  check_default<hm::Vector3PubSubType, hm::Vector3>();
  check_default<hm::QuaternionPubSubType, hm::Quaternion>();
  check_default<hm::HeaderPubSubType, hm::Header>();
  check_default<hm::OdometryPubSubType, hm::Odometry>();
  check_default<hm::ImuPubSubType, hm::Imu>();
  check_default<hm::AutopilotStatePubSubType, hm::AutopilotState>();
  check_default<hm::PointCloudPubSubType, hm::PointCloud>();
  check_default<hm::OccupancyMapPubSubType, hm::OccupancyMap>();
  check_default<hm::PlanRequestPubSubType, hm::PlanRequest>();
  check_default<hm::TrajectoryPubSubType, hm::Trajectory>();
  check_default<hm::PlannerStatusPubSubType, hm::PlannerStatus>();
  check_default<hm::GroundSetpointPubSubType, hm::GroundSetpoint>();
  check_default<hm::AerialSetpointPubSubType, hm::AerialSetpoint>();
  check_default<hm::ActuatorCommandPubSubType, hm::ActuatorCommand>();
  check_default<hm::ActiveTrackerPubSubType, hm::ActiveTracker>();
  check_default<hm::MorphCommandPubSubType, hm::MorphCommand>();
  check_default<hm::MorphStatePubSubType, hm::MorphState>();
  check_default<hm::ServoCommandPubSubType, hm::ServoCommand>();
  check_default<hm::BridgeStatusPubSubType, hm::BridgeStatus>();
  check_default<hm::GoalPubSubType, hm::Goal>();
  check_default<hm::MissionStatusPubSubType, hm::MissionStatus>();
  check_default<hm::ComponentStatusPubSubType, hm::ComponentStatus>();
  check_default<hm::SimStatusPubSubType, hm::SimStatus>();
  check_default<hm::PingPubSubType, hm::Ping>();
  check_default<px::VehicleOdometryPubSubType, px::VehicleOdometry>();
  check_default<px::VehicleRatesSetpointPubSubType, px::VehicleRatesSetpoint>();
  check_default<px::OffboardControlModePubSubType, px::OffboardControlMode>();
  check_default<px::VehicleCommandPubSubType, px::VehicleCommand>();
  check_default<px::VehicleStatusPubSubType, px::VehicleStatus>();
  check_default<px::SensorCombinedPubSubType, px::SensorCombined>();
  check_default<edge::SmallPubSubType, edge::Small>();
  check_default<edge::MixedPubSubType, edge::Mixed>();
  check_default<edge::inner::UsesOuterPubSubType, edge::inner::UsesOuter>();
  // Every struct of the registry is covered above (30 project + 3 edge types).
  EXPECT_EQ(registry().size(), 56u);
}

hm::Odometry make_odometry() {
  hm::Odometry o;
  o.header().stamp_ns(-1234567890123456789LL);
  o.header().seq(42);
  o.header().frame_id("world");
  o.position_m().x(1.5);
  o.position_m().y(-2.25);
  o.position_m().z(3.125);
  o.orientation().w(0.5);
  o.orientation().x(-0.5);
  o.orientation().y(0.25);
  o.orientation().z(0.1);
  o.velocity_mps().x(0.3);
  o.velocity_mps().y(1e-300);
  o.velocity_mps().z(-7e12);
  o.angular_velocity_radps().x(11.0);
  o.angular_velocity_radps().y(12.0);
  o.angular_velocity_radps().z(13.0);
  o.position_variance_m2({0.01, 0.02, 0.03});
  o.orientation_variance_rad2({std::numeric_limits<double>::quiet_NaN(), 0.5, 0.6});
  o.velocity_variance_m2ps2({-1.0, std::numeric_limits<double>::infinity(), 3.0});
  o.reset_counter(200);
  return o;
}

TEST(GeneratedRoundTrip, OdometryDecodesEveryValue) {
  hm::Odometry o = make_odometry();
  const Bytes bytes = serialize_generated<hm::OdometryPubSubType>(o);
  const Value v = check_bytes<hm::OdometryPubSubType>(bytes);
  EXPECT_EQ(v.type_name(), "hyfcq_msgs::msg::Odometry");
  EXPECT_EQ(v["header"]["stamp_ns"].as_int64(), -1234567890123456789LL);
  EXPECT_EQ(v["header"]["seq"].as_uint64(), 42u);
  EXPECT_EQ(v["header"]["frame_id"].as_string(), "world");
  EXPECT_EQ(v["position_m"]["x"].as_double(), 1.5);
  EXPECT_EQ(v["position_m"]["y"].as_double(), -2.25);
  EXPECT_EQ(v["position_m"]["z"].as_double(), 3.125);
  EXPECT_EQ(v["orientation"]["w"].as_double(), 0.5);
  EXPECT_EQ(v["orientation"]["x"].as_double(), -0.5);
  EXPECT_EQ(v["orientation"]["y"].as_double(), 0.25);
  EXPECT_EQ(v["orientation"]["z"].as_double(), 0.1);
  EXPECT_EQ(v["velocity_mps"]["x"].as_double(), 0.3);
  EXPECT_EQ(v["velocity_mps"]["y"].as_double(), 1e-300);
  EXPECT_EQ(v["velocity_mps"]["z"].as_double(), -7e12);
  EXPECT_EQ(v["angular_velocity_radps"]["x"].as_double(), 11.0);
  EXPECT_EQ(v["angular_velocity_radps"]["y"].as_double(), 12.0);
  EXPECT_EQ(v["angular_velocity_radps"]["z"].as_double(), 13.0);
  const Value& pv = v["position_variance_m2"];
  ASSERT_EQ(pv.kind(), Value::Kind::kArray);
  ASSERT_EQ(pv.size(), 3u);
  EXPECT_EQ(pv.at(0).as_double(), 0.01);
  EXPECT_EQ(pv.at(1).as_double(), 0.02);
  EXPECT_EQ(pv.at(2).as_double(), 0.03);
  EXPECT_TRUE(std::isnan(v["orientation_variance_rad2"].at(0).as_double()));
  EXPECT_EQ(v["orientation_variance_rad2"].at(2).as_double(), 0.6);
  EXPECT_TRUE(std::isinf(v["velocity_variance_m2ps2"].at(1).as_double()));
  EXPECT_EQ(v["velocity_variance_m2ps2"].at(0).as_double(), -1.0);
  EXPECT_EQ(v["reset_counter"].as_uint64(), 200u);
  EXPECT_EQ(v["reset_counter"].primitive(), Primitive::kUint8);
}

TEST(GeneratedRoundTrip, OdometryFromYamlDeserializesWithGeneratedCode) {
  const YAML::Node fields = YAML::Load(R"(
header: {stamp_ns: -5, seq: 4294967295, frame_id: "odom frame"}
position_m: {x: 1.5, y: -2.0}
orientation: {w: 1}
position_variance_m2: [0.1, 0.2, 0.3]
velocity_variance_m2ps2: [.nan, .inf, -.inf]
reset_counter: 0xff
)");
  const Bytes bytes = encode(registry(), "hyfcq_msgs::msg::dds_::Odometry_", fields);
  const auto o = deserialize_generated<hm::OdometryPubSubType, hm::Odometry>(bytes);
  EXPECT_EQ(o.header().stamp_ns(), -5);
  EXPECT_EQ(o.header().seq(), 4294967295u);
  EXPECT_EQ(o.header().frame_id(), "odom frame");
  EXPECT_EQ(o.position_m().x(), 1.5);
  EXPECT_EQ(o.position_m().y(), -2.0);
  EXPECT_EQ(o.position_m().z(), 0.0);  // not given: default
  EXPECT_EQ(o.orientation().w(), 1.0);
  EXPECT_EQ(o.orientation().x(), 0.0);
  EXPECT_EQ(o.velocity_mps().z(), 0.0);
  EXPECT_EQ(o.position_variance_m2(), (std::array<double, 3>{0.1, 0.2, 0.3}));
  EXPECT_EQ(o.orientation_variance_rad2(), (std::array<double, 3>{0.0, 0.0, 0.0}));
  EXPECT_TRUE(std::isnan(o.velocity_variance_m2ps2()[0]));
  EXPECT_EQ(o.velocity_variance_m2ps2()[1], std::numeric_limits<double>::infinity());
  EXPECT_EQ(o.velocity_variance_m2ps2()[2], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(o.reset_counter(), 255);
}

/// Serialize with generated code, decode, print as YAML, encode that, deserialize with
/// generated code: the sample comes back equal (generated operator==).
template <class PubSub, class T>
Value full_circle(T& sample) {
  const Bytes bytes = serialize_generated<PubSub>(sample);
  const Value v = check_bytes<PubSub>(bytes);
  const Bytes again = encode(registry(), dds_name<PubSub>(), YAML::Load(to_yaml(v)));
  const T back = deserialize_generated<PubSub, T>(again);
  EXPECT_TRUE(back == sample) << dds_name<PubSub>() << "\n" << to_yaml(v);
  return v;
}

TEST(GeneratedRoundTrip, TrajectoryWithSequenceOfStructs) {
  hm::Trajectory t;
  t.header().stamp_ns(99);
  t.header().frame_id("world");
  t.request_id(7);
  t.trajectory_id(8);
  t.start_time_ns(1'700'000'000'000'000'000LL);
  t.knot_span_s(0.25);
  t.degree(3);
  for (int i = 0; i < 5; ++i) {
    hm::Vector3 p;
    p.x(i * 1.5);
    p.y(-i * 0.5);
    p.z(i == 4 ? 1.2 : 0.0);
    t.control_points_m().push_back(p);
  }
  t.segment_modes({0, 1, 1});
  t.z_threshold_m(0.3);
  t.goal_position_m().x(6.0);
  t.search_time_ms(1.25);
  t.optimization_time_ms(3.5);
  const Value v = full_circle<hm::TrajectoryPubSubType>(t);
  fuzz<hm::TrajectoryPubSubType>(serialize_generated<hm::TrajectoryPubSubType>(t));
  const Value& cps = v["control_points_m"];
  ASSERT_EQ(cps.kind(), Value::Kind::kSequence);
  ASSERT_EQ(cps.size(), 5u);
  EXPECT_FALSE(cps.packed());
  EXPECT_EQ(cps.at(3)["x"].as_double(), 4.5);
  EXPECT_EQ(cps.at(3)["y"].as_double(), -1.5);
  EXPECT_EQ(cps.at(4)["z"].as_double(), 1.2);
  ASSERT_EQ(v["segment_modes"].size(), 3u);
  EXPECT_TRUE(v["segment_modes"].packed());
  EXPECT_EQ(v["segment_modes"].at(1).as_uint64(), 1u);
  EXPECT_EQ(v["degree"].as_uint64(), 3u);
  EXPECT_EQ(v["z_threshold_m"].as_double(), 0.3);
  EXPECT_EQ(v["start_time_ns"].as_int64(), 1'700'000'000'000'000'000LL);
  EXPECT_EQ(v["optimization_time_ms"].as_double(), 3.5);
}

TEST(GeneratedRoundTrip, MissionStatusWithStrings) {
  hm::MissionStatus m;
  m.header().frame_id("");
  m.state(hm::MISSION_STATE_CRAWL_TRACKING);
  m.state_name("CRAWL_TRACKING");
  m.goal_id(12);
  m.goal_m().y(4.0);
  m.has_goal(true);
  m.distance_to_goal_m(3.75);
  m.tracking_error_m(0.046);
  m.last_transition("CRAWL_TO_FLY -> HOLD");
  m.reason("quote \" backslash \\ newline \n tab \t colon: ok # not a comment");
  m.active_tracker(2);
  m.transitions(1000000);
  m.rejected_inputs(std::numeric_limits<std::uint64_t>::max());
  const Value v = full_circle<hm::MissionStatusPubSubType>(m);
  fuzz<hm::MissionStatusPubSubType>(serialize_generated<hm::MissionStatusPubSubType>(m));
  EXPECT_EQ(v["state"].as_uint64(), hm::MISSION_STATE_CRAWL_TRACKING);
  EXPECT_EQ(v["state_name"].as_string(), "CRAWL_TRACKING");
  EXPECT_EQ(v["header"]["frame_id"].as_string(), "");
  EXPECT_EQ(v["last_transition"].as_string(), "CRAWL_TO_FLY -> HOLD");
  EXPECT_EQ(v["reason"].as_string(), m.reason());
  EXPECT_TRUE(v["has_goal"].as_bool());
  EXPECT_EQ(v["goal_id"].as_uint64(), 12u);
  EXPECT_EQ(v["goal_m"]["y"].as_double(), 4.0);
  EXPECT_EQ(v["tracking_error_m"].as_double(), 0.046);
  EXPECT_EQ(v["active_tracker"].as_uint64(), 2u);
  EXPECT_EQ(v["transitions"].as_uint64(), 1000000u);
  EXPECT_EQ(v["rejected_inputs"].as_uint64(), std::numeric_limits<std::uint64_t>::max());
}

TEST(GeneratedRoundTrip, ComponentStatusWithSequenceOfStrings) {
  hm::ComponentStatus c;
  c.component_name("mapper_1");
  c.level(1);
  c.message("2 clouds rejected");
  c.counter_names({"clouds", "", "rejected non-finite"});
  c.counter_values({5, 0, 2});
  const Value v = full_circle<hm::ComponentStatusPubSubType>(c);
  fuzz<hm::ComponentStatusPubSubType>(serialize_generated<hm::ComponentStatusPubSubType>(c));
  ASSERT_EQ(v["counter_names"].size(), 3u);
  EXPECT_EQ(v["counter_names"].at(0).as_string(), "clouds");
  EXPECT_EQ(v["counter_names"].at(1).as_string(), "");
  EXPECT_EQ(v["counter_names"].at(2).as_string(), "rejected non-finite");
  EXPECT_EQ(v["counter_values"].at(0).as_uint64(), 5u);
  EXPECT_EQ(v["counter_values"].at(2).as_uint64(), 2u);
  EXPECT_EQ(v["message"].as_string(), "2 clouds rejected");
}

TEST(GeneratedRoundTrip, OccupancyMapWithOctets) {
  hm::OccupancyMap m;
  m.header().stamp_ns(5);
  m.version(77);
  m.resolution_m(0.1);
  m.bounds_min_m().x(-10.0);
  m.bounds_max_m().z(3.0);
  m.occupied_leaf_count(1234);
  std::vector<std::uint8_t> blob(1001);
  for (std::size_t i = 0; i < blob.size(); ++i) blob[i] = static_cast<std::uint8_t>(i * 7 + 3);
  m.octomap_binary(blob);
  const Value v = full_circle<hm::OccupancyMapPubSubType>(m);
  const Value& octets = v["octomap_binary"];
  ASSERT_TRUE(octets.packed());
  ASSERT_EQ(octets.size(), blob.size());
  for (std::size_t i = 0; i < blob.size(); ++i) {
    ASSERT_EQ(octets.scalars()[i].u, blob[i]) << i;
  }
  EXPECT_EQ(v["version"].as_uint64(), 77u);
  EXPECT_EQ(v["occupied_leaf_count"].as_uint64(), 1234u);
  EXPECT_EQ(v["bounds_min_m"]["x"].as_double(), -10.0);
}

TEST(GeneratedRoundTrip, PointCloudWithFloats) {
  hm::PointCloud p;
  p.sensor_pose_valid(true);
  p.sensor_orientation().w(1.0);
  p.point_count(2);
  p.points_xyz_m({0.1f, -0.2f, 3.4e38f, 1e-45f, 0.0f, -0.0f});
  const Value v = full_circle<hm::PointCloudPubSubType>(p);
  EXPECT_EQ(v["points_xyz_m"].primitive(), Primitive::kFloat32);
  EXPECT_EQ(static_cast<float>(v["points_xyz_m"].at(0).as_double()), 0.1f);
  EXPECT_EQ(static_cast<float>(v["points_xyz_m"].at(2).as_double()), 3.4e38f);
  EXPECT_EQ(static_cast<float>(v["points_xyz_m"].at(3).as_double()), 1e-45f);
  EXPECT_TRUE(std::signbit(v["points_xyz_m"].at(5).as_double()));
}

TEST(GeneratedRoundTrip, Px4VehicleStatus) {
  px::VehicleStatus s;
  s.timestamp(1111);
  s.armed_time(2222);
  s.takeoff_time(3333);
  s.arming_state(2);
  s.latest_arming_reason(3);
  s.latest_disarming_reason(4);
  s.nav_state_timestamp(5555);
  s.nav_state_user_intention(6);
  s.nav_state(14);
  s.failure_detector_status(0xBEEF);
  s.hil_state(1);
  s.vehicle_type(2);
  s.failsafe(true);
  s.gcs_connection_lost_counter(9);
  s.is_vtol_tailsitter(true);
  s.system_type(13);
  s.system_id(1);
  s.component_id(190);
  s.safety_off(true);
  s.pre_flight_checks_pass(true);
  const Value v = full_circle<px::VehicleStatusPubSubType>(s);
  EXPECT_EQ(v["timestamp"].as_uint64(), 1111u);
  EXPECT_EQ(v["armed_time"].as_uint64(), 2222u);
  EXPECT_EQ(v["takeoff_time"].as_uint64(), 3333u);
  EXPECT_EQ(v["arming_state"].as_uint64(), 2u);
  EXPECT_EQ(v["latest_disarming_reason"].as_uint64(), 4u);
  EXPECT_EQ(v["nav_state_timestamp"].as_uint64(), 5555u);
  EXPECT_EQ(v["nav_state"].as_uint64(), 14u);
  EXPECT_EQ(v["failure_detector_status"].as_uint64(), 0xBEEFu);
  EXPECT_EQ(v["failure_detector_status"].primitive(), Primitive::kUint16);
  EXPECT_TRUE(v["failsafe"].as_bool());
  EXPECT_FALSE(v["failsafe_and_user_took_over"].as_bool());
  EXPECT_EQ(v["gcs_connection_lost_counter"].as_uint64(), 9u);
  EXPECT_TRUE(v["is_vtol_tailsitter"].as_bool());
  EXPECT_EQ(v["component_id"].as_uint64(), 190u);
  EXPECT_TRUE(v["safety_off"].as_bool());
  EXPECT_FALSE(v["usb_connected"].as_bool());
  EXPECT_TRUE(v["pre_flight_checks_pass"].as_bool());
  EXPECT_EQ(v.field_count(), 37u);
}

TEST(GeneratedRoundTrip, Px4VehicleOdometryWithFloatArrays) {
  px::VehicleOdometry o;
  o.timestamp(123456789);
  o.timestamp_sample(123456000);
  o.pose_frame(1);
  o.position({1.0f, 2.5f, -3.0f});
  o.q({0.70710677f, 0.0f, 0.0f, 0.70710677f});
  o.velocity_frame(3);
  o.velocity({0.1f, 0.2f, 0.3f});
  o.angular_velocity({-0.1f, -0.2f, -0.3f});
  o.position_variance({1e-3f, 2e-3f, 3e-3f});
  o.reset_counter(5);
  o.quality(-1);
  const Value v = full_circle<px::VehicleOdometryPubSubType>(o);
  ASSERT_EQ(v["q"].size(), 4u);
  EXPECT_EQ(v["q"].primitive(), Primitive::kFloat32);
  EXPECT_EQ(static_cast<float>(v["q"].at(0).as_double()), 0.70710677f);
  EXPECT_EQ(static_cast<float>(v["position"].at(1).as_double()), 2.5f);
  EXPECT_EQ(static_cast<float>(v["velocity"].at(2).as_double()), 0.3f);
  EXPECT_EQ(static_cast<float>(v["position_variance"].at(0).as_double()), 1e-3f);
  EXPECT_EQ(v["velocity_frame"].as_uint64(), 3u);
  EXPECT_EQ(v["quality"].as_int64(), -1);
  EXPECT_EQ(v["quality"].primitive(), Primitive::kInt8);
  EXPECT_EQ(v["timestamp_sample"].as_uint64(), 123456000u);
}

TEST(GeneratedRoundTrip, Px4VehicleCommandFromYaml) {
  const Bytes bytes = encode(registry(), "px4_msgs::msg::VehicleCommand", YAML::Load(R"(
timestamp: 10
param1: 1
param2: 6.5
param5: 47.397742
command: 176
target_system: 1
source_component: 255
from_external: true
)"));
  const auto c = deserialize_generated<px::VehicleCommandPubSubType, px::VehicleCommand>(bytes);
  EXPECT_EQ(c.timestamp(), 10u);
  EXPECT_EQ(c.param1(), 1.0f);
  EXPECT_EQ(c.param2(), 6.5f);
  EXPECT_EQ(c.param5(), 47.397742);
  EXPECT_EQ(c.command(), 176u);
  EXPECT_EQ(c.target_system(), 1);
  EXPECT_EQ(c.source_component(), 255);
  EXPECT_TRUE(c.from_external());
  EXPECT_FALSE(c.target_component());
  check_bytes<px::VehicleCommandPubSubType>(bytes);
}

TEST(GeneratedRoundTrip, EdgeLayouts) {
  edge::Mixed m;
  m.c('Z');
  m.i16(-32768);
  m.u16(65535);
  m.l(-2147483647 - 1);
  m.ul(4294967295u);
  m.ll(std::numeric_limits<std::int64_t>::min());
  m.ull(std::numeric_limits<std::uint64_t>::max());
  m.s(-2);
  m.us(3);
  m.i8(-128);
  m.grid({std::array<double, 3>{1, 2, 3}, std::array<double, 3>{4, 5, 6}});
  m.smalls()[0].a(1);
  m.smalls()[0].b(-1);
  m.smalls()[1].a(2);
  m.smalls()[1].b(-2);
  m.after_empty(0xAB);
  m.nested({{1, 2, 3}, {}, {-4}});
  m.names({"a", "bc", ""});
  m.bounded("12345678");
  m.bounded_seq({1, 2, 3, 4});
  m.pair({0.5, -0.5});
  m.flags({true, false, true, true, false});
  m.tail().a(9);
  m.tail().b(10);
  m.f(-1.5f);
  const Value v = full_circle<edge::MixedPubSubType>(m);
  fuzz<edge::MixedPubSubType>(serialize_generated<edge::MixedPubSubType>(m));
  EXPECT_EQ(v["c"].as_int64(), 'Z');
  EXPECT_EQ(v["i16"].as_int64(), -32768);
  EXPECT_EQ(v["u16"].as_uint64(), 65535u);
  EXPECT_EQ(v["l"].as_int64(), -2147483648LL);
  EXPECT_EQ(v["l"].primitive(), Primitive::kInt32);
  EXPECT_EQ(v["ul"].primitive(), Primitive::kUint32);
  EXPECT_EQ(v["ll"].as_int64(), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(v["ull"].as_uint64(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(v["s"].primitive(), Primitive::kInt16);
  EXPECT_EQ(v["us"].primitive(), Primitive::kUint16);
  EXPECT_EQ(v["i8"].as_int64(), -128);
  ASSERT_EQ(v["grid"].size(), 2u);
  EXPECT_EQ(v["grid"].at(1).at(2).as_double(), 6.0);
  EXPECT_EQ(v["grid"].at(0).at(1).as_double(), 2.0);
  EXPECT_EQ(v["smalls"].at(1)["b"].as_int64(), -2);
  EXPECT_EQ(v["empty_doubles"].size(), 0u);
  EXPECT_EQ(v["after_empty"].as_uint64(), 0xABu);
  ASSERT_EQ(v["nested"].size(), 3u);
  EXPECT_EQ(v["nested"].at(0).size(), 3u);
  EXPECT_EQ(v["nested"].at(1).size(), 0u);
  EXPECT_EQ(v["nested"].at(2).at(0).as_int64(), -4);
  EXPECT_EQ(v["names"].at(1).as_string(), "bc");
  EXPECT_EQ(v["bounded"].as_string(), "12345678");
  EXPECT_EQ(v["bounded_seq"].at(3).as_int64(), 4);
  EXPECT_EQ(v["pair"].at(1).as_double(), -0.5);
  EXPECT_EQ(v["flags"].size(), 5u);
  EXPECT_TRUE(v["flags"].at(3).as_bool());
  EXPECT_FALSE(v["flags"].at(4).as_bool());
  EXPECT_EQ(v["tail"]["b"].as_int64(), 10);
  EXPECT_EQ(v["f"].as_double(), -1.5);

  // An empty sequence followed by smaller and larger types, with other alignments.
  edge::Mixed e;
  e.after_empty(1);
  e.nested({{}, {}});
  e.f(2.0f);
  full_circle<edge::MixedPubSubType>(e);
  e.empty_doubles({1.0});
  e.i8(1);
  full_circle<edge::MixedPubSubType>(e);
}

TEST(GeneratedRoundTrip, BoundsEnforcedOnEncode) {
  EXPECT_THROW(encode(registry(), "edge::Mixed", YAML::Load("bounded: '123456789'")), EncodeError);
  EXPECT_THROW(encode(registry(), "edge::Mixed", YAML::Load("bounded_seq: [1, 2, 3, 4, 5]")),
               EncodeError);
  EXPECT_NO_THROW(encode(registry(), "edge::Mixed", YAML::Load("bounded_seq: [1, 2, 3, 4]")));
}

TEST(GeneratedRoundTrip, EncodedUsesEdgeScopes) {
  edge::inner::UsesOuter u;
  u.s().a(1);
  u.t().b(-7);
  u.u(99);
  const Value v = full_circle<edge::inner::UsesOuterPubSubType>(u);
  EXPECT_EQ(v["s"].type_name(), "edge::Small");
  EXPECT_EQ(v["t"]["b"].as_int64(), -7);
}

}  // namespace
}  // namespace hyfcq::introspection
