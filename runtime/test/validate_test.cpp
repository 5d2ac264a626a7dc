// The shared number validation (hyfcq/runtime/validate.hpp) and the command-topic category.
#include "hyfcq/runtime/validate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hyfcq/runtime/topic_registry.hpp"

namespace hyfcq::runtime::validate {
namespace {

TEST(Validate, NumbersArePrintedCompactly) {
  EXPECT_EQ(format_number(1e308), "1e+308");
  EXPECT_EQ(format_number(0.01), "0.01");
  EXPECT_EQ(format_number(232), "232");
  EXPECT_EQ(format_number(std::nan("")), "nan");
  EXPECT_EQ(format_number(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(format_bounds({0, 1e6}), "[0, 1e+06]");
  EXPECT_EQ(format_bounds({0, 1, true}), "(0, 1]");
  EXPECT_EQ(format_bounds({0, std::numeric_limits<double>::infinity()}), "[0, inf)");
}

TEST(Validate, ProblemsOfValuesAndTexts) {
  const Bounds rate{0.01, 1000};
  EXPECT_FALSE(problem(0.01, rate).has_value());
  EXPECT_FALSE(problem(1000.0, rate).has_value());
  EXPECT_EQ(problem(0.0, rate, "Hz").value(), "0 is outside [0.01, 1000] Hz");
  EXPECT_EQ(problem(std::nan(""), rate).value(), "nan is not a finite number");
  EXPECT_EQ(problem(0.0, Bounds{0, 1, true}).value(), "0 is outside (0, 1]");
  EXPECT_EQ(problem(2.5, Bounds{0, 10}, "", true).value(), "2.5 is not a whole number");
  EXPECT_EQ(problem(std::string("fast"), rate).value(), "'fast' is not a number");
  EXPECT_EQ(problem(std::string("5x"), rate).value(), "'5x' is not a number");
  EXPECT_EQ(problem(std::string("1e999"), rate).value(), "'1e999' is not a finite number");
  EXPECT_EQ(problem(std::string("inf"), rate).value(), "inf is not a finite number");
  EXPECT_FALSE(problem(std::string("20"), rate).has_value());
}

TEST(Validate, ErrorsNameSourceKeyValueAndRange) {
  try {
    check("sim.yaml", "rate", -1, limits::kRealTimeFactor);
    FAIL() << "no error";
  } catch (const ValueError& e) {
    EXPECT_STREQ(e.what(), "sim.yaml: rate = -1 is outside [0, 1000]");
  }
  EXPECT_EQ(check_integer("f", "domain_id", 7, limits::kDomainId), 7);
  EXPECT_THROW(check_integer("f", "domain_id", 7.5, limits::kDomainId), ValueError);
  const YAML::Node doc = YAML::Load("{a: fast, b: [1], c: 3, d: .nan, e: yes, f: {x: 1}}");
  try {
    yaml_number(doc["a"], "f.yaml", "a", {0, 10});
    FAIL() << "no error";
  } catch (const ValueError& e) {
    EXPECT_STREQ(e.what(), "f.yaml: a must be a number, got 'fast'");
  }
  EXPECT_THROW(yaml_integer(doc["b"], "f.yaml", "b", {0, 10}), ValueError);
  EXPECT_EQ(yaml_integer(doc["c"], "f.yaml", "c", {0, 10}), 3);
  EXPECT_THROW(yaml_number(doc["d"], "f.yaml", "d", {}), ValueError);
  EXPECT_TRUE(yaml_bool(doc["e"], "f.yaml", "e"));
  EXPECT_THROW(yaml_bool(doc["c"], "f.yaml", "c"), ValueError);
  EXPECT_THROW(yaml_string(doc["f"], "f.yaml", "f"), ValueError);
  EXPECT_THROW(yaml_strings(doc["a"], "f.yaml", "a"), ValueError);
}

TEST(Validate, NearestNames) {
  const std::vector<std::string> names = {"odometry", "imu", "map", "mission_status"};
  EXPECT_EQ(did_you_mean("odomtery", names), " (did you mean 'odometry'?)");
  EXPECT_EQ(did_you_mean("zzzzzzzzzz", names), "");
  EXPECT_EQ(nearest("mpa", names).front(), "map");
}

}  // namespace
}  // namespace hyfcq::runtime::validate
