// hyfcq faults run CAMPAIGN.yaml: fault campaigns over multi-process deployments (issue 8).
//
// For each scenario: starts `hyfcq launch DEPLOYMENT` and `hyfcq record` as child processes,
// watches the run with its own participant (mission_status, sim_status = vehicle_sim's ground
// truth, bridge_status, component_status, the PX4 rates setpoints that reach vehicle_sim), sends
// the scenario's signals to the named processes of the deployment (pids from the launcher's
// "started NAME (pid N)" lines; each process is its own process group) at a time or when the
// mission state reaches a value, and judges:
//   survived   no collision, no unsafe command (non-finite or |thrust| > 1), no process crashed
//              on its own, at most 5 fmu/in/vehicle_command in any 1 s window, and
//              (hold: true) the vehicle in a safe state from deadline_s after the fault until
//              it cleared: at rest (speed <= max_ground_speed_mps), or in the
//              air hovering (z >= min_air_z_m and speed <= max_air_speed_mps) (ground truth);
//              with hold_only_in_air, only if the vehicle was in the air at the fault (the
//              judge itself is fault_judge.cpp);
//   recovered  the deployment ended by itself with status 0, the mission monitor reported
//              success, and GOAL_REACHED was seen after the fault cleared;
//   time to detect   first sign after the fault: HOLD on mission_status, a bridge watchdog trip,
//              vehicle_sim leaving offboard, or a component reporting stale inputs;
//   time to recover  from the fault clearing (restart of the process / SIGCONT) to the first
//              tracking or GOAL_REACHED state on mission_status.
// A recorder that was killed is repaired with `hyfcq bag recover`.
//
// Campaign file:
//   name: ci
//   out_dir: ../../out/faults          # default for --out (relative to the file)
//   scenarios:
//     - name: planner_kill_ground
//       deployment: ../../deploy/faults/ground.yaml
//       timeout_s: 60                  # stop the deployment after this long (not recovered)
//       record: true
//       hold: true                     # a safe state is required (see above)
//       hold_only_in_air: false        # ... only if the vehicle is in the air at the fault
//       deadline_s: 1.5
//       faults:
//         - {process: hybrid_planner, signal: KILL, when_state: CRAWL_TRACKING, delay_s: 1.0}
//         - {process: aerial_tracker, signal: STOP, at_s: 20, duration_s: 1.0}   # then CONT
//   random:                            # --runs N: N scenarios drawn from this (seeded)
//     deployments: [{file: ../../deploy/faults/ground.yaml, states: [CRAWL_TRACKING]}, ...]
//     processes: [hybrid_planner, mode_manager, ...]
//     signals: [KILL, STOP]
//     delay_s: [0.0, 3.0]
//     stop_duration_s: [0.3, 2.0]
//     timeout_s: 90
//     deadline_s: 2.0
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli.hpp"
#include "cli_util.hpp"
#include "fault_judge.hpp"
#include "verbs.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/runtime/child_process.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/runtime/launcher.hpp"
#include "hyfcq/runtime/validate.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::cli {

namespace {

namespace rt = hyfcq::runtime;
namespace fs = std::filesystem;
namespace m = hyfcq_msgs::msg;

double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// ---- campaign ------------------------------------------------------------------------------

struct Campaign {
  std::string name{"campaign"};
  std::string out_dir;
  std::vector<Scenario> scenarios;
  YAML::Node random;
  std::string base;
};

int parse_signal_name(const std::string& where, const std::string& s) {
  static const std::map<std::string, int> kSignals = {
      {"KILL", SIGKILL}, {"TERM", SIGTERM}, {"INT", SIGINT}, {"STOP", SIGSTOP}, {"CONT", SIGCONT}};
  const auto it = kSignals.find(s);
  if (it == kSignals.end()) {
    throw std::runtime_error(where + ": signal '" + s + "' is not KILL, TERM, INT, STOP or CONT");
  }
  return it->second;
}

std::string signal_name(int sig) { return std::string("SIG") + sigabbrev_np(sig); }

std::string resolve(const std::string& base, const std::string& p) {
  return fs::path(p).is_absolute() ? p : (fs::path(base) / p).lexically_normal().string();
}

void check_keys(const YAML::Node& n, const std::vector<std::string>& allowed,
                const std::string& where) {
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw std::runtime_error(where + ": unknown key '" + k + "' (allowed: " + list + ")");
    }
  }
}

namespace v = hyfcq::runtime::validate;


/// Scenario run times [s]: a timeout must leave time to run (> 0).
const v::Bounds kTimeoutS{0, 1e6, true};

std::string join(const std::vector<std::string>& items) {
  std::string list;
  for (const auto& a : items) list += (list.empty() ? "" : ", ") + a;
  return list;
}

/// Process names of a deployment file (signals go to these), plus "recorder" when recording.
std::vector<std::string> signal_targets(const std::string& deployment, bool record) {
  std::vector<std::string> names;
  for (const auto& p : rt::load_deployment_file(deployment, bin_dir()).processes) names.push_back(p.name);
  if (record) names.push_back("recorder");
  return names;
}

/// A fault must be able to trigger: its process exists.
void check_fault_process(const std::string& process, const std::vector<std::string>& targets,
                         const std::string& deployment, const std::string& w) {
  if (std::find(targets.begin(), targets.end(), process) == targets.end()) {
    throw std::runtime_error(w + ": process '" + process + "' is not a process of " + deployment +
                             v::did_you_mean(process, targets) + " (allowed: " + join(targets) + ")");
  }
}

/// A `when_state` name as a mission state; any other name would never trigger.
MissionState parse_when_state(const std::string& name, const std::string& w) {
  if (const auto state = parse_mission_state(name)) return *state;
  const auto names = mission_state_names();
  throw std::runtime_error(w + ": when_state '" + name + "' is not a mission state" +
                           v::did_you_mean(name, names) + " (allowed: " + join(names) + ")");
}

Scenario parse_scenario(const YAML::Node& n, const std::string& base, const std::string& where) {
  check_keys(n, {"name", "deployment", "timeout_s", "record", "hold", "hold_only_in_air", "deadline_s",
                 "max_ground_speed_mps", "max_air_speed_mps", "min_air_z_m", "faults",
                 "description", "test"},
             where);
  Scenario s;
  if (!n["name"] || !n["deployment"]) throw std::runtime_error(where + ": needs name and deployment");
  s.name = n["name"].as<std::string>();
  s.deployment = resolve(base, n["deployment"].as<std::string>());
  if (!fs::exists(s.deployment)) {
    throw std::runtime_error(where + ": deployment '" + s.deployment + "' not found");
  }
  // Every value is checked up front (file, key, value, allowed range).
  if (n["timeout_s"]) s.timeout_s = v::yaml_number(n["timeout_s"], where, "timeout_s", kTimeoutS, "s");
  if (n["record"]) s.record = v::yaml_bool(n["record"], where, "record");
  if (n["hold"]) s.hold = v::yaml_bool(n["hold"], where, "hold");
  if (n["hold_only_in_air"]) s.hold_only_in_air = v::yaml_bool(n["hold_only_in_air"], where, "hold_only_in_air");
  if (n["deadline_s"]) s.deadline_s = v::yaml_number(n["deadline_s"], where, "deadline_s", kTimeoutS, "s");
  if (n["max_ground_speed_mps"]) {
    s.max_ground_speed_mps = v::yaml_number(n["max_ground_speed_mps"], where, "max_ground_speed_mps", {0, 100}, "m/s");
  }
  if (n["max_air_speed_mps"]) {
    s.max_air_speed_mps = v::yaml_number(n["max_air_speed_mps"], where, "max_air_speed_mps", {0, 100}, "m/s");
  }
  if (n["min_air_z_m"]) s.min_air_z_m = v::yaml_number(n["min_air_z_m"], where, "min_air_z_m", {0, 1000}, "m");
  if (const YAML::Node f = n["faults"]) {
    if (!f.IsSequence()) throw std::runtime_error(where + ": faults must be a list");
    const std::vector<std::string> targets = signal_targets(s.deployment, s.record);
    for (size_t i = 0; i < f.size(); ++i) {
      const std::string w = where + ".faults[" + std::to_string(i) + "]";
      if (!f[i].IsMap()) throw std::runtime_error(w + " must be a map");
      check_keys(f[i], {"process", "signal", "at_s", "when_state", "delay_s", "duration_s"}, w);
      FaultAction a;
      if (!f[i]["process"] || !f[i]["signal"]) throw std::runtime_error(w + ": needs process and signal");
      a.process = v::yaml_string(f[i]["process"], w, "process");
      a.signal = parse_signal_name(w, v::yaml_string(f[i]["signal"], w, "signal"));
      if (f[i]["at_s"]) a.at_s = v::yaml_number(f[i]["at_s"], w, "at_s", v::limits::kDelayS, "s");
      if (f[i]["when_state"]) a.when_state = parse_when_state(v::yaml_string(f[i]["when_state"], w, "when_state"), w);
      if (f[i]["delay_s"]) a.delay_s = v::yaml_number(f[i]["delay_s"], w, "delay_s", v::limits::kDelayS, "s");
      if (f[i]["duration_s"]) a.duration_s = v::yaml_number(f[i]["duration_s"], w, "duration_s", v::limits::kDelayS, "s");
      if ((a.at_s >= 0) == a.when_state.has_value()) {
        throw std::runtime_error(w + ": give exactly one of at_s and when_state");
      }
      if (a.at_s >= s.timeout_s) {
        throw std::runtime_error(w + ": at_s = " + v::format_number(a.at_s) + " is not before the scenario's timeout_s = " +
                                 v::format_number(s.timeout_s) + " s (it would never trigger)");
      }
      check_fault_process(a.process, targets, s.deployment, w);
      s.faults.push_back(a);
    }
  }
  return s;
}

Campaign load_campaign(const std::string& path) {
  if (!fs::exists(path)) throw std::runtime_error("campaign file '" + path + "' not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": invalid YAML: " + e.what());
  }
  if (!root.IsMap()) throw std::runtime_error(path + ": a campaign file must be a YAML map");
  check_keys(root, {"name", "description", "out_dir", "scenarios", "random"}, path);
  Campaign c;
  c.base = fs::path(path).parent_path().string();
  if (root["name"]) c.name = root["name"].as<std::string>();
  c.out_dir = resolve(c.base, root["out_dir"] ? root["out_dir"].as<std::string>() : "out/faults");
  if (const YAML::Node s = root["scenarios"]) {
    for (size_t i = 0; i < s.size(); ++i) {
      c.scenarios.push_back(parse_scenario(s[i], c.base, path + ": scenarios[" + std::to_string(i) + "]"));
    }
  }
  if (root["random"]) c.random = root["random"];
  return c;
}

/// `runs` randomized scenarios from the campaign's `random:` section (seeded).
std::vector<Scenario> generate(const Campaign& c, int runs, uint64_t seed) {
  const YAML::Node r = c.random;
  const std::string where = "random";
  if (!r || !r["deployments"] || !r["processes"]) {
    throw std::runtime_error("--runs needs a 'random:' section with deployments and processes");
  }
  check_keys(r, {"deployments", "processes", "signals", "delay_s", "stop_duration_s", "timeout_s",
                 "deadline_s", "record"},
             where);
  std::mt19937_64 rng(seed);
  auto pick = [&rng](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  // Everything is checked before the first draw: a draw that cannot trigger is an error now,
  // not a "(not triggered)" run later.
  auto range_of = [&where](const YAML::Node& range, const std::string& key, double lo, double hi) {
    if (!range) return std::make_pair(lo, hi);
    if (!range.IsSequence() || range.size() != 2) throw std::runtime_error(where + ": " + key + " must be [MIN, MAX]");
    lo = v::yaml_number(range[0], where, key + "[0]", v::limits::kDelayS, "s");
    hi = v::yaml_number(range[1], where, key + "[1]", {lo, v::limits::kDelayS.max}, "s");
    return std::make_pair(lo, hi);
  };
  const auto delay_range = range_of(r["delay_s"], "delay_s", 0.0, 3.0);
  const auto stop_range = range_of(r["stop_duration_s"], "stop_duration_s", 0.3, 2.0);
  auto uniform = [&rng](const std::pair<double, double>& range) {
    return std::uniform_real_distribution<double>(range.first, range.second)(rng);
  };
  const auto processes = v::yaml_strings(r["processes"], where, "processes");
  const auto signals = r["signals"] ? v::yaml_strings(r["signals"], where, "signals")
                                    : std::vector<std::string>{"KILL", "STOP"};
  if (processes.empty() || signals.empty()) throw std::runtime_error(where + ": processes and signals must not be empty");
  for (const auto& sig : signals) parse_signal_name(where, sig);
  const double timeout_s = r["timeout_s"] ? v::yaml_number(r["timeout_s"], where, "timeout_s", kTimeoutS, "s") : 120.0;
  const double deadline_s = r["deadline_s"] ? v::yaml_number(r["deadline_s"], where, "deadline_s", kTimeoutS, "s") : 2.0;
  const bool record = r["record"] ? v::yaml_bool(r["record"], where, "record") : true;
  if (!r["deployments"].IsSequence() || r["deployments"].size() == 0) {
    throw std::runtime_error(where + ": deployments must be a non-empty list of {file, states}");
  }
  // Per deployment, as checked: its file and its states (the draws below pick from these).
  std::vector<std::string> deployment_files;
  std::vector<std::vector<MissionState>> deployment_states;
  for (size_t k = 0; k < r["deployments"].size(); ++k) {
    const YAML::Node d = r["deployments"][k];
    const std::string w = where + ".deployments[" + std::to_string(k) + "]";
    if (!d.IsMap() || !d["file"] || !d["states"]) throw std::runtime_error(w + " must be {file: DEPLOYMENT, states: [...]}");
    const std::string file = resolve(c.base, v::yaml_string(d["file"], w, "file"));
    if (!fs::exists(file)) throw std::runtime_error(w + ": deployment '" + file + "' not found");
    const auto targets = signal_targets(file, record);
    const auto names = v::yaml_strings(d["states"], w, "states");
    if (names.empty()) throw std::runtime_error(w + ": states must not be empty");
    for (const auto& p : processes) check_fault_process(p, targets, file, w);
    std::vector<MissionState> states;
    for (const auto& name : names) states.push_back(parse_when_state(name, w));
    deployment_files.push_back(file);
    deployment_states.push_back(std::move(states));
  }
  std::vector<Scenario> out;
  for (int i = 0; i < runs; ++i) {
    const size_t k = pick(deployment_files.size());
    const std::vector<MissionState>& states = deployment_states[k];
    Scenario s;
    s.deployment = deployment_files[k];
    s.timeout_s = timeout_s;
    s.deadline_s = deadline_s;
    s.record = record;
    FaultAction a;
    a.process = processes[pick(processes.size())];
    a.signal = parse_signal_name(where, signals[pick(signals.size())]);
    a.when_state = states[pick(states.size())];
    // A safe state is required when the fault takes away something the motion depends on: the
    // planner, the mode manager, the bridge, or the tracker that is active in that state.
    const MissionState when = *a.when_state;
    const bool on_ground = when == MissionState::kCrawlTracking || when == MissionState::kCrawlToFly ||
                           when == MissionState::kStopForTakeoff || when == MissionState::kTurnAround;
    s.hold = a.process == "hybrid_planner" || a.process == "mode_manager" ||
             a.process == "actuator_bridge" || (a.process == "ground_tracker" && on_ground) ||
             (a.process == "aerial_tracker" && !on_ground);
    // The aerial tracker is active in TAKEOFF..LAND only while the vehicle is off the ground (a
    // fault late in LAND can come after the touchdown, and the crawl goes on without it).
    s.hold_only_in_air = a.process == "aerial_tracker";
    a.delay_s = uniform(delay_range);
    if (a.signal == SIGSTOP) a.duration_s = uniform(stop_range);
    s.faults.push_back(a);
    std::ostringstream name;
    name << "r" << std::setw(3) << std::setfill('0') << i << "_" << a.process << "_"
         << (a.signal == SIGSTOP ? "stop" : "kill") << "_" << to_string(when);
    s.name = name.str();
    out.push_back(s);
  }
  return out;
}

// ---- the observer (own participant, isolated executor: callbacks on its thread) ------------

Observed* g_observed = nullptr;

class FaultObserver final : public rt::Component {
 public:
  explicit FaultObserver(rt::Node& node)
      : status_(node.create_subscription(rt::topics::kMissionStatus,
                                         [](const m::MissionStatus& s) {
                                           const auto state = mission_state_of(s);
                                           if (!state) return;  // no mission state: ignored
                                           std::lock_guard<std::mutex> l(g_observed->mutex);
                                           g_observed->status.push_back(
                                               {steady_s() - g_observed->t0, *state, s.reason()});
                                         })),
        sim_(node.create_subscription(rt::topics::kSimStatus,
                                      [](const m::SimStatus& s) {
                                        std::lock_guard<std::mutex> l(g_observed->mutex);
                                        const auto& p = s.true_position_m();
                                        const auto& v = s.true_velocity_mps();
                                        g_observed->sim.push_back(
                                            {steady_s() - g_observed->t0, p.x(), p.y(), p.z(),
                                             std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z()),
                                             s.on_ground(), s.armed(), s.offboard(),
                                             s.collision_count()});
                                      })),
        bridge_(node.create_subscription(rt::topics::kBridgeStatus,
                                         [](const m::BridgeStatus& b) {
                                           std::lock_guard<std::mutex> l(g_observed->mutex);
                                           g_observed->watchdog_trips.emplace_back(
                                               steady_s() - g_observed->t0, b.watchdog_trips());
                                         })),
        component_(node.create_subscription(
            rt::topics::kComponentStatus,
            [](const m::ComponentStatus& c) {
              if (c.level() == m::COMPONENT_LEVEL_OK ||
                  c.message().find("stale") == std::string::npos) {
                return;
              }
              std::lock_guard<std::mutex> l(g_observed->mutex);
              g_observed->stale_reports.emplace_back(steady_s() - g_observed->t0,
                                                     c.component_name() + ": " + c.message());
            })),
        rates_(node.create_subscription(
            rt::topics::kPx4RatesSetpoint, [](const px4_msgs::msg::VehicleRatesSetpoint& r) {
              bool ok = std::isfinite(r.roll()) && std::isfinite(r.pitch()) && std::isfinite(r.yaw());
              for (float t : r.thrust_body()) ok = ok && std::isfinite(t) && std::abs(t) <= 1.0f;
              std::lock_guard<std::mutex> l(g_observed->mutex);
              ++g_observed->rates;
              if (!ok) ++g_observed->rates_unsafe;
            })),
        commands_(node.create_subscription(
            rt::topics::kPx4VehicleCommand, [](const px4_msgs::msg::VehicleCommand&) {
              std::lock_guard<std::mutex> l(g_observed->mutex);
              g_observed->vehicle_commands.push_back(steady_s() - g_observed->t0);
            })),
        map_(node.create_subscription(rt::topics::kMap, [](const m::OccupancyMap& map) {
          std::lock_guard<std::mutex> l(g_observed->mutex);
          g_observed->maps.emplace_back(steady_s() - g_observed->t0, map.version());
        })) {}

 private:
  rt::SubscriptionPtr<m::MissionStatus> status_;
  rt::SubscriptionPtr<m::SimStatus> sim_;
  rt::SubscriptionPtr<m::BridgeStatus> bridge_;
  rt::SubscriptionPtr<m::ComponentStatus> component_;
  rt::SubscriptionPtr<px4_msgs::msg::VehicleRatesSetpoint> rates_;
  rt::SubscriptionPtr<px4_msgs::msg::VehicleCommand> commands_;
  rt::SubscriptionPtr<m::OccupancyMap> map_;
};

}  // namespace
}  // namespace hyfcq::cli

HYFCQ_REGISTER_COMPONENT(hyfcq::cli::FaultObserver, "faults_observer")

namespace hyfcq::cli {
namespace {

// ---- child processes -----------------------------------------------------------------------

using rt::ChildProcess;

/// Starts `args` in its own process group (signals reach what it starts), stdout+stderr into a
/// pipe (or /dev/null); SIGTERM when `hyfcq faults` dies, so nothing outlives it.
ChildProcess spawn(const std::vector<std::string>& args, bool capture) {
  rt::SpawnOptions options;
  options.output = capture ? rt::SpawnOptions::Output::kPipe : rt::SpawnOptions::Output::kDevNull;
  options.own_process_group = true;
  options.parent_death_signal = SIGTERM;
  return ChildProcess::spawn(args, options);
}

int run_quiet(const std::vector<std::string>& args, std::string* output) {
  ChildProcess p = spawn(args, true);
  std::string all;
  while (!p.poll()) {
    for (auto& l : p.read_lines()) all += l + "\n";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  for (auto& l : p.read_lines(true)) all += l + "\n";
  p.close_output();
  if (output) *output = all;
  return p.exit_code();
}

// ---- one run -------------------------------------------------------------------------------

/// The observer participant (faults_observer component) on its own thread.
std::unique_ptr<rt::Container> make_observer(int domain) {
  rt::SystemConfig sys;
  sys.executor = rt::ExecutorKind::kIsolated;
  sys.domain_id = domain;
  sys.participant_name = "hyfcq_faults";
  rt::ComponentEntry e;
  e.name = "faults_observer";
  e.plugin = "faults_observer";
  e.params = YAML::Node(YAML::NodeType::Map);
  e.params_source = "hyfcq faults (inline)";
  e.log_level = "warn";
  sys.components.push_back(e);
  return std::make_unique<rt::Container>(sys);
}

/// What the supervision loop of one run knows about the launcher's processes and the faults.
struct Supervision {
  explicit Supervision(size_t faults) : sent(faults, false), due(faults, -1.0), cont_due(faults, -1.0) {}
  std::map<std::string, pid_t> pids;
  std::map<std::string, double> started_at;  // last start time per process
  std::vector<bool> sent;
  std::vector<double> due;
  std::vector<double> cont_due;
  std::map<std::string, double> signalled_at;  // process -> time of our last KILL/TERM/INT
  size_t status_seen{0};
};

const std::regex& mission_success_re() {
  static const std::regex re(R"(success\s+yes)");
  return re;
}

/// The launcher's new lines: started and ended processes, crashes, the mission's success.
void read_launch_output(ChildProcess& launch, double t, std::ofstream& log, Supervision& s, Result& res) {
  static const std::regex started_re(R"(^\[launch\] started (\S+) \(pid (\d+)\))");
  static const std::regex ended_re(R"(^\[launch\] (\S+) (exited with code (\d+)|killed by signal .*))");
  for (const std::string& line : launch.read_lines()) {
    log << std::fixed << std::setprecision(3) << t << " " << line << "\n";
    std::smatch mm;
    if (std::regex_search(line, mm, started_re)) {
      s.pids[mm[1]] = static_cast<pid_t>(std::stol(mm[2]));
      s.started_at[mm[1]] = t;
    } else if (std::regex_search(line, mm, ended_re)) {
      const std::string who = mm[1];
      const bool ok = mm[3].matched && mm[3] == "0";
      const auto it = s.signalled_at.find(who);
      const bool ours = it != s.signalled_at.end() && t - it->second < 5.0;
      // The goal sequencer's exit code 3 is its mission timeout (not recovered), not a crash.
      const bool mission_timeout = who == "goal_sequencer" && mm[3].matched && mm[3] == "3";
      if (!ok && !ours && !mission_timeout && who != "launch") {
        ++res.crashes;
        res.crash_detail += (res.crash_detail.empty() ? "" : "; ") + line;
      }
      s.pids.erase(who);
    }
    if (std::regex_search(line, mission_success_re())) res.mission_success = true;
  }
}

/// Due times of the faults not yet scheduled: fixed, or a delay after a mission state.
void schedule_faults(const Scenario& sc, Observed& obs, Supervision& s) {
  std::lock_guard<std::mutex> l(obs.mutex);
  for (size_t i = 0; i < sc.faults.size(); ++i) {
    const FaultAction& a = sc.faults[i];
    if (s.due[i] >= 0 || s.sent[i]) continue;
    if (a.at_s >= 0) {
      s.due[i] = a.at_s;
    } else if (a.when_state) {
      for (size_t k = s.status_seen; k < obs.status.size(); ++k) {
        if (obs.status[k].state == *a.when_state) {
          s.due[i] = obs.status[k].t + a.delay_s;
          break;
        }
      }
    }
  }
  s.status_seen = 0;  // states are re-scanned (cheap) so a trigger never misses one
}

/// Sends the due faults (and the SIGCONT ending a freeze); the first one starts the clock.
void send_due_faults(const Scenario& sc, double t, const ChildProcess& recorder, std::ofstream& log,
                     Supervision& s, Result& res) {
  for (size_t i = 0; i < sc.faults.size(); ++i) {
    const FaultAction& a = sc.faults[i];
    if (!s.sent[i] && s.due[i] >= 0 && t >= s.due[i]) {
      pid_t pid = -1;
      if (a.process == "recorder") {
        pid = recorder.pid();
        if (a.signal == SIGKILL) res.recorder_killed = true;
      } else if (s.pids.count(a.process)) {
        pid = s.pids[a.process];
      }
      if (pid <= 0) continue;  // not running (yet): retry on the next pass
      s.sent[i] = true;
      kill(-pid, a.signal);
      if (a.signal == SIGKILL || a.signal == SIGTERM || a.signal == SIGINT) s.signalled_at[a.process] = t;
      log << t << " [faults] " << signal_name(a.signal) << " to " << a.process << "\n";
      std::cout << "[faults] " << sc.name << " " << std::fixed << std::setprecision(2) << t
                << " s: " << signal_name(a.signal) << " to " << a.process << std::endl;
      if (!res.triggered) {
        res.triggered = true;
        res.fault_s = t;
        res.fault_epoch_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::system_clock::now().time_since_epoch())
                                 .count();
        res.fault = signal_name(a.signal) + " " + a.process;
      }
      if (a.signal == SIGSTOP && a.duration_s > 0) s.cont_due[i] = t + a.duration_s;
      if (a.signal == SIGSTOP) res.fault += " for " + std::to_string(a.duration_s).substr(0, 4) + " s";
      if (a.process == "recorder" && res.clear_s < 0) res.clear_s = t;
    }
    if (s.cont_due[i] >= 0 && t >= s.cont_due[i]) {
      s.cont_due[i] = -1;
      const pid_t pid = a.process == "recorder" ? recorder.pid()
                                                : (s.pids.count(a.process) ? s.pids[a.process] : -1);
      if (pid > 0) kill(-pid, SIGCONT);
      log << t << " [faults] SIGCONT to " << a.process << "\n";
      if (res.clear_s < 0) res.clear_s = t;
    }
  }
  // A killed process is cleared when the launcher has started it again.
  if (res.triggered && res.clear_s < 0) {
    for (const auto& [who, at] : s.signalled_at) {
      if (s.started_at.count(who) && s.started_at[who] > at) res.clear_s = s.started_at[who];
    }
  }
}

Result run_scenario(const Scenario& sc, const fs::path& out_dir, int domain) {
  Result res;
  res.name = sc.name;
  fs::create_directories(out_dir);
  Observed obs;
  g_observed = &obs;
  obs.t0 = steady_s();
  auto container = make_observer(domain);
  std::thread observer([&container] { container->run(); });

  const std::string hyfcq = (fs::path(bin_dir()) / "hyfcq").string();
  ChildProcess recorder;
  if (sc.record) {
    res.recording = (out_dir / (sc.name + ".mcap")).string();
    fs::remove(res.recording);
    std::vector<std::string> args = {hyfcq, "record", "-o", res.recording, "--all", "--exclude",
                                     "depth_points|obstacle_cloud|rt/viz/"};
    if (domain >= 0) args.insert(args.end(), {"-d", std::to_string(domain)});
    recorder = spawn(args, false);
  }
  std::vector<std::string> largs = {hyfcq, "launch", sc.deployment};
  if (domain >= 0) largs.insert(largs.end(), {"-d", std::to_string(domain)});
  ChildProcess launch = spawn(largs, true);
  std::ofstream log(out_dir / (sc.name + ".log"));

  Supervision supervision(sc.faults.size());
  const double t_end = sc.timeout_s;
  for (;;) {
    const double t = steady_s() - obs.t0;
    read_launch_output(launch, t, log, supervision, res);
    schedule_faults(sc, obs, supervision);
    send_due_faults(sc, t, recorder, log, supervision, res);
    if (launch.poll()) break;
    if (stop_requested()) {
      res.interrupted = true;
      log << t << " [faults] interrupted: stopping the deployment\n";
      for (const auto& [name, pid] : supervision.pids) kill(pid, SIGCONT);  // a stopped process can stop
      launch.signal(SIGINT);
      launch.finish(15.0);
      break;
    }
    if (t > t_end) {
      res.timed_out = true;
      log << t << " [faults] timeout: stopping the deployment\n";
      launch.signal(SIGINT);
      launch.finish(15.0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  res.faults_not_triggered =
      static_cast<int>(std::count(supervision.sent.begin(), supervision.sent.end(), false));
  for (const std::string& line : launch.read_lines()) {
    log << line << "\n";
    if (std::regex_search(line, mission_success_re())) res.mission_success = true;
  }
  launch.close_output();
  res.launch_exit = launch.exit_code();
  if (recorder.pid() > 0) {
    recorder.signal_group(SIGCONT);
    if (!res.recorder_killed) recorder.signal(SIGINT);
    recorder.finish(10.0);
  }
  container->stop(0);
  observer.join();
  container.reset();
  g_observed = nullptr;
  res.wall_s = steady_s() - obs.t0;

  judge(sc, obs, res);
  if (res.recorder_killed && !res.recording.empty()) {
    res.recovered_recording = (out_dir / (sc.name + "_recovered.mcap")).string();
    fs::remove(res.recovered_recording);  // this run's repair replaces an earlier run's
    res.bag_recover_exit = run_quiet({hyfcq, "bag", "recover", res.recording, res.recovered_recording},
                                     nullptr);
    run_quiet({hyfcq, "bag", "info", res.recovered_recording}, &res.bag_info);
  }
  return res;
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) o += ' ';
    else o += c;
  }
  return o + "\"";
}

std::string to_json(const Result& r) {
  std::ostringstream o;
  auto num = [](double v) {
    std::ostringstream s;
    if (v < 0) return std::string("null");
    s << std::fixed << std::setprecision(3) << v;
    return s.str();
  };
  o << "{\"name\": " << json_string(r.name) << ", \"fault\": " << json_string(r.fault)
    << ", \"triggered\": " << (r.triggered ? "true" : "false")
    << ", \"faults_not_triggered\": " << r.faults_not_triggered << ", \"fault_s\": " << num(r.fault_s)
    << ", \"fault_epoch_ns\": " << r.fault_epoch_ns << ", \"clear_s\": " << num(r.clear_s) << ", \"survived\": " << (r.survived ? "true" : "false")
    << ", \"recovered\": " << (r.recovered ? "true" : "false")
    << ", \"hold_required\": " << (r.hold_required ? "true" : "false")
    << ", \"time_to_detect_s\": " << num(r.detect_s) << ", \"detected_by\": " << json_string(r.detected_by)
    << ", \"time_to_recover_s\": " << num(r.recover_s) << ", \"safe\": " << (r.safe ? "true" : "false")
    << ", \"safe_detail\": " << json_string(r.safe_detail) << ", \"collisions\": " << r.collisions
    << ", \"rates_setpoints\": " << r.rates << ", \"unsafe_commands\": " << r.unsafe_commands
    << ", \"vehicle_commands\": " << r.vehicle_commands
    << ", \"max_vehicle_commands_per_s\": " << r.max_commands_per_s
    << ", \"crashes\": " << r.crashes << ", \"crash_detail\": " << json_string(r.crash_detail)
    << ", \"launch_exit\": " << r.launch_exit << ", \"timed_out\": " << (r.timed_out ? "true" : "false")
    << ", \"mission_success\": " << (r.mission_success ? "true" : "false")
    << ", \"goal_after_clear\": " << (r.goal_after_clear ? "true" : "false")
    << ", \"recording\": " << json_string(r.recording)
    << ", \"recorder_killed\": " << (r.recorder_killed ? "true" : "false")
    << ", \"recovered_recording\": " << json_string(r.recovered_recording)
    << ", \"bag_recover_exit\": " << r.bag_recover_exit << ", \"bag_info\": " << json_string(r.bag_info)
    << ", \"maps_before_fault\": " << r.maps_before_fault
    << ", \"maps_after_clear\": " << r.maps_after_clear << ", \"wall_s\": " << num(r.wall_s) << "}";
  return o.str();
}

struct RunOptions {
  std::string campaign;
  std::string out;
  int runs{0};
  uint64_t seed{1};
  std::vector<std::string> only;
  int domain{-1};
};

int run_campaign(const RunOptions& o) {
  Campaign c = load_campaign(o.campaign);
  std::vector<Scenario> scenarios = c.scenarios;
  if (o.runs > 0) scenarios = generate(c, o.runs, o.seed);
  if (!o.only.empty()) {
    std::vector<Scenario> kept;
    for (const auto& s : scenarios) {
      if (std::find(o.only.begin(), o.only.end(), s.name) != o.only.end()) kept.push_back(s);
    }
    if (kept.empty()) {
      std::cerr << "hyfcq faults run: no scenario named by --only in " << o.campaign << "\n";
      return 2;
    }
    scenarios = kept;
  }
  if (scenarios.empty()) {
    std::cerr << "hyfcq faults run: " << o.campaign << " has no scenarios (use --runs N with random:)\n";
    return 2;
  }
  const fs::path out = o.out.empty() ? fs::path(c.out_dir) : fs::path(o.out);
  fs::create_directories(out);
  std::vector<Result> results;
  const fs::path json_path = out / (c.name + (o.runs > 0 ? "_random" : "") + ".json");
  auto write_json = [&] {
    std::ofstream j(json_path);
    j << "{\"campaign\": " << json_string(c.name) << ", \"seed\": " << o.seed << ", \"runs\": [\n";
    for (size_t i = 0; i < results.size(); ++i) j << "  " << to_json(results[i]) << (i + 1 < results.size() ? ",\n" : "\n");
    j << "]}\n";
  };
  // Ctrl-C / SIGTERM: the current run's deployment and recorder are stopped, the runs so far
  // are reported (the interrupted one is left out), exit 130.
  install_stop_signals();
  bool interrupted = false;
  for (const Scenario& s : scenarios) {
    if (stop_requested()) break;
    std::cout << "[faults] " << s.name << ": " << s.deployment << std::endl;
    results.push_back(run_scenario(s, out, o.domain));
    if (results.back().interrupted) {
      std::cout << "[faults] " << s.name << ": interrupted (not judged)" << std::endl;
      results.pop_back();
      interrupted = true;
      break;
    }
    const Result& r = results.back();
    std::cout << "[faults] " << r.name << ": survived " << (r.survived ? "yes" : "NO") << ", recovered "
              << (r.recovered ? "yes" : "NO") << ", detect " << r.detect_s << " s (" << r.detected_by
              << "), recover " << r.recover_s << " s, max vehicle_commands/s " << r.max_commands_per_s
              << (r.max_commands_per_s > kMaxVehicleCommandsPerS ? " (> 5: NOT survived)" : "")
              << (r.safe_detail.empty() ? "" : ", " + r.safe_detail)
              << (r.crash_detail.empty() ? "" : ", crashes: " + r.crash_detail) << std::endl;
    write_json();  // after every run: a long campaign can be read while it runs
  }
  interrupted = interrupted || stop_requested();
  if (interrupted) std::cout << "[faults] interrupted: " << results.size() << " of " << scenarios.size() << " run(s) judged\n";
  if (results.empty()) return 130;
  // Table.
  std::cout << "\n" << std::left << std::setw(44) << "scenario" << std::setw(38) << "fault" << std::setw(9)
            << "survived" << std::setw(10) << "recovered" << std::setw(10) << "detect_s" << "recover_s\n";
  int survived = 0, recovered = 0, triggered = 0, max_commands = 0;
  std::vector<double> detects, recovers;
  for (const Result& r : results) {
    std::ostringstream d, rc;
    d << std::fixed << std::setprecision(2) << r.detect_s;
    rc << std::fixed << std::setprecision(2) << r.recover_s;
    std::cout << std::left << std::setw(44) << r.name << std::setw(38)
              << (r.faults_not_triggered > 0 ? "NOT TRIGGERED (" + std::to_string(r.faults_not_triggered) + " fault(s))" : r.fault)
              << std::setw(9) << (r.survived ? "yes" : "NO") << std::setw(10) << (r.recovered ? "yes" : "NO")
              << std::setw(10) << (r.detect_s >= 0 ? d.str() : "-") << (r.recover_s >= 0 ? rc.str() : "-") << "\n";
    survived += r.survived;
    recovered += r.recovered;
    triggered += r.triggered;
    max_commands = std::max(max_commands, r.max_commands_per_s);
    if (r.detect_s >= 0 && r.hold_required) detects.push_back(r.detect_s);
    if (r.recover_s >= 0) recovers.push_back(r.recover_s);
  }
  auto stats = [](std::vector<double> v) {
    if (v.empty()) return std::string("-");
    std::sort(v.begin(), v.end());
    double sum = 0;
    for (double x : v) sum += x;
    std::ostringstream s;
    s << std::fixed << std::setprecision(2) << "mean " << sum / v.size() << " s, median "
      << v[v.size() / 2] << " s, max " << v.back() << " s (" << v.size() << ")";
    return s.str();
  };
  const double n = static_cast<double>(results.size());
  std::cout << "\nsurvived " << survived << "/" << results.size() << " (" << std::fixed << std::setprecision(1)
            << 100.0 * survived / n << " %), recovered " << recovered << "/" << results.size() << " ("
            << 100.0 * recovered / n << " %), triggered " << triggered
            << ", max vehicle_commands in any 1 s " << max_commands << "\n"
            << "time to detect  " << stats(detects) << " (faults that need a reaction)" << "\ntime to recover " << stats(recovers) << "\n"
            << "results: " << json_path.string() << "\n";
  // A scenario whose fault was never injected tested nothing: it fails the campaign.
  int untriggered = 0;
  for (const Result& r : results) untriggered += r.faults_not_triggered > 0 ? 1 : 0;
  if (untriggered > 0) {
    std::cout << "FAIL: " << untriggered << " scenario(s) ended before their fault(s) triggered:";
    for (const Result& r : results) {
      if (r.faults_not_triggered > 0) std::cout << " " << r.name;
    }
    std::cout << "\n";
  }
  if (interrupted) return 130;
  return survived == static_cast<int>(results.size()) && untriggered == 0 ? 0 : 1;
}

}  // namespace

void configure_faults(CLI::App* cmd, Action& action) {
  cmd->require_subcommand(1);
  auto* run = cmd->add_subcommand(
      "run", "Run each scenario of CAMPAIGN.yaml (deployment + signals), record it, judge survived/recovered");
  auto o = std::make_shared<RunOptions>();
  run->add_option("campaign", o->campaign, "campaign YAML (e.g. config/faults/process_ci.yaml)")->required();
  run->add_option("-o,--out", o->out, "output directory (recordings, logs, JSON); default: the file's out_dir");
  run->add_option("--runs", o->runs, "randomized campaign: N scenarios from the file's random: section")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--seed", o->seed, "seed of the randomized campaign");
  run->add_option("--only", o->only, "run only these scenario names");
  run->add_option("-d,--domain", o->domain, "DDS domain id for the deployment and the observer");
  run->callback([o, &action] {
    action = [o]() -> int {
      try {
        return run_campaign(*o);
      } catch (const std::exception& e) {
        std::cerr << "hyfcq faults run: " << e.what() << "\n";
        return 2;
      }
    };
  });
}

}  // namespace hyfcq::cli
