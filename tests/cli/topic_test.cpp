// `hyfcq topic pub/echo/list/hz` against live processes (in a private network namespace).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "support/child_process.hpp"

namespace {

using hyfcq::testing::bin;
using hyfcq::testing::Child;

TEST(TopicCli, PubThenEchoALatchedProjectMessage) {
  // goal is transient-local: a late echo still gets the message while the writer lingers.
  Child pub({bin("hyfcq"), "topic", "pub", "goal",
             "{goal_id: 7, position_m: {x: 4.5, y: -1.25, z: 0.0}, header: {frame_id: world}}",
             "--linger", "8"});
  Child echo({bin("hyfcq"), "topic", "echo", "goal", "--once", "--timeout", "20"});
  const int code = echo.wait_exit(30000);
  EXPECT_EQ(code, 0) << echo.output;
  EXPECT_NE(echo.output.find("goal_id: 7"), std::string::npos) << echo.output;
  EXPECT_NE(echo.output.find("x: 4.5"), std::string::npos) << echo.output;
  EXPECT_NE(echo.output.find("y: -1.25"), std::string::npos) << echo.output;
  EXPECT_NE(echo.output.find("frame_id: \"world\""), std::string::npos) << echo.output;
}

TEST(TopicCli, PubAndEchoAPx4Type) {
  Child echo({bin("hyfcq"), "topic", "echo", "fmu/in/vehicle_rates_setpoint", "--count", "2",
              "--timeout", "30"});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  Child pub({bin("hyfcq"), "topic", "pub", "fmu/in/vehicle_rates_setpoint",
             "{timestamp: 123, roll: 0.5, thrust_body: [0, 0, -0.25]}", "--rate", "20"});
  const int code = echo.wait_exit(40000);
  EXPECT_EQ(code, 0) << echo.output;
  EXPECT_NE(echo.output.find("timestamp: 123"), std::string::npos) << echo.output;
  EXPECT_NE(echo.output.find("roll: 0.5"), std::string::npos) << echo.output;
  EXPECT_NE(echo.output.find("-0.25"), std::string::npos) << echo.output;
}

TEST(TopicCli, UnknownFieldIsAClearError) {
  Child pub({bin("hyfcq"), "topic", "pub", "goal", "{goal_idd: 1}"});
  const int code = pub.wait_exit(20000);
  EXPECT_NE(code, 0);
  EXPECT_NE(pub.output.find("goal_idd"), std::string::npos) << pub.output;
}

TEST(TopicCli, BadYamlIsAClearError) {
  Child pub({bin("hyfcq"), "topic", "pub", "goal", "{goal_id: [1,"});
  EXPECT_NE(pub.wait_exit(20000), 0);
  EXPECT_NE(pub.output.find("YAML"), std::string::npos) << pub.output;
}

TEST(TopicCli, ListAndHzSeeALiveTalker) {
  Child talker({bin("hyfcq-talker"), "--params", "/dev/null", "--duration", "30"});
  Child list({bin("hyfcq"), "topic", "list", "--wait", "3"});
  EXPECT_EQ(list.wait_exit(20000), 0) << list.output;
  EXPECT_NE(list.output.find("rt/hyfcq/ping"), std::string::npos) << list.output;
  EXPECT_NE(list.output.find("hyfcq_msgs::msg::dds_::Ping_"), std::string::npos) << list.output;
  Child hz({bin("hyfcq"), "topic", "hz", "ping", "--duration", "4"});
  EXPECT_EQ(hz.wait_exit(20000), 0) << hz.output;
  // talker default: 10 Hz
  EXPECT_NE(hz.output.find("average rate: "), std::string::npos) << hz.output;
  const size_t at = hz.output.rfind("average rate: ");
  ASSERT_NE(at, std::string::npos);
  const double rate = std::stod(hz.output.substr(at + 14));
  EXPECT_NEAR(rate, 10.0, 2.5) << hz.output;
}

}  // namespace
