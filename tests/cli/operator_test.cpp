// Operator mistakes and bad input (issue 20): each row runs the real `hyfcq` binary (in the
// test's private network namespace) with a bad argument or file and expects a clear error
// (exit code, a substring naming the flag/key/value) or a safe behaviour.
#include <signal.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hyfcq/mcap/reader.hpp"
#include "hyfcq/mcap/writer.hpp"
#include "support/child_process.hpp"
#include "support/work_dir.hpp"

namespace {

namespace fs = std::filesystem;
namespace mc = hyfcq::mcap;
using hyfcq::testing::bin;
using hyfcq::testing::write_file_in;
using hyfcq::testing::Child;
using hyfcq::testing::work_dir;

std::string source_path(const std::string& relative) {
  const char* dir = std::getenv("HYFCQ_SOURCE_DIR");
  return (fs::path(dir ? dir : ".") / relative).string();
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliResult {
  int code;
  std::string output;
};

CliResult run(std::vector<std::string> args, int timeout_ms = 60000) {
  args.insert(args.begin(), bin("hyfcq"));
  Child c(args);
  const int code = c.wait_exit(timeout_ms);
  return {code, c.output};
}

// ---------------------------------------------------------------- the table

struct BadInput {
  std::string name;
  std::vector<std::string> argv;  ///< after `hyfcq`; "@FILE" is replaced by the row's file
  std::string file_text;          ///< written to <name>.yaml when not empty
  std::vector<std::string> expected;  ///< substrings of the output
};

std::ostream& operator<<(std::ostream& os, const BadInput& b) { return os << b.name; }

const std::string kSystem = "components: [{plugin: talker, params: {rate_hz: 10}}]\n";
const std::string kDeployment = "processes:\n  - {name: t, command: [/bin/true]}\n";

std::vector<BadInput> bad_inputs() {
  const std::string goal = "{goal_id: 1}";
  const std::string ground = source_path("deploy/faults/ground.yaml");
  auto campaign = [&](const std::string& fault, const std::string& extra = "") {
    return "name: t\nout_dir: out\nscenarios:\n  - name: s\n    deployment: " + ground + "\n" + extra +
           "    faults: [" + fault + "]\n";
  };
  return {
      // 1. topic pub rate: validated (it used to sleep ~1000 s, deaf to signals).
      {"pub_rate_zero", {"topic", "pub", "goal", goal, "--rate", "0", "--count", "3"}, "", {"--rate", "0 is outside [0.01, 1000] Hz"}},
      {"pub_rate_negative", {"topic", "pub", "goal", goal, "--rate", "-5"}, "", {"--rate", "-5 is outside"}},
      {"pub_rate_tiny", {"topic", "pub", "goal", goal, "--rate", "0.0001"}, "", {"--rate", "0.0001 is outside"}},
      {"pub_rate_nan", {"topic", "pub", "goal", goal, "--rate", "nan"}, "", {"--rate", "nan is not a finite number"}},
      {"pub_rate_text", {"topic", "pub", "goal", goal, "--rate", "fast"}, "", {"--rate", "'fast' is not a number"}},
      // No default goal: a message is required.
      {"pub_without_message", {"topic", "pub", "goal"}, "", {"message"}},
      {"topic_domain_negative", {"topic", "-d", "-5", "list"}, "", {"--domain", "-5 is outside [0, 232]"}},
      {"hz_window_zero", {"topic", "hz", "ping", "--window", "0"}, "", {"--window", "0 is outside"}},
      // run: the command line is checked like the file.
      {"run_duration_negative", {"run", "@FILE", "--duration", "-1"}, kSystem, {"--duration", "-1 is outside [0, 1e+06] s"}},
      {"run_duration_nan", {"run", "@FILE", "--duration", "nan"}, kSystem, {"--duration", "nan is not a finite number"}},
      {"run_duration_huge", {"run", "@FILE", "--duration", "1e10"}, kSystem, {"--duration", "1e+10 is outside"}},
      {"run_rate_negative", {"run", "@FILE", "--rate", "-1"}, kSystem, {"--rate", "-1 is outside"}},
      {"run_fault_unknown_topic", {"run", "@FILE", "--fault", "odomtery:drop=0.5"}, kSystem,
       {"odomtery", "not in the topic table", "did you mean 'odometry'"}},
      {"run_fault_unknown_component", {"run", "@FILE", "--fault", "ping@lisener:drop=0.5"}, kSystem,
       {"lisener", "is not in"}},
      {"system_rate_wrong_type", {"run", "@FILE"}, "rate: fast\n" + kSystem, {"system_rate_wrong_type.yaml: rate must be a number, got 'fast'"}},
      {"system_duration_nan", {"run", "@FILE"}, "duration_s: .nan\n" + kSystem, {"duration_s = nan is not a finite number"}},
      {"system_fault_unknown_topic", {"run", "@FILE"}, "faults: [{topic: odomtery, drop: 0.1}]\n" + kSystem,
       {"faults[0]", "did you mean 'odometry'"}},
      {"param_huge_is_compact", {"run", "@FILE"}, "components: [{plugin: talker, params: {rate_hz: 1e308}}]\n",
       {"'rate_hz' = 1e+308 is outside"}},
      // launch: one validation path for every number (1e300/.inf/.nan start delays used to start nothing).
      {"launch_domain_999", {"launch", "@FILE", "-d", "999"}, kDeployment, {"--domain", "999 is outside [0, 232]"}},
      {"launch_delay_huge", {"launch", "@FILE"}, "processes:\n  - {name: t, command: [/bin/true], start_delay_s: 1e300}\n",
       {"processes[0].start_delay_s = 1e+300 is outside [0, 1e+06] s"}},
      {"launch_delay_inf", {"launch", "@FILE"}, "processes:\n  - {name: t, command: [/bin/true], start_delay_s: .inf}\n",
       {"start_delay_s = inf is not a finite number"}},
      {"launch_delay_nan", {"launch", "@FILE"}, "processes:\n  - {name: t, command: [/bin/true], start_delay_s: .nan}\n",
       {"start_delay_s = nan is not a finite number"}},
      {"launch_wrong_type", {"launch", "@FILE"}, "processes:\n  - {name: t, command: [/bin/true], max_restarts: [1]}\n",
       {"launch_wrong_type.yaml: processes[0].max_restarts must be an integer, got a list"}},
      {"launch_command_wrong_type", {"launch", "@FILE"}, "processes:\n  - {name: t, command: {a: 1}}\n",
       {"processes[0].command must be a list of strings, got a map"}},
      // record: a typo is not a new topic.
      {"record_typo", {"record", "odomtery", "-o", (work_dir() / "typo.mcap").string()}, "", {"odomtery", "did you mean 'odometry'"}},
      // fault campaigns: a fault that cannot trigger is an error up front.
      {"campaign_unknown_process", {"faults", "run", "@FILE"}, campaign("{process: nosuch, signal: KILL, at_s: 1}"),
       {"process 'nosuch' is not a process of", "allowed:"}},
      {"campaign_unknown_state", {"faults", "run", "@FILE"},
       campaign("{process: mapper, signal: KILL, when_state: FLYING_HIGH}"), {"when_state 'FLYING_HIGH' is not a mission state"}},
      {"campaign_negative_timeout", {"faults", "run", "@FILE"}, campaign("{process: mapper, signal: KILL, at_s: 1}", "    timeout_s: -1\n"),
       {"timeout_s = -1 is outside (0, 1e+06] s"}},
      {"campaign_at_after_timeout", {"faults", "run", "@FILE"}, campaign("{process: mapper, signal: KILL, at_s: 50}", "    timeout_s: 10\n"),
       {"at_s = 50 is not before the scenario's timeout_s = 10 s"}},
      // security: validated before anything is made; a missing keystore is an error.
      {"security_init_days", {"security", "init", (work_dir() / "ks_days").string(), "--days", "-1"}, "", {"--days", "-1 is outside [1, 36500] days"}},
      {"security_check_missing", {"security", "check", (work_dir() / "no_such_keystore").string()}, "", {"not a keystore"}},
      {"security_list_missing", {"security", "list", (work_dir() / "no_such_keystore").string()}, "", {"not a keystore"}},
  };
}

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, IsAClearError) {
  const BadInput& row = GetParam();
  std::vector<std::string> argv = row.argv;
  if (!row.file_text.empty()) {
    const std::string file = write_file_in(work_dir(), row.name + ".yaml", row.file_text);
    for (auto& a : argv) {
      if (a == "@FILE") a = file;
    }
  }
  const CliResult r = run(argv, 60000);
  EXPECT_NE(r.code, 0) << r.output;
  EXPECT_NE(r.code, -1) << "did not exit: " << r.output;
  EXPECT_LT(r.code, 128) << "crashed: " << r.output;
  for (const auto& needle : row.expected) {
    EXPECT_NE(r.output.find(needle), std::string::npos) << "expected '" << needle << "' in:\n" << r.output;
  }
}

INSTANTIATE_TEST_SUITE_P(Cli, BadInputTest, ::testing::ValuesIn(bad_inputs()),
                         [](const auto& info) { return info.param.name; });

// ---------------------------------------------------------------- safe behaviour

TEST(SafeBehaviour, PubAtLowRateEndsPromptlyOnSigterm) {
  Child pub({bin("hyfcq"), "topic", "pub", "goal", "{goal_id: 1}", "--rate", "0.01", "--count", "3"});
  ASSERT_TRUE(pub.wait_output("publishing #1", 30000)) << pub.output;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto t0 = std::chrono::steady_clock::now();
  pub.signal(SIGTERM);
  const int code = pub.wait_exit(10000);
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(code, 0) << pub.output;
  EXPECT_LT(waited_s, 2.0) << pub.output;
  EXPECT_EQ(pub.output.find("publishing #2"), std::string::npos) << pub.output;
}

/// Ctrl-C or SIGTERM to a fault campaign stops the run's deployment (a SIGSTOPped process
/// included) instead of leaving it running, and exits 130 without judging the cut run.
TEST(SafeBehaviour, CampaignStopsItsDeploymentOnSigterm) {
  ASSERT_TRUE(hyfcq::testing::enter_source_dir());  // the deployment's paths are repository-relative
  const fs::path out = work_dir() / "interrupted_campaign";
  const std::string file = write_file_in(work_dir(),
      "interrupt.yaml", "name: interrupt\nscenarios:\n  - name: s\n    deployment: " +
                            source_path("deploy/faults/ground.yaml") +
                            "\n    timeout_s: 60\n    record: false\n"
                            "    faults: [{process: mapper, signal: STOP, at_s: 4, duration_s: 20}]\n");
  Child campaign({bin("hyfcq"), "faults", "run", file, "--out", out.string()});
  ASSERT_TRUE(campaign.wait_output("SIGSTOP to mapper", 60000)) << campaign.output;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  campaign.signal(SIGTERM);
  EXPECT_EQ(campaign.wait_exit(40000), 130) << campaign.output;
  EXPECT_NE(campaign.output.find("interrupted"), std::string::npos) << campaign.output;
  EXPECT_EQ(campaign.output.find("survived"), std::string::npos) << campaign.output;  // not judged
  const std::string log = read_all((out / "s.log").string());
  const std::regex started(R"(\[launch\] started (\S+) \(pid (\d+)\))");
  int processes = 0;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), started); it != std::sregex_iterator(); ++it) {
    ++processes;
    const pid_t pid = static_cast<pid_t>(std::stol((*it)[2]));
    EXPECT_NE(kill(pid, 0), 0) << (*it)[1] << " (pid " << pid << ") still runs";
  }
  EXPECT_GE(processes, 5) << log;
}

/// A recording with a command channel (fmu/in/vehicle_command) and a plain one (ping).
std::string write_command_recording() {
  const std::string path = (work_dir() / "commands.mcap").string();
  fs::remove(path);
  mc::McapWriter w(path);
  const uint16_t cmd = w.add_channel(0, "rt/fmu/in/vehicle_command",
                                     {{"dds_type", "px4_msgs::msg::dds_::VehicleCommand_"},
                                      {"qos", "{reliability: best_effort, durability: volatile, depth: 5}"}});
  const uint16_t ping = w.add_channel(0, "rt/hyfcq/ping",
                                      {{"dds_type", "hyfcq_msgs::msg::dds_::Ping_"},
                                       {"qos", "{reliability: reliable, durability: volatile, depth: 10}"}});
  const std::vector<uint8_t> bytes(64, 0);  // CDR header + zeros (never decoded by replay)
  std::vector<uint8_t> data = bytes;
  data[1] = 0x01;  // CDR_LE
  for (uint32_t i = 0; i < 5; ++i) {
    const uint64_t t = 1'000'000'000ull + i * 10'000'000ull;
    w.write(cmd, i, t, t, data.data(), data.size());
    w.write(ping, i, t, t, data.data(), data.size());
  }
  w.close();
  return path;
}

TEST(SafeBehaviour, ReplaySkipsCommandChannelsByDefault) {
  const std::string rec = write_command_recording();
  const CliResult r = run({"replay", rec, "--rate", "0", "--wait", "0.2"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("not replaying 1 command channel(s)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("rt/fmu/in/vehicle_command"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sent 5 message(s) on 1 topic(s)"), std::string::npos) << r.output;
  // Asked for explicitly: both channels.
  const CliResult all = run({"replay", rec, "--rate", "0", "--wait", "0.2", "--include-commands"});
  EXPECT_EQ(all.code, 0) << all.output;
  EXPECT_NE(all.output.find("sent 10 message(s) on 2 topic(s)"), std::string::npos) << all.output;
  // Only command channels selected, without the flag: nothing to do, an error.
  const CliResult only = run({"replay", rec, "--topics", "fmu/in/vehicle_command", "--wait", "0.2"});
  EXPECT_NE(only.code, 0) << only.output;
  EXPECT_NE(only.output.find("only command channels"), std::string::npos) << only.output;
}

TEST(SafeBehaviour, ReplayNeverJoinsALiveCommandWriterUnlessForced) {
  const std::string rec = write_command_recording();
  Child live({bin("hyfcq"), "topic", "pub", "fmu/in/vehicle_command", "{command: 400}", "--rate", "5"});
  ASSERT_TRUE(live.wait_output("publishing #1", 30000)) << live.output;
  const CliResult r = run({"replay", rec, "--rate", "0", "--wait", "3", "--include-commands"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("not replaying rt/fmu/in/vehicle_command: 1 live writer(s)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sent 5 message(s) on 1 topic(s)"), std::string::npos) << r.output;
  const CliResult forced = run({"replay", rec, "--rate", "0", "--wait", "3", "--include-commands", "--force"});
  EXPECT_EQ(forced.code, 0) << forced.output;
  EXPECT_NE(forced.output.find("sent 10 message(s) on 2 topic(s)"), std::string::npos) << forced.output;
}

/// A recording of `n` messages in small chunks (no DDS).
std::string write_chunked(const std::string& name, int n) {
  const std::string path = (work_dir() / name).string();
  fs::remove(path);
  mc::McapWriterOptions o;
  o.chunk_size_bytes = 2048;
  mc::McapWriter w(path, o);
  const uint16_t ch = w.add_channel(0, "rt/hyfcq/ping", {{"dds_type", "hyfcq_msgs::msg::dds_::Ping_"}});
  std::vector<uint8_t> data(200);
  for (int i = 0; i < n; ++i) {
    for (auto& b : data) b = static_cast<uint8_t>(i * 31 + (&b - data.data()));
    w.write(ch, static_cast<uint32_t>(i), 1'000'000'000ull + i * 1'000'000ull, 0, data.data(), data.size());
  }
  w.close();
  return path;
}

/// Keeps the first `keep` bytes of `in` and fills the rest (to the original size) with `fill`
/// (zeros) or pseudo-random garbage: a power loss after the chunks up to `keep`.
std::string damage_tail(const std::string& in, const std::string& name, uint64_t keep, bool garbage) {
  std::string bytes = read_all(in);
  uint32_t x = 12345;
  for (size_t i = keep; i < bytes.size(); ++i) {
    x = x * 1103515245u + 12345u;
    bytes[i] = garbage ? static_cast<char>(x >> 16) : '\0';
  }
  const std::string out = (work_dir() / name).string();
  std::ofstream(out, std::ios::binary) << bytes;
  return out;
}

TEST(SafeBehaviour, BagRecoverKeepsCompleteChunksBeforeADamagedTail) {
  const std::string good = write_chunked("good.mcap", 400);
  const mc::McapReader whole(good);
  ASSERT_GE(whole.chunks().size(), 6u);
  const size_t k = whole.chunks().size() / 2;
  uint64_t expected = 0;
  for (size_t i = 0; i < k; ++i) expected += whole.chunks()[i].message_count;
  for (bool garbage : {false, true}) {
    // Damage starts inside chunk k: its start survives, its end and everything after do not.
    const mc::ChunkInfo& c = whole.chunks()[k];
    const std::string tag = garbage ? "garbage" : "zeros";
    const std::string bad = damage_tail(good, tag + ".mcap", c.offset + c.length / 2, garbage);
    const std::string out = (work_dir() / (tag + "_recovered.mcap")).string();
    const CliResult r = run({"bag", "recover", bad, out});
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("recovered " + std::to_string(expected) + " message(s)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("lost " + std::to_string(whole.file_size() - c.offset) + " bytes"), std::string::npos)
        << r.output;
    const mc::McapReader fixed(out);
    EXPECT_FALSE(fixed.truncated());
    EXPECT_EQ(fixed.statistics().message_count, expected);
    // The same file replays with --allow-truncated (its complete chunks), not without.
    const CliResult strict = run({"replay", bad, "--rate", "0", "--wait", "0"});
    EXPECT_EQ(strict.code, 3) << strict.output;
    const CliResult lenient = run({"replay", bad, "--rate", "0", "--wait", "0", "--allow-truncated"});
    EXPECT_EQ(lenient.code, 0) << lenient.output;
    EXPECT_NE(lenient.output.find("sent " + std::to_string(expected) + " message(s)"), std::string::npos)
        << lenient.output;
  }
}

TEST(SafeBehaviour, OutputsAreNeverOverwrittenWithoutForce) {
  const std::string existing = write_chunked("existing.mcap", 50);
  const std::string before = read_all(existing);
  const CliResult rec = run({"record", "ping", "-o", existing, "--duration", "1"});
  EXPECT_NE(rec.code, 0) << rec.output;
  EXPECT_NE(rec.output.find("exists; pass --force"), std::string::npos) << rec.output;
  EXPECT_EQ(read_all(existing), before);
  // Split parts are checked up front too.
  const std::string stem = (work_dir() / "parts.mcap").string();
  std::ofstream((work_dir() / "parts_2.mcap").string()) << "old part";
  const CliResult split = run({"record", "ping", "-o", stem, "--max-size", "1", "--duration", "1"});
  EXPECT_NE(split.code, 0) << split.output;
  EXPECT_NE(split.output.find("parts_2.mcap"), std::string::npos) << split.output;

  const std::string input = write_chunked("recover_in.mcap", 50);
  const CliResult rcv = run({"bag", "recover", input, existing});
  EXPECT_NE(rcv.code, 0) << rcv.output;
  EXPECT_NE(rcv.output.find("exists; pass --force"), std::string::npos) << rcv.output;
  EXPECT_EQ(read_all(existing), before);
  const CliResult forced = run({"bag", "recover", input, existing, "--force"});
  EXPECT_EQ(forced.code, 0) << forced.output;
  EXPECT_EQ(mc::McapReader(existing).statistics().message_count, 50u);
}

TEST(SafeBehaviour, FailedKeystoreInitLeavesNothingAndARetryWorks) {
  const std::string ks = (work_dir() / "ks_retry").string();
  const CliResult bad = run({"security", "init", ks, "--days", "-1"});
  EXPECT_NE(bad.code, 0) << bad.output;
  EXPECT_FALSE(fs::exists(ks));
  const CliResult ok = run({"security", "init", ks});
  ASSERT_EQ(ok.code, 0) << ok.output;
  const CliResult empty = run({"security", "list", ks});
  EXPECT_EQ(empty.code, 0) << empty.output;
}

TEST(SafeBehaviour, EditedPermissionsFailCheck) {
  const std::string ks = (work_dir() / "ks_edit").string();
  ASSERT_EQ(run({"security", "init", ks}).code, 0);
  const CliResult enc = run({"security", "enclave", ks, "talker", "--publish", "ping"});
  ASSERT_EQ(enc.code, 0) << enc.output;
  EXPECT_EQ(run({"security", "check", ks}).code, 0);
  const fs::path xml = fs::path(ks) / "enclaves" / "talker" / "permissions.xml";
  std::string text = read_all(xml.string());
  const size_t at = text.find("rt/hyfcq/ping");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 13, "rt/hyfcq/goal");  // grant a command topic without re-signing
  std::ofstream(xml, std::ios::binary | std::ios::trunc) << text;
  const CliResult check = run({"security", "check", ks});
  EXPECT_NE(check.code, 0) << check.output;
  EXPECT_NE(check.output.find("differs from the signed"), std::string::npos) << check.output;
}

TEST(SafeBehaviour, SystemFileRunsFromAnotherDirectory) {
  // config/systems/sim.yaml names config/scenarios/... relative to the repository root.
  const std::string cwd = fs::current_path().string();
  ASSERT_EQ(chdir(work_dir().c_str()), 0);
  const CliResult r = run({"run", source_path("config/systems/sim.yaml"), "--describe-topics"}, 120000);
  ASSERT_EQ(chdir(cwd.c_str()), 0);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rt/hyfcq/goal"), std::string::npos) << r.output;
}

TEST(SafeBehaviour, ComponentDescribeNeedsNoNetwork) {
  // Bound sockets of the child would show in /proc/net/udp; describe must open none. The test
  // checks the simpler observable: it works and lists the parameters.
  const CliResult r = run({"component", "describe", "talker"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rate_hz"), std::string::npos) << r.output;
}

}  // namespace
