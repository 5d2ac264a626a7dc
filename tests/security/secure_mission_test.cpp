// The simulated mission multi-process with DDS-Security on (deploy/sim_secure.yaml): a fresh
// keystore, one enclave per process derived from the deployment, then the real-time mission.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "support/child_process.hpp"
#include "support/launch_scene1.hpp"

namespace {

namespace fs = std::filesystem;
using hyfcq::testing::bin;
using hyfcq::testing::Child;

TEST(SecureMission, Scene1CompletesAcrossSecureProcesses) {
  ASSERT_TRUE(hyfcq::testing::enter_source_dir()) << "HYFCQ_SOURCE_DIR unset or missing";
  char tmpl[] = "/tmp/hyfcq_secure_mission_XXXXXX";
  ASSERT_NE(mkdtemp(tmpl), nullptr);
  const std::string ks = std::string(tmpl) + "/keystore";
  struct Cleanup {
    std::string dir;
    ~Cleanup() { fs::remove_all(dir); }
  } cleanup{tmpl};
  {
    Child init({bin("hyfcq"), "security", "init", ks});
    ASSERT_EQ(init.wait_exit(30000), 0) << init.output;
    Child enclaves({bin("hyfcq"), "security", "enclave", ks, "--deployment", "deploy/sim_secure.yaml"});
    ASSERT_EQ(enclaves.wait_exit(120000), 0) << enclaves.output;
    // Least privilege, derived from the components: only the bridge writes PX4 inputs, only the
    // mode manager writes setpoints and morph commands. Output: "enclave NAME: ..." then
    // "  publish   TOPIC" / "  subscribe TOPIC" lines.
    std::map<std::string, std::set<std::string>> writers;  // topic -> enclaves publishing it
    std::string current;
    std::istringstream lines(enclaves.output);
    for (std::string line; std::getline(lines, line);) {
      std::smatch e;
      if (std::regex_search(line, e, std::regex("^enclave (\\S+):"))) current = e[1];
      if (std::regex_search(line, e, std::regex("^  publish +(\\S+)"))) writers[e[1]].insert(current);
    }
    for (const auto& [topic, who] : writers) {
      if (topic.rfind("rt/fmu/in/", 0) == 0) {
        EXPECT_EQ(who, std::set<std::string>{"actuator_bridge"}) << topic;
      }
      if (topic == "rt/hyfcq/ground_setpoint" || topic == "rt/hyfcq/aerial_setpoint" ||
          topic == "rt/hyfcq/morph_command") {
        EXPECT_EQ(who, std::set<std::string>{"mode_manager"}) << topic;
      }
    }
    EXPECT_EQ(writers["rt/fmu/in/vehicle_rates_setpoint"], std::set<std::string>{"actuator_bridge"})
        << enclaves.output;
    EXPECT_EQ(writers["rt/hyfcq/morph_command"], std::set<std::string>{"mode_manager"})
        << enclaves.output;
    Child check({bin("hyfcq"), "security", "check", ks});
    ASSERT_EQ(check.wait_exit(60000), 0) << check.output;
  }
  std::string output;
  // The same checks as the plain multi-process mission test.
  ASSERT_NO_FATAL_FAILURE(
      hyfcq::testing::launch_scene1({"deploy/sim_secure.yaml", "--keystore", ks}, &output));
  EXPECT_EQ(output.find("not permitted"), std::string::npos) << output;
  EXPECT_EQ(output.find("is not usable"), std::string::npos) << output;
}

}  // namespace
