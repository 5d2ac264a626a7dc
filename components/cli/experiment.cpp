// hyfcq experiment NAME: the paper's experiments (Sect. VI) as seeded, composed lockstep runs.
//   circle, lemniscate   ground tracking of an analytic reference (Table II)
//   lateral-goal         proposed vs tabv planner towards a lateral goal (Table III)
//   lateral-goal --ablation  Table III attributed to alpha and to each of our additions
//   wall, channels       the full hybrid mission on scene 1 / scene 2 (success, tracking error)
//   suite                held-out references and goals (never used for tuning), fixed suite seed
// Every run is a Container in this process on simulated time (vehicle_sim seed = run index,
// vehicle_sim profile = --profile), judged on vehicle_sim's ground truth: whole run and (tracking)
// curve only, mean / p90 / worst over runs; results are printed beside the paper's numbers, or
// as one JSON object with --json. Paths are relative to the working directory (repository root).
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <streambuf>
#include <vector>

#include "cli.hpp"
#include "hyfcq/common/scenario.hpp"
#include "hyfcq/metrics/sample_summary.hpp"
#include "hyfcq/runtime/container.hpp"
#include "verbs.hpp"

namespace hyfcq::cli {

namespace rt = hyfcq::runtime;
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Ground tracking-error hold of the mode manager in the lateral-goal comparison [m].
constexpr double kLateralGoalHoldErrorM = 2.0;
/// Seed of the held-out suite's case generator (fixed: the suite is the same for everyone).
constexpr uint64_t kSuiteSeed = 20261213;
/// Yaw rate a held-out reference may ask for [rad/s]: 2/3 of vehicle_sim's crawl_max_yaw_rate
/// 1.5 rad/s (config/vehicle_sim.yaml, est.), so every case is feasible with a margin.
constexpr double kSuiteMaxYawRateRadps = 1.0;

/// Per-run metrics: whole run (start from rest to the stop) and, for tracking, the curve only.
enum Metric { kEap, kEmp, kEay, kEmy, kEapCurve, kEmpCurve, kEayCurve, kEmyCurve, kMetricCount };
constexpr const char* kMetricKeys[kMetricCount] = {"E_ap",       "E_mp",       "E_ay",       "E_my",
                                                  "E_ap_curve", "E_mp_curve", "E_ay_curve", "E_my_curve"};

struct RunResult {
  int seed{0};
  bool success{false};
  int collisions{0};
  std::array<double, kMetricCount> e{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  double time_s{kNaN};
  std::string profile_json{"null"};  ///< vehicle_sim's drawn profile values (JSON), if reported
  double path_length_m{kNaN};        ///< missions: the true path (mission_monitor)
  int map_replans{0};                ///< missions: the planner's re-plans after a map change
  std::vector<double> map_replan_latency_ms;  ///< depth frame stamp -> re-plan answer
};

/// Mean, p90 (nearest rank: the ceil(0.9 n)-th smallest) and worst (max) over runs.
struct Stat {
  double mean{kNaN}, p90{kNaN}, worst{kNaN};
};

struct Summary {
  int runs{0}, successes{0}, collisions{0};
  std::array<Stat, kMetricCount> stat{};
  bool has_curve{false};  ///< tracking: the *_curve metrics exist
  double time_s{kNaN};    ///< mean over the successful runs
  std::vector<RunResult> per_run;
  double mean(Metric m) const { return stat[m].mean; }
};

Stat stat_of(std::vector<double> v) {
  const metrics::SampleSummary s = metrics::summarize_samples(std::move(v));
  return {s.mean, s.p90, s.max};
}

Summary summarize(const std::vector<RunResult>& runs) {
  Summary s;
  s.runs = static_cast<int>(runs.size());
  s.per_run = runs;
  std::vector<double> times;
  for (const auto& r : runs) {
    s.successes += r.success ? 1 : 0;
    s.collisions += r.collisions;
    if (r.success) times.push_back(r.time_s);  // mission time of the successful runs
  }
  for (int m = 0; m < kMetricCount; ++m) {
    std::vector<double> v;
    for (const auto& r : runs) v.push_back(r.e[m]);
    s.stat[m] = stat_of(v);
  }
  s.has_curve = std::isfinite(s.stat[kEapCurve].mean);
  s.time_s = stat_of(times).mean;
  return s;
}

double get(const YAML::Node& n, const char* key) {
  return n && n[key] ? n[key].as<double>() : kNaN;
}

/// Swallows the components' console output (the mission monitor's progress and summary).
class NullBuffer final : public std::streambuf {
 protected:
  int overflow(int c) override { return c; }
};

struct Options {
  std::string name;
  int runs{20};
  bool json{false};
  std::string out{"out/experiments"};
  std::string log_level{"error"};
  int first_seed{1};
  bool plots{true};
  std::string profile{"nominal"};  ///< vehicle_sim profile; "none" = do not set the parameter
  int cases{0};                    ///< suite: the first N cases only (0 = all)
  bool ablation{false};            ///< lateral-goal: the attribution of Table III
};

/// Runs one composed system; returns the container's exit code.
int run_system(rt::SystemConfig sys, const Options& o) {
  for (auto& c : sys.components) c.log_level = o.log_level;
  NullBuffer null;
  std::streambuf* old = std::cout.rdbuf(&null);
  int code = -1;
  try {
    rt::Container container(std::move(sys));
    code = container.run();
  } catch (...) {
    std::cout.rdbuf(old);
    throw;
  }
  std::cout.rdbuf(old);
  return code;
}

/// Replaces a component's params by a private copy (YAML anchors share nodes) and returns it.
YAML::Node& own_params(rt::ComponentEntry& c) {
  c.params = c.params ? YAML::Clone(c.params) : YAML::Node(YAML::NodeType::Map);
  return c.params;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "\"";
}

/// A YAML node (as read from a JSON file) written back as JSON: numbers, booleans, strings,
/// sequences and maps.
std::string to_json(const YAML::Node& n) {
  if (!n || n.IsNull()) return "null";
  if (n.IsScalar()) {
    const std::string v = n.Scalar();
    if (v == "true" || v == "false") return v;
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (!v.empty() && end && *end == '\0' && std::isfinite(d)) return v;
    return json_string(v);
  }
  std::string out;
  bool first = true;
  if (n.IsSequence()) {
    out = "[";
    for (const auto& e : n) {
      out += (first ? "" : ", ") + to_json(e);
      first = false;
    }
    return out + "]";
  }
  out = "{";
  for (const auto& kv : n) {
    out += (first ? "" : ", ") + json_string(kv.first.as<std::string>()) + ": " + to_json(kv.second);
    first = false;
  }
  return out + "}";
}

/// Sets vehicle_sim's `profile` and `profile_report_file` (unless --profile none).
void apply_profile(YAML::Node& vehicle_sim_params, const Options& o, const fs::path& report) {
  if (o.profile == "none") return;
  vehicle_sim_params["profile"] = o.profile;
  vehicle_sim_params["profile_report_file"] = report.string();
  fs::remove(report);
}

/// The drawn values of vehicle_sim's profile report (JSON "null" if there is none).
std::string read_profile_report(const fs::path& report, const Options& o) {
  if (o.profile == "none" || !fs::exists(report)) return "null";
  try {
    const YAML::Node n = YAML::LoadFile(report.string());
    return n["drawn"] ? to_json(n["drawn"]) : "null";
  } catch (const std::exception&) {
    return "null";
  }
}

// ---- ground tracking (Table II and the held-out suite)

/// A tracking case: a config/experiments system and curve parameters given to both the
/// reference_player and the tracking_recorder.
struct TrackingSetup {
  std::string system{"config/experiments/circle.yaml"};
  std::map<std::string, YAML::Node> curve;  ///< overrides of the curve parameters
  std::string tag;                          ///< output directory under OUT
};

RunResult run_tracking(const TrackingSetup& setup, int seed, const Options& o) {
  rt::SystemConfig sys = rt::load_system_file(setup.system);
  const fs::path dir = fs::path(o.out) / setup.tag;
  const std::string prefix = "seed" + std::to_string(seed);
  const fs::path json = dir / (prefix + "_metrics.json");
  const fs::path report = dir / (prefix + "_profile.json");
  fs::create_directories(dir);
  for (auto& c : sys.components) {
    if (c.plugin == "vehicle_sim") {
      YAML::Node& p = own_params(c);
      p["seed"] = seed;
      apply_profile(p, o, report);
    }
    if (c.plugin == "reference_player" || c.plugin == "tracking_recorder") {
      YAML::Node& p = own_params(c);
      for (const auto& [k, v] : setup.curve) p[k] = v;
      if (c.plugin == "tracking_recorder") {
        p["out_file"] = json.string();
        p["csv_file"] = (dir / (prefix + ".csv")).string();
      }
    }
  }
  fs::remove(json);
  const int code = run_system(std::move(sys), o);
  RunResult r;
  r.seed = seed;
  r.profile_json = read_profile_report(report, o);
  if (!fs::exists(json)) return r;
  const YAML::Node m = YAML::LoadFile(json.string());
  for (int k = 0; k < kMetricCount; ++k) r.e[k] = get(m, kMetricKeys[k]);
  r.collisions = m["collisions"] ? m["collisions"].as<int>() : 0;
  r.time_s = get(m, "whole_duration_s");
  r.success = code == 0 && m["completed"] && m["completed"].as<bool>() && r.collisions == 0 &&
              std::isfinite(r.e[kEap]);
  return r;
}

// ---- full-stack missions (Table III, hybrid scenes)

/// Ground yaw errors of a mission from mission_monitor's CSV (t_s,state,x,y,z,ref_x,ref_y,
/// ref_z,yaw,tracking): ground-truth yaw against the direction of travel of the reference (a
/// ground trajectory's yaw is its heading), over the CRAWL_TRACKING samples where the reference
/// moves at least 1 cm between neighbouring samples. Sets E_ay / E_my of r (NaN if none).
void ground_yaw_errors(const fs::path& csv_path, RunResult& r) {
  struct Row {
    std::string state;
    double x, y, yaw;
    bool tracking;
  };
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() < 10) continue;
    try {
      rows.push_back({f[1], std::stod(f[5]), std::stod(f[6]), std::stod(f[8]), f[9] == "1"});
    } catch (const std::exception&) {
      continue;
    }
  }
  double sum = 0.0, max = 0.0;
  int n = 0;
  for (size_t i = 1; i + 1 < rows.size(); ++i) {
    const Row &a = rows[i - 1], &b = rows[i], &c = rows[i + 1];
    if (b.state != "CRAWL_TRACKING" || !b.tracking || a.state != b.state || c.state != b.state) continue;
    const double dx = c.x - a.x, dy = c.y - a.y;
    if (!std::isfinite(dx) || !std::isfinite(dy) || std::hypot(dx, dy) < 0.01) continue;
    const double e = std::abs(std::remainder(b.yaw - std::atan2(dy, dx), 2.0 * M_PI));
    sum += e;
    max = std::max(max, e);
    ++n;
  }
  r.e[kEay] = n ? sum / n : kNaN;
  r.e[kEmy] = n ? max : kNaN;
}

struct MissionSetup {
  std::string scenario;                  ///< every scenario_file
  std::vector<std::array<double, 3>> goals;    ///< empty: the scenario's goals
  std::map<std::string, YAML::Node> planner;  ///< hybrid_planner overrides
  std::map<std::string, YAML::Node> mode_manager;  ///< mode_manager overrides (experiment only)
  std::map<std::string, YAML::Node> mapper;        ///< mapper overrides (after scenario_file)
  std::map<std::string, YAML::Node> vehicle_sim;   ///< vehicle_sim overrides
  std::string tag;
};

RunResult run_mission(const MissionSetup& setup, int seed, const Options& o) {
  rt::SystemConfig sys = rt::load_system_file("config/systems/sim.yaml");
  const fs::path dir = fs::path(o.out) / setup.tag;
  fs::create_directories(dir);
  const std::string prefix = "seed" + std::to_string(seed);
  std::string goal_scenario = setup.scenario;
  if (!setup.goals.empty()) {
    // The goal sequencer sends a scenario's goals_m: give it a copy with the goals replaced.
    YAML::Node scenario = YAML::LoadFile(setup.scenario);
    YAML::Node goals(YAML::NodeType::Sequence);
    for (const auto& g : setup.goals) {
      YAML::Node p(YAML::NodeType::Sequence);
      for (double v : g) p.push_back(v);
      p.SetStyle(YAML::EmitterStyle::Flow);
      goals.push_back(p);
    }
    scenario["goals_m"] = goals;
    goal_scenario = (dir / "goals_scenario.yaml").string();
    std::ofstream(goal_scenario) << scenario << "\n";
  }
  for (auto& c : sys.components) {
    YAML::Node& p = own_params(c);
    if (p["scenario_file"]) p["scenario_file"] = setup.scenario;
    if (c.plugin == "goal_sequencer") p["scenario_file"] = goal_scenario;
    if (c.plugin == "vehicle_sim") {
      p["seed"] = seed;
      apply_profile(p, o, dir / (prefix + "_profile.json"));
      for (const auto& [k, v] : setup.vehicle_sim) p[k] = v;
    }
    if (c.plugin == "mapper") {
      for (const auto& [k, v] : setup.mapper) p[k] = v;
    }
    if (c.plugin == "hybrid_planner") {
      for (const auto& [k, v] : setup.planner) p[k] = v;
    }
    if (c.plugin == "mode_manager") {
      for (const auto& [k, v] : setup.mode_manager) p[k] = v;
    }
    if (c.plugin == "mission_monitor") {
      p["out_dir"] = dir.string();
      p["prefix"] = prefix;
      p["progress_period_s"] = 60.0;
    }
  }
  const fs::path json = dir / (prefix + "_metrics.json");
  fs::remove(json);
  const int code = run_system(std::move(sys), o);
  RunResult r;
  r.seed = seed;
  r.profile_json = read_profile_report(dir / (prefix + "_profile.json"), o);
  if (!fs::exists(json)) return r;
  const YAML::Node m = YAML::LoadFile(json.string());
  r.e[kEap] = get(m, "E_ap");
  r.e[kEmp] = get(m, "E_mp");
  r.collisions = m["collisions"] ? m["collisions"].as<int>() : 0;
  r.time_s = get(m, "time_s");
  r.path_length_m = get(m, "path_length_m");
  r.map_replans = m["map_replans"] ? m["map_replans"].as<int>() : 0;
  if (m["map_replan_latency_ms"]) {
    r.map_replan_latency_ms = m["map_replan_latency_ms"].as<std::vector<double>>();
  }
  const int goals = setup.goals.empty() ? 1 : static_cast<int>(setup.goals.size());
  r.success = code == 0 && m["success"] && m["success"].as<bool>() && r.collisions == 0 &&
              m["goals_reached"] && m["goals_reached"].as<int>() >= goals;
  if (m["samples"] && m["samples"].as<int>() == 0) r.e[kEap] = r.e[kEmp] = kNaN;  // never tracked
  ground_yaw_errors(dir / (prefix + ".csv"), r);
  return r;
}

// ---- output

/// Writes the experiment's PNGs with tools/plot_experiment.py (Debian's matplotlib). A missing
/// python3 / matplotlib is reported, not fatal: the metrics do not depend on the plots.
void plot(const Options& o, const std::vector<std::string>& args) {
  if (!o.plots) return;
  std::string cmd = "/usr/bin/python3 tools/plot_experiment.py";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += o.json ? " >/dev/null 2>&1" : " 1>&2";
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "hyfcq experiment: plotting failed (" << cmd << "); metrics are unaffected\n";
  }
}

std::string num(double v, int precision = 3) {
  if (!std::isfinite(v)) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << v;
  return out.str();
}
std::string jnum(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream out;
  out << std::setprecision(6) << v;
  return out.str();
}

/// The summary's JSON members (no braces), see --help for the keys.
std::string json_members(const Summary& s, const Options& o) {
  std::ostringstream out;
  out << "\"runs\": " << s.runs << ", \"successes\": " << s.successes
      << ", \"success\": " << (s.runs > 0 && s.successes == s.runs ? "true" : "false")
      << ", \"collisions\": " << s.collisions << ", \"profile\": " << json_string(o.profile);
  for (int m = 0; m < kMetricCount; ++m) {
    if (m >= kEapCurve && !s.has_curve) break;
    out << ", \"" << kMetricKeys[m] << "\": " << jnum(s.stat[m].mean) << ", \"" << kMetricKeys[m]
        << "_p90\": " << jnum(s.stat[m].p90) << ", \"" << kMetricKeys[m] << "_worst\": " << jnum(s.stat[m].worst);
  }
  out << ", \"time_s\": " << jnum(s.time_s) << ", \"per_run\": [";
  for (size_t i = 0; i < s.per_run.size(); ++i) {
    const RunResult& r = s.per_run[i];
    out << (i ? ", " : "") << "{\"seed\": " << r.seed << ", \"success\": " << (r.success ? "true" : "false")
        << ", \"collisions\": " << r.collisions;
    for (int m = 0; m < kMetricCount; ++m) {
      if (m >= kEapCurve && !s.has_curve) break;
      out << ", \"" << kMetricKeys[m] << "\": " << jnum(r.e[m]);
    }
    out << ", \"time_s\": " << jnum(r.time_s) << ", \"profile_drawn\": " << r.profile_json << "}";
  }
  out << "]";
  return out.str();
}
std::string json_of(const Summary& s, const Options& o) { return "{" + json_members(s, o) + "}"; }

void print_run(const Options& o, const std::string& what, const RunResult& r) {
  if (o.json) return;
  std::cerr << "  " << what << " seed " << r.seed << ": " << (r.success ? "ok " : "FAIL") << "  E_ap "
            << num(r.e[kEap]) << "  E_mp " << num(r.e[kEmp]);
  if (std::isfinite(r.e[kEapCurve])) {
    std::cerr << " (curve " << num(r.e[kEapCurve]) << " / " << num(r.e[kEmpCurve]) << ")";
  }
  if (std::isfinite(r.e[kEay])) std::cerr << "  E_ay " << num(r.e[kEay]) << "  E_my " << num(r.e[kEmy]);
  std::cerr << "  collisions " << r.collisions << "  " << num(r.time_s, 1) << " s\n";
}

/// Metric rows: mean, p90 and worst over runs of the whole run (and of the curve), with an
/// optional paper column (NaN: none).
void print_metric_table(const Summary& s, const std::array<double, 4>& paper, const char* paper_name) {
  const char* units[4] = {"[m]  ", "[m]  ", "[rad]", "[rad]"};
  std::cout << "metric        whole run: mean    p90  worst";
  if (s.has_curve) std::cout << "   curve only: mean    p90  worst";
  std::cout << "   " << paper_name << "\n";
  for (int m = 0; m < 4; ++m) {
    std::cout << std::left << std::setw(5) << kMetricKeys[m] << std::right << units[m] << "         "
              << std::setw(8) << num(s.stat[m].mean) << " " << std::setw(6) << num(s.stat[m].p90) << " "
              << std::setw(6) << num(s.stat[m].worst);
    if (s.has_curve) {
      const Stat& c = s.stat[m + kEapCurve];
      std::cout << "               " << std::setw(6) << num(c.mean) << " " << std::setw(6) << num(c.p90) << " "
                << std::setw(6) << num(c.worst);
    }
    std::cout << "   " << num(paper[m]) << "\n";
  }
}

std::vector<RunResult> run_tracking_runs(const TrackingSetup& setup, const Options& o, int runs) {
  std::vector<RunResult> out;
  for (int i = 0; i < runs; ++i) {
    out.push_back(run_tracking(setup, o.first_seed + i, o));
    print_run(o, setup.tag, out.back());
  }
  plot(o, {"tracking", (fs::path(o.out) / setup.tag).string(), setup.tag});
  return out;
}

std::vector<RunResult> run_mission_runs(const MissionSetup& setup, const Options& o, const std::string& title) {
  std::vector<RunResult> out;
  for (int i = 0; i < o.runs; ++i) {
    out.push_back(run_mission(setup, o.first_seed + i, o));
    print_run(o, setup.tag, out.back());
  }
  plot(o, {"mission", (fs::path(o.out) / setup.tag).string(), setup.scenario, title});
  return out;
}

TrackingSetup paper_tracking(const std::string& shape) {
  TrackingSetup t;
  t.system = "config/experiments/" + shape + ".yaml";
  t.tag = shape;
  return t;
}

std::string profile_note(const Options& o) {
  return o.profile == "none" ? "vehicle_sim's own params (--profile none)" : "profile " + o.profile;
}

int tracking_experiment(const Options& o) {
  const bool circle = o.name == "circle";
  // Paper Table II (real robot, 10 runs): E_ap, E_mp [m], E_ay, E_my [rad].
  const std::array<double, 4> paper = {circle ? 0.046 : 0.048, circle ? 0.047 : 0.064,
                                       circle ? 0.049 : 0.123, circle ? 0.239 : 0.550};
  const Summary s = summarize(run_tracking_runs(paper_tracking(o.name), o, o.runs));
  if (o.json) {
    std::cout << json_of(s, o) << std::endl;
  } else {
    std::cout << "\n== " << o.name << " ground tracking (" << s.runs << " seeded runs, " << profile_note(o)
              << "; whole run = from rest to the stop, lead-in/out included)\n";
    print_metric_table(s, paper, "paper (Table II)");
    std::cout << "completed     " << s.successes << "/" << s.runs << ", collisions " << s.collisions << "\n"
              << "per-run CSV/JSON and plots under " << (fs::path(o.out) / o.name).string() << "\n";
  }
  return s.successes == s.runs ? 0 : 2;
}

/// The lateral-goal mission of Table III for one planner setting.
MissionSetup goal_mission(const std::vector<std::array<double, 3>>& goals, const std::string& tag) {
  MissionSetup setup;
  setup.scenario = "config/scenarios/open_floor.yaml";
  setup.goals = goals;
  setup.tag = tag;
  return setup;
}

void set_limits(MissionSetup& setup, double v, double a) {
  setup.planner["max_velocity_mps"] = YAML::Node(v);
  setup.planner["max_acceleration_mps2"] = YAML::Node(a);
  // The paper tracks each planner's trajectory to the end. The mission's 0.5 m ground
  // tracking-error hold (a safety default) would stop tabv early and replan from a pose that
  // is by then aligned, capping exactly the error being compared; so for this comparison
  // (every variant alike) the hold only catches a runaway.
  setup.mode_manager["max_tracking_error_ground_m"] = YAML::Node(kLateralGoalHoldErrorM);
}

int lateral_goal_experiment(const Options& o) {
  struct Limits {
    double v, a;
    const char* key;
    double paper_proposed[2], paper_tabv[2];
  };
  const Limits limits[2] = {{1.0, 0.8, "v1.0_a0.8", {0.077, 0.156}, {0.347, 0.595}},
                            {1.2, 1.0, "v1.2_a1.0", {0.080, 0.174}, {0.354, 0.598}}};
  const char* variants[2] = {"proposed", "tabv"};
  std::map<std::string, std::map<std::string, Summary>> results;  // variant -> limits -> summary
  for (const char* variant : variants) {
    for (const Limits& l : limits) {
      MissionSetup setup = goal_mission({{0.0, 3.0, 0.0}},  // 3 m to the left: 90 deg from the start yaw
                                        std::string("lateral-goal/") + variant + "_" + l.key);
      setup.planner["variant"] = YAML::Node(variant);
      set_limits(setup, l.v, l.a);
      results[variant][l.key] =
          summarize(run_mission_runs(setup, o, std::string("lateral goal, ") + variant + " " + l.key));
    }
  }
  bool all_ok = true;
  for (auto& [v, by] : results) {
    for (auto& [k, s] : by) all_ok = all_ok && s.successes == s.runs;
  }
  if (o.json) {
    std::cout << "{";
    bool first = true;
    for (const char* variant : variants) {
      std::cout << (first ? "" : ", ") << "\"" << variant << "\": {";
      first = false;
      bool first_limit = true;
      for (const Limits& l : limits) {
        std::cout << (first_limit ? "" : ", ") << "\"" << l.key << "\": " << json_of(results[variant][l.key], o);
        first_limit = false;
      }
      std::cout << "}";
    }
    std::cout << "}" << std::endl;
  } else {
    std::cout << "\n== lateral goal (0, 3) m, 90 deg left of the start heading, open floor (" << o.runs
              << " seeded runs per cell, " << profile_note(o) << "; whole mission)\n"
              << "planner   v_m/a_m   E_ap [m] mean (paper)  p90    worst   E_mp [m] mean (paper)  p90    worst   success\n";
    for (const Limits& l : limits) {
      for (int vi = 0; vi < 2; ++vi) {
        const Summary& s = results[variants[vi]][l.key];
        const double* paper = vi == 0 ? l.paper_proposed : l.paper_tabv;
        std::cout << std::left << std::setw(10) << variants[vi] << std::setw(10)
                  << (num(l.v, 1) + "/" + num(l.a, 1)) << std::right << std::setw(8) << num(s.mean(kEap))
                  << " (" << num(paper[0]) << ")  " << num(s.stat[kEap].p90) << "  " << num(s.stat[kEap].worst)
                  << "   " << std::setw(8) << num(s.mean(kEmp)) << " (" << num(paper[1]) << ")  "
                  << num(s.stat[kEmp].p90) << "  " << num(s.stat[kEmp].worst) << "   " << s.successes << "/"
                  << s.runs << "\n";
      }
      const Summary& p = results["proposed"][l.key];
      const Summary& t = results["tabv"][l.key];
      std::cout << "  tabv/proposed E_ap ratio " << num(t.mean(kEap) / p.mean(kEap), 2) << " (paper "
                << num(l.paper_tabv[0] / l.paper_proposed[0], 2) << "), E_mp ratio "
                << num(t.mean(kEmp) / p.mean(kEmp), 2) << " (paper "
                << num(l.paper_tabv[1] / l.paper_proposed[1], 2) << ")\n";
    }
    std::cout << "(paper's baseline is Zhang et al.'s planner; here 'tabv', this project's version of it)\n";
  }
  return all_ok ? 0 : 2;
}

/// Table III attributed: tabv, the paper's alpha alone, then our additions one by one, and an
/// alpha sweep; lateral and rear goals; v_m/a_m 1.0/0.8.
int ablation_experiment(const Options& o) {
  struct Variant {
    const char* key;
    const char* what;
    bool tabv;
    bool crawl_limit_check, start_heading_term, curvature_retry;
    int alpha, resolution;
  };
  const Variant variants[] = {
      {"tabv", "tabv (Zhang et al.'s planner)", true, false, false, false, 1, 2},
      {"alpha", "alpha alone (alpha 1, r 2)", false, false, false, false, 1, 2},
      {"alpha+rmin", "alpha + R_min check", false, true, false, false, 1, 2},
      {"alpha+rmin+heading", "alpha + R_min + start heading", false, true, true, false, 1, 2},
      {"proposed", "full proposed (+ curvature retry)", false, true, true, true, 1, 2},
      {"alpha0", "alpha alone, alpha 0 (r 2)", false, false, false, false, 0, 2},
      {"alpha2", "alpha alone, alpha 2 (r 2)", false, false, false, false, 2, 2},
      {"proposed_alpha0", "full proposed, alpha 0 (r 2)", false, true, true, true, 0, 2},
      {"proposed_alpha2", "full proposed, alpha 2 (r 2)", false, true, true, true, 2, 2},
  };
  struct Goal {
    const char* key;
    const char* what;
    std::array<double, 3> goal;
  };
  const Goal goals[] = {{"lateral", "(0, 3): 90 deg left", {0.0, 3.0, 0.0}},
                        {"rear", "(-3, 0.5): 171 deg, behind", {-3.0, 0.5, 0.0}}};
  struct Row {
    const Variant* variant;
    const Goal* goal;
    Summary summary;
  };
  std::vector<Row> rows;
  for (const Goal& g : goals) {
    for (const Variant& v : variants) {
      MissionSetup setup = goal_mission({g.goal}, std::string("ablation/") + g.key + "/" + v.key);
      setup.planner["variant"] = YAML::Node(v.tabv ? "tabv" : "proposed");
      set_limits(setup, 1.0, 0.8);
      if (!v.tabv) {
        setup.planner["alpha"] = YAML::Node(v.alpha);
        setup.planner["input_resolution"] = YAML::Node(v.resolution);
        setup.planner["crawl_limit_check"] = YAML::Node(v.crawl_limit_check);
        setup.planner["start_heading_term"] = YAML::Node(v.start_heading_term);
        setup.planner["curvature_retry"] = YAML::Node(v.curvature_retry);
      }
      rows.push_back({&v, &g, summarize(run_mission_runs(setup, o, std::string(g.key) + " goal, " + v.what))});
    }
  }
  auto tabv_of = [&](const Goal* g) -> const Summary& {
    for (const Row& r : rows) {
      if (r.goal == g && r.variant->tabv) return r.summary;
    }
    return rows.front().summary;
  };
  bool all_ok = true;
  for (const Row& r : rows) all_ok = all_ok && r.summary.successes == r.summary.runs;
  if (o.json) {
    std::cout << "{\"limits\": {\"max_velocity_mps\": 1.0, \"max_acceleration_mps2\": 0.8}, \"rows\": [";
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      std::cout << (i ? ", " : "") << "{\"variant\": " << json_string(r.variant->key)
                << ", \"goal\": " << json_string(r.goal->key) << ", \"goal_m\": [" << r.goal->goal[0] << ", "
                << r.goal->goal[1] << "], \"alpha\": " << r.variant->alpha
                << ", \"input_resolution\": " << r.variant->resolution
                << ", \"crawl_limit_check\": " << (r.variant->crawl_limit_check ? "true" : "false")
                << ", \"start_heading_term\": " << (r.variant->start_heading_term ? "true" : "false")
                << ", \"curvature_retry\": " << (r.variant->curvature_retry ? "true" : "false")
                << ", \"tabv_ratio_E_ap\": " << jnum(tabv_of(r.goal).mean(kEap) / r.summary.mean(kEap)) << ", "
                << json_members(r.summary, o) << "}";
    }
    std::cout << "]}" << std::endl;
  } else {
    std::cout << "\n== Table III attributed: open floor, v_m/a_m 1.0/0.8, " << o.runs << " seeded runs per row, "
              << profile_note(o) << "; whole mission\n";
    for (const Goal& g : goals) {
      std::cout << "goal " << g.what << "\n"
                << "  variant                             E_ap [m] mean   p90  worst   E_mp [m] mean   p90  worst  "
                   "success  tabv/variant E_ap\n";
      for (const Row& r : rows) {
        if (r.goal != &g) continue;
        const Summary& s = r.summary;
        std::cout << "  " << std::left << std::setw(36) << r.variant->what << std::right << std::setw(8)
                  << num(s.mean(kEap)) << " " << std::setw(6) << num(s.stat[kEap].p90) << " " << std::setw(6)
                  << num(s.stat[kEap].worst) << "   " << std::setw(8) << num(s.mean(kEmp)) << " " << std::setw(6)
                  << num(s.stat[kEmp].p90) << " " << std::setw(6) << num(s.stat[kEmp].worst) << "   "
                  << std::setw(3) << s.successes << "/" << std::left << std::setw(3) << s.runs << std::right
                  << "  " << std::setw(6) << num(tabv_of(&g).mean(kEap) / s.mean(kEap), 2) << "\n";
      }
    }
    std::cout << "(issue goal, not tuned for: alpha alone with tabv/variant E_ap >= 3 on lateral and on rear goals)\n";
  }
  return all_ok ? 0 : 2;
}

int hybrid_experiment(const Options& o) {
  const bool wall = o.name == "wall";
  MissionSetup setup;
  setup.scenario = wall ? "config/scenarios/scene1_block_wall.yaml" : "config/scenarios/scene2_channels.yaml";
  setup.tag = o.name;
  const double paper_error = wall ? 0.102 : 0.111;
  const Summary s = summarize(run_mission_runs(setup, o, o.name));
  if (o.json) {
    std::cout << json_of(s, o) << std::endl;
  } else {
    std::cout << "\n== " << o.name << ": full hybrid mission on " << setup.scenario << " (" << s.runs
              << " seeded runs, " << profile_note(o) << "; whole mission)\n";
    print_metric_table(s, {paper_error, kNaN, kNaN, kNaN}, "paper (E_ap: average tracking error, Sect. VI)");
    std::cout << "(E_ay/E_my: ground, vs the direction of travel)\n"
              << "success           " << s.successes << "/" << s.runs << ", collisions " << s.collisions
              << ", time [s] (successful runs) " << num(s.time_s, 1) << "\n";
  }
  return s.successes == s.runs ? 0 : 2;
}

// ---- exploration (issue 15)

/// Mapper occupancy threshold of the exploration runs (config/systems/explore_scene1.yaml says
/// why it is 0.7 and not mapper.yaml's 0.8).
constexpr double kExploreOccupancyThreshold = 0.7;
/// Map messages at the camera's rate, so a new obstacle waits at most one frame for the planner.
constexpr double kExploreMapRateHz = 30.0;
/// Planner: unknown space up to this above a seen obstacle counts as occupied (README,
/// "Exploring a scene without a map": chosen on seeds 1-10 of scenes 1 and 2).
constexpr double kExploreObstacleExtensionM = 0.5;
/// Mode manager: before the touchdown, turn to the ground route (its point 0.5 m on), so the
/// camera sees where the crawler goes next (no run of the four scenes changed with it: README).
constexpr double kExploreLandFacingRouteM = 0.5;

/// The mission of `setup` from an empty map: the depth camera feeds the mapper, whose planning
/// region is the scenario's bounds. A pre-built map of the scenario (none here) never holds its
/// appearing boxes.
MissionSetup exploring(MissionSetup setup) {
  const Scenario scenario = load_scenario(setup.scenario);
  auto vec = [](const Eigen::Vector3d& v) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (int i = 0; i < 3; ++i) n.push_back(v[i]);
    return n;
  };
  setup.vehicle_sim["camera_enabled"] = YAML::Node(true);
  setup.mapper["scenario_file"] = YAML::Node("");
  setup.mapper["bounds_min_m"] = vec(scenario.bounds_min_m);
  setup.mapper["bounds_max_m"] = vec(scenario.bounds_max_m);
  setup.mapper["occupancy_threshold"] = YAML::Node(kExploreOccupancyThreshold);
  setup.mapper["publish_rate_hz"] = YAML::Node(kExploreMapRateHz);
  setup.planner["extend_obstacles_upward_m"] = YAML::Node(kExploreObstacleExtensionM);
  setup.mode_manager["land_facing_ground_route_m"] = YAML::Node(kExploreLandFacingRouteM);
  return setup;
}

/// `explored[seed] / prebuilt[seed]` of a per-run value, over the seeds where both succeeded.
std::vector<double> seed_ratios(const Summary& explored, const Summary& prebuilt,
                                double RunResult::*value) {
  std::vector<double> ratios;
  for (const RunResult& e : explored.per_run) {
    for (const RunResult& p : prebuilt.per_run) {
      if (p.seed == e.seed && e.success && p.success && p.*value > 0.0) {
        ratios.push_back(e.*value / p.*value);
      }
    }
  }
  return ratios;
}

/// Re-plans per run (mean) and the pooled depth-frame-to-trajectory latency (p95, max).
struct ReplanStats {
  double replans_mean{kNaN};
  double latency_p95_ms{kNaN}, latency_max_ms{kNaN};
  size_t latency_samples{0};
};
ReplanStats replan_stats(const Summary& s) {
  ReplanStats r;
  std::vector<double> pooled;
  double replans = 0.0;
  for (const RunResult& run : s.per_run) {
    replans += run.map_replans;
    pooled.insert(pooled.end(), run.map_replan_latency_ms.begin(), run.map_replan_latency_ms.end());
  }
  if (!s.per_run.empty()) r.replans_mean = replans / static_cast<double>(s.per_run.size());
  const metrics::SampleSummary latency = metrics::summarize_samples(std::move(pooled));
  r.latency_samples = latency.n;
  r.latency_p95_ms = latency.p95;
  r.latency_max_ms = latency.max;
  return r;
}

/// The scenario with its appearing boxes there from the start (the pre-built-map baseline of a
/// scene where an obstacle appears), written next to the runs.
std::string with_boxes_from_the_start(const std::string& scenario_path, const fs::path& dir) {
  YAML::Node scenario = YAML::LoadFile(scenario_path);
  if (!scenario["appearing_boxes"]) return scenario_path;
  YAML::Node boxes = scenario["boxes"] ? scenario["boxes"] : YAML::Node(YAML::NodeType::Sequence);
  for (YAML::Node a : scenario["appearing_boxes"]) {
    YAML::Node box = YAML::Clone(a);
    box.remove("at_s");
    boxes.push_back(box);
  }
  scenario["boxes"] = boxes;
  scenario.remove("appearing_boxes");
  fs::create_directories(dir);
  const fs::path out = dir / "scenario_boxes_from_start.yaml";
  std::ofstream(out) << scenario << "\n";
  return out.string();
}

int explore_experiment(const Options& o) {
  struct Scene {
    const char* key;
    const char* scenario;
    bool time_goal;  ///< the issue's time goal (<= 1.3 x the pre-built run) applies
  };
  const Scene scenes[] = {{"scene1", "config/scenarios/scene1_block_wall.yaml", true},
                          {"scene2", "config/scenarios/scene2_channels.yaml", true},
                          {"random_field", "config/scenarios/random_field.yaml", false},
                          {"appearing_box", "config/scenarios/appearing_box.yaml", false}};
  bool all_ok = true;
  std::ostringstream json;
  json << "{\"occupancy_threshold\": " << jnum(kExploreOccupancyThreshold)
       << ", \"map_rate_hz\": " << jnum(kExploreMapRateHz)
       << ", \"extend_obstacles_upward_m\": " << jnum(kExploreObstacleExtensionM)
       << ", \"scenes\": [";
  for (size_t i = 0; i < std::size(scenes); ++i) {
    const Scene& scene = scenes[i];
    MissionSetup explored;
    explored.scenario = scene.scenario;
    explored = exploring(explored);
    explored.tag = std::string("explore/") + scene.key + "/explore";
    MissionSetup prebuilt;
    prebuilt.tag = std::string("explore/") + scene.key + "/prebuilt";
    prebuilt.scenario = with_boxes_from_the_start(scene.scenario, fs::path(o.out) / prebuilt.tag);
    const Summary p =
        summarize(run_mission_runs(prebuilt, o, std::string(scene.key) + ", pre-built map"));
    const Summary e =
        summarize(run_mission_runs(explored, o, std::string(scene.key) + ", empty map"));
    const metrics::SampleSummary time =
        metrics::summarize_samples(seed_ratios(e, p, &RunResult::time_s));
    const metrics::SampleSummary path =
        metrics::summarize_samples(seed_ratios(e, p, &RunResult::path_length_m));
    const ReplanStats replans = replan_stats(e);
    all_ok = all_ok && e.successes == e.runs;
    if (o.json) {
      json << (i ? ", " : "") << "{\"scene\": " << json_string(scene.key)
           << ", \"time_ratio_mean\": " << jnum(time.mean)
           << ", \"time_ratio_median\": " << jnum(time.median)
           << ", \"time_ratio_worst\": " << jnum(time.max)
           << ", \"path_ratio_mean\": " << jnum(path.mean)
           << ", \"path_ratio_worst\": " << jnum(path.max)
           << ", \"map_replans_mean\": " << jnum(replans.replans_mean)
           << ", \"map_replan_latency_p95_ms\": " << jnum(replans.latency_p95_ms)
           << ", \"map_replan_latency_max_ms\": " << jnum(replans.latency_max_ms)
           << ", \"prebuilt\": {" << json_members(p, o) << "}, \"explore\": {" << json_members(e, o)
           << "}}";
    } else {
      std::cout << "\n== explore " << scene.key << ": " << scene.scenario
                << " from an empty map (depth camera), " << e.runs << " seeded runs, "
                << profile_note(o) << "\n"
                << "empty map       success " << e.successes << "/" << e.runs << ", collisions "
                << e.collisions << ", time [s] (successful runs) " << num(e.time_s, 1) << ", E_ap "
                << num(e.mean(kEap)) << " m\n"
                << "pre-built map   success " << p.successes << "/" << p.runs << ", collisions "
                << p.collisions << ", time [s] (successful runs) " << num(p.time_s, 1) << ", E_ap "
                << num(p.mean(kEap)) << " m\n"
                << "empty / pre-built, same seed, both reached (" << time.n << " seeds): time mean "
                << num(time.mean, 2) << ", median " << num(time.median, 2) << ", worst "
                << num(time.max, 2) << "; path mean " << num(path.mean, 2) << ", worst "
                << num(path.max, 2) << "\n"
                << "map re-plans    " << num(replans.replans_mean, 1)
                << " per run; depth frame -> trajectory (lockstep time, " << replans.latency_samples
                << " re-plans): p95 " << num(replans.latency_p95_ms, 1) << " ms, max "
                << num(replans.latency_max_ms, 1) << " ms\n";
    }
  }
  if (o.json) {
    std::cout << json.str() << "]}" << std::endl;
  } else {
    std::cout << "(issue 15 goals: success >= 19/20 per scene, 0 collisions, time <= 1.3 x the "
                 "pre-built run on scenes 1 and 2, depth frame -> trajectory p95 <= 100 ms)\n";
  }
  return all_ok ? 0 : 2;
}

// ---- held-out suite

/// One case of the held-out suite: a tracking reference or a goal mission.
struct SuiteCase {
  std::string name;
  std::string what;
  bool tracking{true};
  TrackingSetup track;
  MissionSetup mission;
};

/// The held-out suite, generated from kSuiteSeed (SeededRandom-compatible splitmix64, see
/// components/experiments). References and goals never used for tuning: circles r 0.8/1.6/2.0 m,
/// lemniscates 2.4/4.8 m, three random smooth curves (|curvature| <= 1 1/m, 6-9 m), rear goals
/// (-3, 0), (-2, 2) and one drawn, and goal series of 2 and 3 goals; speeds 0.5-1.0 m/s, capped so
/// no reference asks for more than kSuiteMaxYawRateRadps. Interleaved so the first cases cover
/// every kind.
std::vector<SuiteCase> suite_cases() {
  uint64_t state = kSuiteSeed;
  auto uniform = [&state](double lo, double hi) {
    // splitmix64 (Steele, Lea, Flood 2014), as hyfcq::experiments::SeededRandom.
    uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return lo + (hi - lo) * static_cast<double>(z >> 11) * 0x1.0p-53;
  };
  std::vector<SuiteCase> cases;
  auto curve_case = [&](const std::string& name, std::map<std::string, YAML::Node> curve, double v) {
    SuiteCase c;
    c.name = name;
    curve["v_max_mps"] = YAML::Node(std::round(v * 100.0) / 100.0);
    std::ostringstream what;
    for (const auto& [k, val] : curve) {
      double d = 0.0;
      what << k << " " << (YAML::convert<double>::decode(val, d) ? jnum(d) : val.as<std::string>()) << ", ";
    }
    c.what = what.str().substr(0, what.str().size() - 2);
    c.track.curve = std::move(curve);
    c.track.tag = "suite/" + name;
    cases.push_back(std::move(c));
  };
  auto circle = [&](double r) {
    const double v = uniform(0.5, std::min(1.0, kSuiteMaxYawRateRadps * r));
    curve_case("circle_r" + num(r, 1), {{"shape", YAML::Node("circle")}, {"radius_m", YAML::Node(r)}}, v);
  };
  auto lemniscate = [&](double length) {
    const double a = 0.5 * length, b = length * 1.4 / 3.6;  // the paper's aspect ratio
    // Peak yaw rate of the harmonic timing: v_max a / (b sqrt(a^2 + b^2)) at the tips.
    const double v_cap = kSuiteMaxYawRateRadps * b * std::hypot(a, b) / a;
    const double v = uniform(0.5, std::min(1.0, v_cap));
    curve_case("lemniscate_" + num(length, 1),
               {{"shape", YAML::Node("lemniscate")}, {"length_m", YAML::Node(length)},
                {"width_m", YAML::Node(std::round(b * 100.0) / 100.0)}},
               v);
  };
  int random_count = 0;
  auto random_curve = [&]() {
    const int seed = static_cast<int>(uniform(1.0, 1e6));
    const double length = std::round(uniform(6.0, 9.0) * 10.0) / 10.0;
    const double v = uniform(0.5, std::min(1.0, kSuiteMaxYawRateRadps / 1.0));  // |kappa| <= 1 1/m
    curve_case("random_" + std::to_string(++random_count),
               {{"shape", YAML::Node("random")}, {"seed", YAML::Node(seed)}, {"length_m", YAML::Node(length)},
                {"max_curvature_1pm", YAML::Node(1.0)}},
               v);
  };
  auto goal_case = [&](const std::string& name, const std::vector<std::array<double, 3>>& goals) {
    SuiteCase c;
    c.name = name;
    c.tracking = false;
    c.mission = goal_mission(goals, "suite/" + name);
    std::ostringstream what;
    what << "goals";
    for (const auto& g : goals) what << " (" << num(g[0], 1) << ", " << num(g[1], 1) << ")";
    c.what = what.str();
    cases.push_back(std::move(c));
  };
  auto rounded = [](double x) { return std::round(x * 10.0) / 10.0 + 0.0; };  // + 0.0: no -0
  auto goal_series = [&](int n) {
    // Each goal 2-3 m from the previous in any direction, inside the open floor's +-4 m.
    std::vector<std::array<double, 3>> goals;
    double x = 0.0, y = 0.0;
    while (static_cast<int>(goals.size()) < n) {
      const double d = uniform(2.0, 3.0), bearing = uniform(-M_PI, M_PI);
      const double gx = rounded(x + d * std::cos(bearing)), gy = rounded(y + d * std::sin(bearing));
      if (std::abs(gx) > 4.0 || std::abs(gy) > 4.0) continue;
      goals.push_back({gx, gy, 0.0});
      x = gx;
      y = gy;
    }
    goal_case("goal_series_" + std::to_string(n), goals);
  };
  circle(0.8);
  lemniscate(2.4);
  random_curve();
  goal_case("rear_goal_a", {{-3.0, 0.0, 0.0}});
  goal_series(2);
  circle(1.6);
  lemniscate(4.8);
  random_curve();
  goal_case("rear_goal_b", {{-2.0, 2.0, 0.0}});
  circle(2.0);
  random_curve();
  goal_series(3);
  {
    // A drawn rear goal: 2-3.5 m away, 135-225 deg from the start heading.
    const double d = uniform(2.0, 3.5), bearing = uniform(0.75 * M_PI, 1.25 * M_PI);
    goal_case("rear_goal_c", {{rounded(d * std::cos(bearing)), rounded(d * std::sin(bearing)), 0.0}});
  }
  return cases;
}

int suite_experiment(const Options& o) {
  std::vector<SuiteCase> cases = suite_cases();
  if (o.cases > 0 && o.cases < static_cast<int>(cases.size())) cases.resize(o.cases);
  std::vector<Summary> results;
  for (const SuiteCase& c : cases) {
    if (!o.json) std::cerr << "suite case " << c.name << ": " << c.what << "\n";
    results.push_back(summarize(c.tracking ? run_tracking_runs(c.track, o, o.runs)
                                           : run_mission_runs(c.mission, o, c.name + ": " + c.what)));
  }
  // The reference: the paper's circle (Table II), same runs and profile.
  TrackingSetup circle = paper_tracking("circle");
  circle.tag = "suite/paper_circle";
  const Summary ref = summarize(run_tracking_runs(circle, o, o.runs));
  std::vector<double> case_means;
  bool all_ok = ref.successes == ref.runs;
  for (const Summary& s : results) {
    case_means.push_back(s.mean(kEap));
    all_ok = all_ok && s.successes == s.runs;
  }
  const double suite_mean = stat_of(case_means).mean;
  const double ratio = suite_mean / ref.mean(kEap);
  if (o.json) {
    std::cout << "{\"suite_seed\": " << kSuiteSeed << ", \"cases\": [";
    for (size_t i = 0; i < cases.size(); ++i) {
      std::cout << (i ? ", " : "") << "{\"name\": " << json_string(cases[i].name)
                << ", \"kind\": " << json_string(cases[i].tracking ? "tracking" : "mission")
                << ", \"what\": " << json_string(cases[i].what) << ", " << json_members(results[i], o) << "}";
    }
    std::cout << "], \"suite_mean_E_ap\": " << jnum(suite_mean) << ", \"circle\": " << json_of(ref, o)
              << ", \"ratio_suite_to_circle_E_ap\": " << jnum(ratio)
              << ", \"success\": " << (all_ok ? "true" : "false") << "}" << std::endl;
  } else {
    std::cout << "\n== held-out suite (suite seed " << kSuiteSeed << ", " << cases.size() << " cases, " << o.runs
              << " seeded runs each, " << profile_note(o) << "; E whole run / whole mission)\n"
              << "case              E_ap [m] mean   p90  worst   E_mp [m] mean  worst   success   definition\n";
    for (size_t i = 0; i < cases.size(); ++i) {
      const Summary& s = results[i];
      std::cout << std::left << std::setw(18) << cases[i].name << std::right << std::setw(8) << num(s.mean(kEap))
                << " " << std::setw(6) << num(s.stat[kEap].p90) << " " << std::setw(6) << num(s.stat[kEap].worst)
                << "   " << std::setw(8) << num(s.mean(kEmp)) << " " << std::setw(6) << num(s.stat[kEmp].worst)
                << "   " << std::setw(3) << s.successes << "/" << std::left << std::setw(3) << s.runs << std::right
                << "   " << cases[i].what << "\n";
    }
    std::cout << "suite mean E_ap " << num(suite_mean) << " m; paper circle (r 1.2 m, 0.8 m/s) E_ap "
              << num(ref.mean(kEap)) << " m (same runs); ratio suite / circle " << num(ratio, 2) << "\n";
  }
  return all_ok ? 0 : 2;
}

}  // namespace

void configure_experiment(CLI::App* cmd, Action& action) {
  cmd->footer(
      "Experiments:\n"
      "  circle        ground tracking, circle r = 1.2 m, v_max 0.8 m/s (Table II)\n"
      "  lemniscate    ground tracking, lemniscate 3.6 m x 1.4 m, v_max 1.0 m/s (Table II)\n"
      "  lateral-goal  proposed vs tabv planner, lateral goal, v_m/a_m 1.0/0.8 and 1.2/1.0 (Table "
      "III);\n"
      "                --ablation: tabv, alpha alone, + R_min check, + start heading, full "
      "proposed,\n"
      "                and an alpha sweep (0/1/2, r 2), on a lateral (0, 3) and a rear (-3, 0.5) "
      "goal\n"
      "  wall          full hybrid mission on scene 1 (block + wall)\n"
      "  channels      full hybrid mission on scene 2 (two channels, three goals)\n"
      "  explore       scenes 1 and 2, the random field and a box that appears on the path, from\n"
      "                an empty map (vehicle_sim's depth camera feeds the mapper; the planner\n"
      "                re-plans as the map grows), against the same seeds with the pre-built map:\n"
      "                success, collisions, time and path ratios, re-plans, depth frame ->\n"
      "                trajectory latency (issue 15)\n"
      "  suite         held-out suite (never used for tuning; fixed suite seed 20261213): circles\n"
      "                r 0.8/1.6/2.0 m, lemniscates 2.4/4.8 m, random curves, rear goals, goal "
      "series;\n"
      "                plus the paper's circle as the reference of the ratio suite / circle\n"
      "Each run composes the components in this process on simulated time (vehicle_sim seed =\n"
      "run index, vehicle_sim profile = --profile), so runs are fast and reproducible; errors are\n"
      "against vehicle_sim's ground truth. Run from the repository root (config/ paths) and, like\n"
      "every DDS program, inside a private network namespace:\n"
      "  tools/netns-run build/bin/hyfcq experiment circle --runs 20\n"
      "Metrics: E_ap, E_mp [m] (mean / max x-y position error), E_ay, E_my [rad] (mean / max yaw\n"
      "error) of the WHOLE run (tracking: from the reference's start from rest to the end of the "
      "run\n"
      "after it stopped, lead-in/out included; missions: the whole mission); tracking also gives\n"
      "E_*_curve, the curve proper only (the paper's Table II cut). Each is the mean over runs, "
      "with\n"
      "*_p90 (nearest rank over runs) and *_worst (max over runs).\n"
      "--json keys (one JSON object): circle/lemniscate/wall/channels: runs, successes, success,\n"
      "  collisions, profile, E_ap E_mp E_ay E_my [E_*_curve] each with _p90 and _worst, time_s,\n"
      "  per_run [{seed, success, collisions, E_..., time_s, profile_drawn}] (profile_drawn: the\n"
      "  values vehicle_sim drew, from OUT/NAME/seedN_profile.json). lateral-goal: "
      "{proposed|tabv:\n"
      "  {v1.0_a0.8|v1.2_a1.0: summary}}; --ablation: {limits, rows: [{variant, goal, goal_m, "
      "alpha,\n"
      "  input_resolution, crawl_limit_check, start_heading_term, curvature_retry, "
      "tabv_ratio_E_ap,\n"
      "  summary...}]}. explore: {occupancy_threshold, map_rate_hz, extend_obstacles_upward_m,\n"
      "  scenes: [{scene, time_ratio_mean, _median, _worst, path_ratio_mean, _worst,\n"
      "  map_replans_mean, map_replan_latency_p95_ms, _max_ms, prebuilt: summary, explore:\n"
      "  summary}]}. suite: {suite_seed, cases: [{name, kind,\n"
      "  what, summary...}], suite_mean_E_ap,\n"
      "  circle: summary, ratio_suite_to_circle_E_ap, success}.\n"
      "Exit code 0 when every run succeeded, 2 otherwise.");
  auto o = std::make_shared<Options>();
  cmd->add_option("name", o->name, "experiment")
      ->required()
      ->check(CLI::IsMember(
          {"circle", "lemniscate", "lateral-goal", "wall", "channels", "explore", "suite"}));
  cmd->add_option("--runs", o->runs, "seeded runs (per cell / row / case; default 20)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--first-seed", o->first_seed, "seed of the first run (then +1 per run; default 1)");
  cmd->add_option("--profile", o->profile,
                  "vehicle_sim profile: ideal | nominal | harsh | FILE (default nominal); none = leave "
                  "vehicle_sim's parameter unset (its own params)");
  cmd->add_option("--cases", o->cases, "suite: run only the first N cases (0 = all)")->check(CLI::Range(0, 1000));
  cmd->add_flag("--ablation", o->ablation, "lateral-goal: attribute Table III (see Experiments)");
  cmd->add_flag("--json", o->json, "print the metrics as one JSON object (keys below)");
  cmd->add_option("--out", o->out,
                  "directory for per-run CSV / JSON and the PNGs (default out/experiments; "
                  "each experiment writes under OUT/NAME/)");
  cmd->add_flag("!--no-plots", o->plots, "do not write PNGs (tools/plot_experiment.py)");
  cmd->add_option("-l,--log-level", o->log_level, "log level of the components (default error)");
  cmd->callback([o, &action] {
    action = [o]() -> int {
      if (!fs::exists("config/experiments") || !fs::exists("config/systems/sim.yaml")) {
        std::cerr << "hyfcq experiment: run from the repository root (config/experiments not found in "
                  << fs::current_path().string() << ")\n";
        return 1;
      }
      if (o->ablation && o->name != "lateral-goal") {
        std::cerr << "hyfcq experiment: --ablation belongs to lateral-goal\n";
        return 1;
      }
      fs::create_directories(o->out);
      if (o->name == "circle" || o->name == "lemniscate") return tracking_experiment(*o);
      if (o->name == "lateral-goal") return o->ablation ? ablation_experiment(*o) : lateral_goal_experiment(*o);
      if (o->name == "suite") return suite_experiment(*o);
      if (o->name == "explore") return explore_experiment(*o);
      return hybrid_experiment(*o);
    };
  });
}

}  // namespace hyfcq::cli
