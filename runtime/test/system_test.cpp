#include <gtest/gtest.h>

#include "hyfcq/runtime/container.hpp"
#include "hyfcq/runtime/topic_registry.hpp"

namespace hyfcq::runtime {
namespace {

// The runtime defines no topic: fault specs below name this test's own.
const TopicInfo kOdometry{"odometry", "rt/hyfcq/odometry", dds_type_name("test_msgs", "Odometry"), qos::sensor(),
                          "test topic"};

SystemConfig parse(const std::string& text) {
  register_topic_table(TopicTable{{&kOdometry}, {}, {}, nullptr});
  return parse_system(YAML::Load(text), "sys.yaml", ".");
}

TEST(SystemFile, ParsesEveryKey) {
  const SystemConfig c = parse(R"(
executor: lockstep
rate: 2.0
duration_s: 5
domain_id: 7
log_level: debug
faults:
  - {topic: odometry, component: mode_manager, drop: 0.3, delay_ms: 50, jitter_ms: 20, seed: 4}
components:
  - {name: a, plugin: talker, params: {rate_hz: 50}}
  - {plugin: listener, log_level: warn}
)");
  EXPECT_EQ(c.executor, ExecutorKind::kLockstep);
  EXPECT_DOUBLE_EQ(c.real_time_factor, 2.0);
  EXPECT_DOUBLE_EQ(c.duration_s, 5.0);
  EXPECT_EQ(c.domain_id, 7);
  ASSERT_EQ(c.components.size(), 2u);
  EXPECT_EQ(c.components[0].name, "a");
  EXPECT_EQ(c.components[0].params["rate_hz"].as<double>(), 50.0);
  EXPECT_EQ(c.components[1].name, "listener");
  EXPECT_EQ(c.components[1].log_level, "warn");
  ASSERT_EQ(c.faults.specs.size(), 1u);
  EXPECT_DOUBLE_EQ(c.faults.specs[0].drop_probability, 0.3);
  EXPECT_EQ(c.faults.specs[0].delay_ns, 50 * kNsPerMs);
  EXPECT_EQ(c.faults.specs[0].seed, 4u);
  EXPECT_NE(c.faults.find("odometry", "rt/hyfcq/odometry", "mode_manager"), nullptr);
  EXPECT_EQ(c.faults.find("odometry", "rt/hyfcq/odometry", "planner"), nullptr);
}

TEST(SystemFile, UnknownKeysAndBadValuesAreClearErrors) {
  auto message = [](const std::string& text) {
    try {
      parse(text);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("components: [{plugin: talker}]\nexecuter: lockstep\n").find("'executer'"),
            std::string::npos);
  EXPECT_NE(message("executor: fast\ncomponents: [{plugin: talker}]\n").find("fast"),
            std::string::npos);
  EXPECT_NE(message("components: []\n").find("non-empty"), std::string::npos);
  EXPECT_NE(message("components: [{plugin: talker}, {plugin: talker}]\n").find("twice"),
            std::string::npos);
  EXPECT_NE(message("components: [{plugin: talker, params: missing.yaml}]\n").find("missing.yaml"),
            std::string::npos);
  EXPECT_NE(message("components: [{plugin: talker, parms: {}}]\n").find("'parms'"),
            std::string::npos);
}

TEST(FaultFlags, ParseAndReject) {
  const FaultSpec s = parse_fault_flag("odometry@mode_manager:drop=0.3,delay_ms=50,jitter_ms=20");
  EXPECT_EQ(s.topic, "odometry");
  EXPECT_EQ(s.component, "mode_manager");
  EXPECT_DOUBLE_EQ(s.drop_probability, 0.3);
  EXPECT_EQ(s.jitter_ns, 20 * kNsPerMs);
  EXPECT_THROW(parse_fault_flag("odometry"), std::invalid_argument);
  EXPECT_THROW(parse_fault_flag("odometry:drop=1.5"), std::invalid_argument);
  EXPECT_THROW(parse_fault_flag("odometry:explode=1"), std::invalid_argument);
}

TEST(FaultInjector, SeededDecisionsAreReproducibleAndRoughlyCalibrated) {
  FaultSpec spec;
  spec.topic = "x";
  spec.drop_probability = 0.3;
  FaultInjector a(spec, "salt"), b(spec, "salt");
  int dropped = 0;
  for (int i = 0; i < 2000; ++i) {
    const bool da = a.decide().drop;
    EXPECT_EQ(da, b.decide().drop);
    dropped += da;
  }
  EXPECT_GT(dropped, 450);
  EXPECT_LT(dropped, 750);
}

TEST(Container, UnknownPluginIsAClearError) {
  SystemConfig c = parse("components: [{plugin: no_such_component}]\n");
  try {
    Container container(c);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_component"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hyfcq::runtime

namespace hyfcq::runtime {
namespace {
TEST(SystemFile, SetOverridesKeysOfTheParamsMap) {
  const SystemConfig c = parse_system(
      YAML::Load("components: [{plugin: talker, params: {rate_hz: 5, count: 2}, set: {rate_hz: 50}}]\n"),
      "sys.yaml", ".");
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.components[0].params["rate_hz"].as<double>(), 50.0);
  EXPECT_EQ(c.components[0].params["count"].as<int>(), 2);
  EXPECT_NE(c.components[0].params_source.find(".set"), std::string::npos);
}
}  // namespace
}  // namespace hyfcq::runtime
