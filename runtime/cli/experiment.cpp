// hyfcq experiment NAME: the paper's experiments (Sect. VI) as seeded, composed lockstep runs.
//   circle, lemniscate   ground tracking of an analytic reference (Table II)
//   lateral-goal         proposed vs tabv planner towards a lateral goal (Table III)
//   wall, channels       the full hybrid mission on scene 1 / scene 2 (success, tracking error)
// Every run is a Container in this process on simulated time (vehicle_sim seed = run index),
// judged on vehicle_sim's ground truth; results are printed beside the paper's numbers, or as
// one JSON object with --json. Paths are relative to the working directory (repository root).
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <streambuf>

#include "cli.hpp"
#include "hyfcq/runtime/container.hpp"

namespace hyfcq::cli {

namespace rt = hyfcq::runtime;
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Ground tracking-error hold of the mode manager in the lateral-goal comparison [m].
constexpr double kLateralGoalHoldErrorM = 2.0;

struct RunResult {
  bool success{false};
  int collisions{0};
  double e_ap{kNaN}, e_mp{kNaN}, e_ay{kNaN}, e_my{kNaN};
  double time_s{kNaN};
};

struct Summary {
  int runs{0}, successes{0}, collisions{0};
  double e_ap{kNaN}, e_mp{kNaN}, e_ay{kNaN}, e_my{kNaN};  ///< means over runs
  double e_mp_worst{kNaN};
  double time_s{kNaN};  ///< mean over the successful runs
};

/// Mean of the finite values (NaN if none).
double mean_of(const std::vector<RunResult>& runs, double RunResult::*field) {
  double sum = 0.0;
  int n = 0;
  for (const auto& r : runs) {
    if (std::isfinite(r.*field)) {
      sum += r.*field;
      ++n;
    }
  }
  return n ? sum / n : kNaN;
}

Summary summarize(const std::vector<RunResult>& runs) {
  Summary s;
  s.runs = static_cast<int>(runs.size());
  for (const auto& r : runs) {
    s.successes += r.success ? 1 : 0;
    s.collisions += r.collisions;
    if (std::isfinite(r.e_mp)) s.e_mp_worst = std::isfinite(s.e_mp_worst) ? std::max(s.e_mp_worst, r.e_mp) : r.e_mp;
  }
  s.e_ap = mean_of(runs, &RunResult::e_ap);
  s.e_mp = mean_of(runs, &RunResult::e_mp);
  s.e_ay = mean_of(runs, &RunResult::e_ay);
  s.e_my = mean_of(runs, &RunResult::e_my);
  std::vector<RunResult> ok;
  for (const auto& r : runs) {
    if (r.success) ok.push_back(r);
  }
  s.time_s = mean_of(ok, &RunResult::time_s);  // mission time of the successful runs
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
  int runs{10};
  bool json{false};
  std::string out{"out/experiments"};
  std::string log_level{"error"};
  int first_seed{1};
  bool plots{true};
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

// ---- ground tracking (Table II)

RunResult run_tracking(const std::string& shape, int seed, const Options& o) {
  rt::SystemConfig sys = rt::load_system_file("config/experiments/" + shape + ".yaml");
  const fs::path json = fs::path(o.out) / shape / ("seed" + std::to_string(seed) + "_metrics.json");
  const fs::path csv = fs::path(o.out) / shape / ("seed" + std::to_string(seed) + ".csv");
  for (auto& c : sys.components) {
    if (c.plugin == "vehicle_sim") own_params(c)["seed"] = seed;
    if (c.plugin == "tracking_recorder") {
      YAML::Node& p = own_params(c);
      p["out_file"] = json.string();
      p["csv_file"] = csv.string();
    }
  }
  fs::remove(json);
  const int code = run_system(std::move(sys), o);
  RunResult r;
  if (!fs::exists(json)) return r;
  const YAML::Node m = YAML::LoadFile(json.string());
  r.e_ap = get(m, "E_ap");
  r.e_mp = get(m, "E_mp");
  r.e_ay = get(m, "E_ay");
  r.e_my = get(m, "E_my");
  r.collisions = m["collisions"] ? m["collisions"].as<int>() : 0;
  r.time_s = get(m, "duration_s");
  r.success = code == 0 && m["completed"] && m["completed"].as<bool>() && r.collisions == 0 &&
              std::isfinite(r.e_ap);
  return r;
}

// ---- full-stack missions (Table III, hybrid scenes)

/// Ground yaw errors of a mission from mission_monitor's CSV (t_s,state,x,y,z,ref_x,ref_y,
/// ref_z,yaw,tracking): ground-truth yaw against the direction of travel of the reference (a
/// ground trajectory's yaw is its heading), over the CRAWL_TRACKING samples where the reference
/// moves at least 1 cm between neighbouring samples. Sets r.e_ay / r.e_my (NaN if none).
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
  r.e_ay = n ? sum / n : kNaN;
  r.e_my = n ? max : kNaN;
}

struct MissionSetup {
  std::string scenario;                  ///< every scenario_file
  std::vector<std::array<double, 3>> goals;    ///< empty: the scenario's goals
  std::map<std::string, YAML::Node> planner;  ///< hybrid_planner overrides
  std::map<std::string, YAML::Node> mode_manager;  ///< mode_manager overrides (experiment only)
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
    if (c.plugin == "vehicle_sim") p["seed"] = seed;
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
  if (!fs::exists(json)) return r;
  const YAML::Node m = YAML::LoadFile(json.string());
  r.e_ap = get(m, "E_ap");
  r.e_mp = get(m, "E_mp");
  r.collisions = m["collisions"] ? m["collisions"].as<int>() : 0;
  r.time_s = get(m, "time_s");
  r.success = code == 0 && m["success"] && m["success"].as<bool>() && r.collisions == 0;
  if (m["samples"] && m["samples"].as<int>() == 0) r.e_ap = r.e_mp = kNaN;  // never tracked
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

std::string json_of(const Summary& s) {
  std::ostringstream out;
  out << "{\"runs\": " << s.runs << ", \"successes\": " << s.successes
      << ", \"success\": " << (s.runs > 0 && s.successes == s.runs ? "true" : "false")
      << ", \"collisions\": " << s.collisions << ", \"E_ap\": " << jnum(s.e_ap)
      << ", \"E_mp\": " << jnum(s.e_mp) << ", \"E_ay\": " << jnum(s.e_ay)
      << ", \"E_my\": " << jnum(s.e_my) << ", \"E_mp_worst\": " << jnum(s.e_mp_worst)
      << ", \"time_s\": " << jnum(s.time_s) << "}";
  return out.str();
}

void print_run(const Options& o, const std::string& what, int seed, const RunResult& r) {
  if (o.json) return;
  std::cerr << "  " << what << " seed " << seed << ": " << (r.success ? "ok " : "FAIL") << "  E_ap "
            << num(r.e_ap) << "  E_mp " << num(r.e_mp);
  if (std::isfinite(r.e_ay)) std::cerr << "  E_ay " << num(r.e_ay) << "  E_my " << num(r.e_my);
  std::cerr << "  collisions " << r.collisions << "  " << num(r.time_s, 1) << " s\n";
}

int tracking_experiment(const Options& o) {
  const bool circle = o.name == "circle";
  // Paper Table II (real robot, 10 runs): E_ap, E_mp [m], E_ay, E_my [rad].
  const double paper[4] = {circle ? 0.046 : 0.048, circle ? 0.047 : 0.064, circle ? 0.049 : 0.123,
                           circle ? 0.239 : 0.550};
  std::vector<RunResult> runs;
  for (int i = 0; i < o.runs; ++i) {
    const int seed = o.first_seed + i;
    runs.push_back(run_tracking(o.name, seed, o));
    print_run(o, o.name, seed, runs.back());
  }
  const Summary s = summarize(runs);
  plot(o, {"tracking", (fs::path(o.out) / o.name).string(), o.name});
  if (o.json) {
    std::cout << json_of(s) << std::endl;
  } else {
    std::cout << "\n== " << o.name << " ground tracking (" << s.runs << " seeded runs; means over runs)\n"
              << "metric        measured   paper (Table II)\n"
              << "E_ap [m]      " << std::setw(8) << num(s.e_ap) << "   " << num(paper[0]) << "\n"
              << "E_mp [m]      " << std::setw(8) << num(s.e_mp) << "   " << num(paper[1]) << "\n"
              << "E_ay [rad]    " << std::setw(8) << num(s.e_ay) << "   " << num(paper[2]) << "\n"
              << "E_my [rad]    " << std::setw(8) << num(s.e_my) << "   " << num(paper[3]) << "\n"
              << "worst E_mp    " << std::setw(8) << num(s.e_mp_worst) << "\n"
              << "completed     " << s.successes << "/" << s.runs << ", collisions " << s.collisions << "\n"
              << "per-run CSV/JSON and plots under " << (fs::path(o.out) / o.name).string() << "\n";
  }
  return s.successes == s.runs ? 0 : 2;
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
      MissionSetup setup;
      setup.scenario = "config/scenarios/open_floor.yaml";
      setup.goals = {{0.0, 3.0, 0.0}};  // 3 m to the left: 90 deg from the start yaw
      setup.planner["variant"] = YAML::Node(variant);
      setup.planner["max_velocity_mps"] = YAML::Node(l.v);
      setup.planner["max_acceleration_mps2"] = YAML::Node(l.a);
      // The paper tracks each planner's trajectory to the end. The mission's 0.5 m ground
      // tracking-error hold (a safety default) would stop tabv early and replan from a pose that
      // is by then aligned, capping exactly the error being compared; so for this comparison
      // (both variants alike) the hold only catches a runaway.
      setup.mode_manager["max_tracking_error_ground_m"] = YAML::Node(kLateralGoalHoldErrorM);
      setup.tag = std::string("lateral-goal/") + variant + "_" + l.key;
      std::vector<RunResult> runs;
      for (int i = 0; i < o.runs; ++i) {
        const int seed = o.first_seed + i;
        runs.push_back(run_mission(setup, seed, o));
        print_run(o, std::string(variant) + " " + l.key, seed, runs.back());
      }
      results[variant][l.key] = summarize(runs);
      plot(o, {"mission", (fs::path(o.out) / setup.tag).string(), setup.scenario,
               std::string("lateral goal, ") + variant + " " + l.key});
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
        std::cout << (first_limit ? "" : ", ") << "\"" << l.key << "\": " << json_of(results[variant][l.key]);
        first_limit = false;
      }
      std::cout << "}";
    }
    std::cout << "}" << std::endl;
  } else {
    std::cout << "\n== lateral goal (0, 3) m, 90 deg left of the start heading, open floor (" << o.runs
              << " seeded runs per cell; means over runs)\n"
              << "planner   v_m/a_m   E_ap [m] (paper)   E_mp [m] (paper)   success  collisions\n";
    for (const Limits& l : limits) {
      for (int vi = 0; vi < 2; ++vi) {
        const Summary& s = results[variants[vi]][l.key];
        const double* paper = vi == 0 ? l.paper_proposed : l.paper_tabv;
        std::cout << std::left << std::setw(10) << variants[vi] << std::setw(10)
                  << (num(l.v, 1) + "/" + num(l.a, 1)) << std::right << std::setw(8) << num(s.e_ap)
                  << " (" << num(paper[0]) << ")    " << std::setw(8) << num(s.e_mp) << " ("
                  << num(paper[1]) << ")    " << s.successes << "/" << s.runs << "    " << s.collisions
                  << "\n";
      }
      const Summary& p = results["proposed"][l.key];
      const Summary& t = results["tabv"][l.key];
      std::cout << "  tabv/proposed E_ap ratio " << num(t.e_ap / p.e_ap, 2) << " (paper "
                << num(l.paper_tabv[0] / l.paper_proposed[0], 2) << "), E_mp ratio "
                << num(t.e_mp / p.e_mp, 2) << " (paper " << num(l.paper_tabv[1] / l.paper_proposed[1], 2)
                << ")\n";
    }
    std::cout << "(paper's baseline is Zhang et al.'s planner; here 'tabv', this project's version of it)\n";
  }
  return all_ok ? 0 : 2;
}

int hybrid_experiment(const Options& o) {
  const bool wall = o.name == "wall";
  MissionSetup setup;
  setup.scenario = wall ? "config/scenarios/scene1_block_wall.yaml" : "config/scenarios/scene2_channels.yaml";
  setup.tag = o.name;
  const double paper_error = wall ? 0.102 : 0.111;
  std::vector<RunResult> runs;
  for (int i = 0; i < o.runs; ++i) {
    const int seed = o.first_seed + i;
    runs.push_back(run_mission(setup, seed, o));
    print_run(o, o.name, seed, runs.back());
  }
  const Summary s = summarize(runs);
  plot(o, {"mission", (fs::path(o.out) / setup.tag).string(), setup.scenario, o.name});
  if (o.json) {
    std::cout << json_of(s) << std::endl;
  } else {
    std::cout << "\n== " << o.name << ": full hybrid mission on " << setup.scenario << " (" << s.runs
              << " seeded runs; means over runs)\n"
              << "metric            measured   paper\n"
              << "E_ap [m]          " << std::setw(8) << num(s.e_ap) << "   " << num(paper_error)
              << " (average tracking error, Sect. VI)\n"
              << "E_mp [m]          " << std::setw(8) << num(s.e_mp) << "   -\n"
              << "E_ay [rad]        " << std::setw(8) << num(s.e_ay) << "   - (ground, vs direction of travel)\n"
              << "E_my [rad]        " << std::setw(8) << num(s.e_my) << "   -\n"
              << "success           " << std::setw(5) << s.successes << "/" << s.runs << "   -\n"
              << "collisions        " << std::setw(8) << s.collisions << "   -\n"
              << "time [s] (succ.)  " << std::setw(8) << num(s.time_s, 1) << "   -\n";
  }
  return s.successes == s.runs ? 0 : 2;
}

}  // namespace

void add_experiment_commands(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "experiment",
      "Run one of the paper's experiments (Sect. VI) as seeded lockstep simulations");
  cmd->footer(
      "Experiments:\n"
      "  circle        ground tracking, circle r = 1.2 m, v_max 0.8 m/s (Table II)\n"
      "  lemniscate    ground tracking, lemniscate 3.6 m x 1.4 m, v_max 1.0 m/s (Table II)\n"
      "  lateral-goal  proposed vs tabv planner, lateral goal, v_m/a_m 1.0/0.8 and 1.2/1.0 (Table III)\n"
      "  wall          full hybrid mission on scene 1 (block + wall)\n"
      "  channels      full hybrid mission on scene 2 (two channels, three goals)\n"
      "Each run composes the components in this process on simulated time (vehicle_sim seed =\n"
      "run index), so runs are fast and reproducible; errors are against vehicle_sim's ground\n"
      "truth. Run from the repository root (config/ paths) and, like every DDS program, inside\n"
      "a private network namespace:\n"
      "  tools/netns-run build/bin/hyfcq experiment circle --runs 10\n"
      "Exit code 0 when every run succeeded, 2 otherwise.");
  auto o = std::make_shared<Options>();
  cmd->add_option("name", o->name, "experiment")
      ->required()
      ->check(CLI::IsMember({"circle", "lemniscate", "lateral-goal", "wall", "channels"}));
  cmd->add_option("--runs", o->runs, "seeded runs (per cell for lateral-goal)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--first-seed", o->first_seed, "seed of the first run (then +1 per run)");
  cmd->add_flag("--json", o->json, "print the metrics as one JSON object (keys E_ap, E_mp, E_ay, E_my, success, collisions)");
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
      fs::create_directories(o->out);
      if (o->name == "circle" || o->name == "lemniscate") return tracking_experiment(*o);
      if (o->name == "lateral-goal") return lateral_goal_experiment(*o);
      return hybrid_experiment(*o);
    };
  });
}

}  // namespace hyfcq::cli
