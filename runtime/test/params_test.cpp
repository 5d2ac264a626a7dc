#include "hyfcq/runtime/params.hpp"

#include <gtest/gtest.h>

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
