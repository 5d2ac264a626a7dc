// DDS-Security end to end (in a private network namespace): a fresh keystore per run; secure
// processes talk, a participant without credentials sees and injects nothing, a valid identity
// without permission is refused, bad credentials fail start-up with the file and the reason.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <regex>
#include <sstream>
#include <thread>

#include "hyfcq/runtime/participant.hpp"
#include "hyfcq/runtime/security.hpp"
#include "support/child_process.hpp"

namespace {

namespace fs = std::filesystem;
namespace rt = hyfcq::runtime;
namespace sec = hyfcq::runtime::security;
using hyfcq::testing::bin;
using hyfcq::testing::Child;

std::string g_ks;

/// argv that runs `args` with the keystore and `enclave` (empty: without credentials).
std::vector<std::string> as(const std::string& enclave, std::vector<std::string> args) {
  std::vector<std::string> argv{"/usr/bin/env"};
  if (enclave.empty()) {
    argv.insert(argv.end(), {"-u", sec::kKeystoreEnv, "-u", sec::kEnclaveEnv});
  } else {
    argv.push_back(std::string(sec::kKeystoreEnv) + "=" + g_ks);
    argv.push_back(std::string(sec::kEnclaveEnv) + "=" + enclave);
  }
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

void run_ok(const std::vector<std::string>& args) {
  Child c(args);
  const int code = c.wait_exit(90000);
  ASSERT_EQ(code, 0) << args[1] << " " << args[2] << " " << args[3] << ":\n" << c.output;
}

/// Ends a long-running child with SIGTERM (so it deletes its participant and leaves no SHM
/// files behind); the Child destructor SIGKILLs it if that does not work.
void stop(Child& c) {
  c.signal(SIGTERM);
  c.wait_exit(10000);
}

/// Pumps `c` until its output matches `re` or `timeout_ms` passed.
bool wait_for(Child& c, const std::regex& re, int timeout_ms) {
  for (int t = 0; t < timeout_ms; t += 20) {
    c.pump(20);
    if (std::regex_search(c.output, re)) return true;
  }
  return false;
}

class SecureDds : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_TRUE(hyfcq::testing::enter_source_dir()) << "HYFCQ_SOURCE_DIR unset or missing";
    char tmpl[] = "/tmp/hyfcq_secure_dds_test_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    root_ = tmpl;
    g_ks = (root_ / "keystore").string();
    const std::string hyfcq = bin("hyfcq");
    run_ok({hyfcq, "security", "init", g_ks});
    for (const char* c : {"talker", "listener", "mode_manager", "actuator_bridge"}) {
      run_ok({hyfcq, "security", "enclave", g_ks, c, "--component", c});
    }
    run_ok({hyfcq, "security", "enclave", g_ks, "goal_sender", "--publish", "goal"});
    run_ok({hyfcq, "security", "enclave", g_ks, "observer", "--subscribe", "ping"});
    // A valid identity with every permission of the bridge except writing rates setpoints.
    sec::EnclaveOptions rogue;
    rogue.topics = sec::read_enclave_topics(g_ks, "actuator_bridge");
    ASSERT_EQ(rogue.topics.publish.erase("rt/fmu/in/vehicle_rates_setpoint"), 1u);
    sec::create_enclave(g_ks, "rogue_bridge", rogue);
    // Bad credentials: expired certificate, tampered permissions.
    sec::EnclaveOptions talker;
    talker.topics = sec::read_enclave_topics(g_ks, "talker");
    talker.validity_days = 1;
    talker.backdate_days = 2;
    sec::create_enclave(g_ks, "expired_talker", talker);
    talker.validity_days = 365;
    talker.backdate_days = 0;
    sec::create_enclave(g_ks, "tampered_talker", talker);
    const fs::path p7s = fs::path(sec::enclave_dir(g_ks, "tampered_talker")) / "permissions.p7s";
    std::string text;
    {
      std::ifstream in(p7s);
      std::ostringstream s;
      s << in.rdbuf();
      text = s.str();
    }
    const size_t at = text.find("<default>DENY</default>");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 23, "<default>ALLOW</default>");  // grant itself everything
    std::ofstream(p7s, std::ios::trunc) << text;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static inline fs::path root_;
};

TEST_F(SecureDds, SecureTalkerReachesSecureListener) {
  Child listener(as("listener", {bin("hyfcq-listener"), "--set", "expect=5", "--duration", "40"}));
  Child talker(as("talker", {bin("hyfcq-talker"), "--duration", "40"}));
  ASSERT_EQ(listener.wait_exit(45000), 0) << listener.output;
  EXPECT_NE(listener.output.find("received 5 messages"), std::string::npos) << listener.output;
  stop(talker);
}

TEST_F(SecureDds, WithoutCredentialsNothingIsDiscoveredOrReceived) {
  Child talker(as("talker", {bin("hyfcq-talker"), "--duration", "60"}));
  // Only the talker writes ping; the plain listener below is plain, so it is seen (reader of
  // ping, writer of component_status) and not counted.
  std::atomic<int> plain_ping_writers{0}, secure_talker_writers{0};
  std::mutex mutex;
  std::set<std::string> plain_saw_participants;
  rt::ParticipantConfig plain_cfg;
  plain_cfg.name = "intruder";
  rt::Participant plain(plain_cfg, [&](const rt::DiscoveryEvent& e) {
    using K = rt::DiscoveryEvent::Kind;
    if (e.kind == K::kWriterDiscovered && e.topic_name == "rt/hyfcq/ping") ++plain_ping_writers;
    if (e.kind == K::kParticipantDiscovered) {
      std::lock_guard<std::mutex> lock(mutex);
      plain_saw_participants.insert(e.participant_name);
    }
  });
  rt::ParticipantConfig secure_cfg;
  secure_cfg.name = "observer";
  secure_cfg.transport.security = {g_ks, "observer"};
  rt::Participant secure(secure_cfg, [&](const rt::DiscoveryEvent& e) {
    if (e.kind == rt::DiscoveryEvent::Kind::kWriterDiscovered && e.topic_name == "rt/hyfcq/ping") {
      ++secure_talker_writers;
    }
  });
  // A plain listener process: it would count every ping it gets.
  Child plain_listener(as("", {bin("hyfcq-listener"), "--set", "expect=1", "--duration", "6"}));
  // Positive control: an authenticated participant discovers the talker's writer.
  for (int i = 0; i < 1500 && secure_talker_writers.load() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GT(secure_talker_writers.load(), 0) << "the secure observer did not discover the talker";
  ASSERT_NE(plain_listener.wait_exit(20000), -1) << plain_listener.output;
  EXPECT_EQ(plain_ping_writers.load(), 0) << "a participant without credentials discovered the talker's writer";
  EXPECT_EQ(plain_listener.output.find("received 1 messages"), std::string::npos) << plain_listener.output;
  EXPECT_NE(plain_listener.output.find("received 0 message(s)"), std::string::npos) << plain_listener.output;
  std::lock_guard<std::mutex> lock(mutex);
  std::string seen;
  for (const auto& n : plain_saw_participants) seen += n + " ";
  // The talker's and the observer's SPDP announcements are not protected by DDS-Security
  // (only authenticated participants go further); report what the intruder saw.
  std::cout << "participants announced to the intruder: " << seen << "\n";
  stop(talker);
}

TEST_F(SecureDds, GoalWithoutCredentialsIsNotActedOn) {
  Child mm(as("mode_manager", {bin("hyfcq-mode_manager"), "--params", "config/mode_manager.yaml",
                               "--duration", "60"}));
  const std::string goal = "{goal_id: %, position_m: {x: 4.0, y: 0.0, z: 0.0}}";
  const auto goal_text = [&goal](const std::string& id) {
    return std::regex_replace(goal, std::regex("%"), id);
  };
  // Without credentials: 2 s of goals at 10 Hz (after up to 2 s waiting for a match).
  Child intruder(as("", {bin("hyfcq"), "topic", "pub", "goal", goal_text("41"), "--rate", "10",
                         "--count", "20", "--linger", "0.5"}));
  ASSERT_EQ(intruder.wait_exit(30000), 0) << intruder.output;
  // Positive control: the same goal from an enclave that may publish goals is acted on.
  Child sender(as("goal_sender", {bin("hyfcq"), "topic", "pub", "goal", goal_text("42"), "--rate",
                                  "10", "--count", "30", "--linger", "0.5"}));
  EXPECT_TRUE(wait_for(mm, std::regex("goal (id )?42"), 20000)) << mm.output;
  EXPECT_EQ(sender.wait_exit(30000), 0) << sender.output;
  mm.pump(100);
  EXPECT_FALSE(std::regex_search(mm.output, std::regex("goal (id )?41"))) << mm.output;
  stop(mm);
}

TEST_F(SecureDds, ValidIdentityWithoutPermissionCannotWriteRatesSetpoints) {
  // The bridge with an identity that may do everything else fails at start-up.
  Child rogue(as("rogue_bridge", {bin("hyfcq-actuator_bridge"), "--params",
                                  "config/actuator_bridge.yaml", "--name", "actuator_bridge"}));
  ASSERT_EQ(rogue.wait_exit(30000), 1) << rogue.output;
  EXPECT_NE(rogue.output.find("not permitted by the enclave's permissions "
                              "(rt/fmu/in/vehicle_rates_setpoint)"),
            std::string::npos)
      << rogue.output;
  // Positive control: with its own enclave the bridge starts and runs.
  Child bridge(as("actuator_bridge", {bin("hyfcq-actuator_bridge"), "--params",
                                      "config/actuator_bridge.yaml", "--duration", "2"}));
  EXPECT_EQ(bridge.wait_exit(30000), 0) << bridge.output;
  // A tool with a valid identity (allowed to send goals) cannot publish motor commands.
  Child pub(as("goal_sender", {bin("hyfcq"), "topic", "pub", "fmu/in/vehicle_rates_setpoint",
                               "{roll: 0.1, thrust_body: [0, 0, -0.3]}", "--once"}));
  EXPECT_NE(pub.wait_exit(30000), 0) << pub.output;
  EXPECT_NE(pub.output.find("not permitted by the enclave's permissions "
                            "(rt/fmu/in/vehicle_rates_setpoint)"),
            std::string::npos)
      << pub.output;
  EXPECT_EQ(pub.output.find("publishing #1"), std::string::npos) << pub.output;
}

TEST_F(SecureDds, BadCredentialsFailStartUpNamingFileAndReason) {
  Child tampered(as("tampered_talker", {bin("hyfcq-talker"), "--duration", "5"}));
  ASSERT_EQ(tampered.wait_exit(30000), 1) << tampered.output;
  EXPECT_NE(tampered.output.find("tampered_talker/permissions.p7s: bad signature"), std::string::npos)
      << tampered.output;
  EXPECT_NE(tampered.output.find("not started without protection"), std::string::npos);

  Child expired(as("expired_talker", {bin("hyfcq-talker"), "--duration", "5"}));
  ASSERT_EQ(expired.wait_exit(30000), 1) << expired.output;
  EXPECT_NE(expired.output.find("expired_talker/cert.pem: certificate has expired"), std::string::npos)
      << expired.output;

  Child unknown(as("nobody", {bin("hyfcq-talker"), "--duration", "5"}));
  ASSERT_EQ(unknown.wait_exit(30000), 1) << unknown.output;
  EXPECT_NE(unknown.output.find("no enclave 'nobody'"), std::string::npos) << unknown.output;
}

TEST_F(SecureDds, SystemAndDeploymentFilesNameTheKeystore) {
  // A composed system file with `security:`: runs with the enclave, fails without a valid one.
  const fs::path sys = root_ / "talker_system.yaml";
  const auto write_system = [&](const std::string& enclave) {
    std::ofstream(sys, std::ios::trunc)
        << "name: talker\nexecutor: isolated\nduration_s: 1.5\nsecurity: {keystore: keystore"
        << (enclave.empty() ? "" : ", enclave: " + enclave) << "}\n"
        << "components:\n  - {name: talker, plugin: talker}\n";
  };
  write_system("");  // enclave = the system's name, talker
  Child ok(as("", {bin("hyfcq"), "run", sys.string()}));
  EXPECT_EQ(ok.wait_exit(30000), 0) << ok.output;
  write_system("expired_talker");
  Child expired(as("", {bin("hyfcq"), "run", sys.string()}));
  EXPECT_EQ(expired.wait_exit(30000), 1) << expired.output;
  EXPECT_NE(expired.output.find("certificate has expired"), std::string::npos) << expired.output;
  // A deployment whose process has a tampered enclave does not start anything.
  const fs::path dep = root_ / "deployment.yaml";
  std::ofstream(dep) << "security: {keystore: keystore}\nprocesses:\n"
                     << "  - {name: talker, component: talker, args: [--duration, '1']}\n"
                     << "  - {name: bad, component: talker, enclave: tampered_talker}\n";
  Child launch(as("", {bin("hyfcq"), "launch", dep.string()}));
  EXPECT_EQ(launch.wait_exit(30000), 1) << launch.output;
  EXPECT_NE(launch.output.find("process 'bad': DDS-Security enclave 'tampered_talker' is not usable"),
            std::string::npos)
      << launch.output;
  EXPECT_EQ(launch.output.find("started talker"), std::string::npos) << launch.output;
}

}  // namespace
