#include "hyfcq/runtime/params.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <tuple>

namespace hyfcq::runtime {
namespace {

Parameters from_yaml(const std::string& text) {
  return Parameters("comp", YAML::Load(text), "test.yaml");
}

TEST(Parameters, DefaultsWhenAbsent) {
  Parameters p("comp", YAML::Node(), "defaults");
  EXPECT_DOUBLE_EQ(p.declare_double("gain", 1.5, {0, 10}, "1/s", "a gain"), 1.5);
  EXPECT_EQ(p.declare_int("count", 3, {0, 10}, "", "a count"), 3);
  EXPECT_TRUE(p.declare_bool("flag", true, "a flag"));
  EXPECT_EQ(p.declare_string("mode", "a", "a mode", {"a", "b"}), "a");
  EXPECT_NO_THROW(p.check_unknown_keys());
  EXPECT_EQ(p.declared().size(), 4u);
}

TEST(Parameters, ValuesFromYamlOfEachType) {
  Parameters p = from_yaml("gain: 2.5\ncount: 7\nflag: false\nmode: b\nlist: [1, 2, 3]\n");
  EXPECT_DOUBLE_EQ(p.declare_double("gain", 1.5, {0, 10}, "1/s", ""), 2.5);
  EXPECT_EQ(p.declare_int("count", 3, {0, 10}, "", ""), 7);
  EXPECT_FALSE(p.declare_bool("flag", true, ""));
  EXPECT_EQ(p.declare_string("mode", "a", "", {"a", "b"}), "b");
  EXPECT_EQ(p.declare_doubles("list", {}, {0, 5}, "m", ""), (std::vector<double>{1, 2, 3}));
  EXPECT_NO_THROW(p.check_unknown_keys());
}

/// A config struct as the components bind it: its initializers are the defaults.
struct BoundConfig {
  double gain_per_s{1.5};
  uint8_t channel{3};
  size_t samples{10};
  bool enabled{true};
  std::string mode{"a"};
};

auto fields(const BoundConfig& c) {
  return std::tie(c.gain_per_s, c.channel, c.samples, c.enabled, c.mode);
}

/// Binds every field, as a component's declare_config does.
void bind_all(Parameters& p, BoundConfig& c) {
  p.bind("gain", c.gain_per_s, {0, 10}, "1/s", "a gain");
  p.bind("channel", c.channel, {0, 15}, "", "a channel");
  p.bind("samples", c.samples, {1, 100}, "", "a count");
  p.bind("enabled", c.enabled, "a flag");
  p.bind("mode", c.mode, "a mode", {"a", "b"});
}

TEST(Parameters, BindKeepsTheFieldAsDefaultWhenAbsent) {
  Parameters p("comp", YAML::Node(), "defaults");
  BoundConfig c;
  bind_all(p, c);
  EXPECT_EQ(fields(c), fields(BoundConfig{}));
  ASSERT_EQ(p.declared().size(), 5u);
  EXPECT_EQ(p.declared()[1].type, "int");
  EXPECT_EQ(p.declared()[1].default_text, "3");
  EXPECT_EQ(p.declared()[3].default_text, "true");
  EXPECT_NO_THROW(p.check_unknown_keys());
}

TEST(Parameters, BindWritesTheValueReadIntoTheField) {
  Parameters p = from_yaml("gain: 2.5\nchannel: 7\nsamples: 42\nenabled: false\nmode: b\n");
  BoundConfig c;
  bind_all(p, c);
  const BoundConfig expected{2.5, 7, 42, false, "b"};
  EXPECT_EQ(fields(c), fields(expected));
  EXPECT_EQ(p.declared()[0].default_text, "1.5") << "the default is the field before the read";
  EXPECT_EQ(p.declared()[0].value_text, "2.5");
}

TEST(Parameters, BindRefusesAValueTheFieldCannotHold) {
  // In range for the parameter, but not for the field: an error naming the key, not a wrap.
  Parameters p = from_yaml("channel: 300\nsamples: -1\n");
  BoundConfig c;
  try {
    p.bind("channel", c.channel, {0, 1000}, "", "");
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("'channel'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(c.channel, 3) << "the field keeps its value";
  EXPECT_THROW(p.bind("samples", c.samples, {-10, 10}, "", ""), ParameterError);
  EXPECT_EQ(c.samples, 10u);
}

TEST(Parameters, BindChecksRangeAndTypeLikeDeclare) {
  Parameters p = from_yaml("gain: 12\nmode: c\n");
  BoundConfig c;
  EXPECT_THROW(p.bind("gain", c.gain_per_s, {0, 10}, "1/s", ""), ParameterError);
  EXPECT_THROW(p.bind("mode", c.mode, "", {"a", "b"}), ParameterError);
  EXPECT_DOUBLE_EQ(c.gain_per_s, 1.5);
}

TEST(Parameters, OutOfRangeNamesKeyFileAndRange) {
  Parameters p = from_yaml("gain: 12\n");
  try {
    p.declare_double("gain", 1.0, {0, 10}, "1/s", "");
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'gain'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("test.yaml"), std::string::npos) << msg;
    EXPECT_NE(msg.find("[0, 10]"), std::string::npos) << msg;
  }
}

TEST(Parameters, WrongTypeIsAnError) {
  Parameters p = from_yaml("gain: fast\ncount: 2.5\nflag: maybe\n");
  EXPECT_THROW(p.declare_double("gain", 1.0, {}, "", ""), ParameterError);
  EXPECT_THROW(p.declare_int("count", 1, {}, "", ""), ParameterError);
  EXPECT_THROW(p.declare_bool("flag", true, ""), ParameterError);
}

TEST(Parameters, StringChoiceEnforced) {
  Parameters p = from_yaml("backend: pigeon\n");
  EXPECT_THROW(p.declare_string("backend", "sim", "", {"sim", "pca9685"}), ParameterError);
}

TEST(Parameters, UnknownKeyFailsNamingItAndTheKnownOnes) {
  Parameters p = from_yaml("gain: 1\ngian: 2\n");
  p.declare_double("gain", 1.0, {}, "", "");
  try {
    p.check_unknown_keys();
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'gian'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("known parameters: gain"), std::string::npos) << msg;
  }
}

TEST(Parameters, NonFiniteRejectedAndDoubleDeclarationIsABug) {
  Parameters p = from_yaml("gain: .nan\n");
  EXPECT_THROW(p.declare_double("gain", 1.0, {}, "", ""), ParameterError);
  Parameters q("comp", YAML::Node(), "defaults");
  q.declare_double("x", 1.0, {}, "", "");
  EXPECT_THROW(q.declare_double("x", 1.0, {}, "", ""), ParameterError);
}

TEST(Parameters, DescribeListsEveryParameter) {
  Parameters p("comp", YAML::Node(), "defaults");
  p.declare_double("k_y", 1.2, {0, 5}, "1/s", "yaw gain");
  p.declare_bool("auto_arm", false, "arm automatically");
  const std::string text = p.describe();
  EXPECT_NE(text.find("k_y"), std::string::npos);
  EXPECT_NE(text.find("[0, 5]"), std::string::npos);
  EXPECT_NE(text.find("auto_arm"), std::string::npos);
}

}  // namespace
}  // namespace hyfcq::runtime
