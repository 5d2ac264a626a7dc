#include "hyfcq/runtime/launcher.hpp"

#include <poll.h>
#include <signal.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <set>
#include <stdexcept>

#include "hyfcq/runtime/child_process.hpp"
#include "hyfcq/runtime/clock.hpp"
#include "hyfcq/runtime/validate.hpp"

namespace hyfcq::runtime {

namespace fs = std::filesystem;

RestartPolicy parse_restart_policy(const std::string& text) {
  if (text == "never") return RestartPolicy::kNever;
  if (text == "on-failure") return RestartPolicy::kOnFailure;
  if (text == "always") return RestartPolicy::kAlways;
  throw std::invalid_argument("restart policy '" + text + "' is not never, on-failure or always");
}

namespace {
[[noreturn]] void fail(const std::string& origin, const std::string& what) {
  throw std::runtime_error(origin + ": " + what);
}

int parse_signal(const std::string& origin, const std::string& name) {
  static const std::map<std::string, int> kSignals = {
      {"KILL", SIGKILL}, {"TERM", SIGTERM}, {"INT", SIGINT}, {"STOP", SIGSTOP}, {"CONT", SIGCONT}};
  auto it = kSignals.find(name);
  if (it == kSignals.end()) fail(origin, "signal '" + name + "' is not KILL, TERM, INT, STOP or CONT");
  return it->second;
}

std::string resolve(const std::string& base, const std::string& p) {
  if (fs::path(p).is_absolute()) return p;
  return (fs::path(base) / p).lexically_normal().string();
}
}  // namespace

namespace {
DeploymentConfig parse_deployment_file(const std::string& path, const std::string& bin_dir);
}  // namespace

DeploymentConfig load_deployment_file(const std::string& path, const std::string& bin_dir) {
  try {
    return parse_deployment_file(path, bin_dir);
  } catch (const validate::ValueError& e) {
    throw std::runtime_error(e.what());
  } catch (const YAML::Exception& e) {
    // Every conversion below goes through validate::yaml_*; this is the last net.
    fail(path, std::string("bad value: ") + e.what());
  }
}

namespace {
DeploymentConfig parse_deployment_file(const std::string& path, const std::string& bin_dir) {
  namespace v = validate;
  YAML::Node root = v::load_yaml_file(path, "deployment");
  const std::string base = fs::path(path).parent_path().string();
  DeploymentConfig c;
  c.source = path;
  const std::set<std::string> top = {"domain_id", "stop_timeout_s", "processes", "signals",
                                     "name", "description", "security"};
  for (const auto& kv : root) {
    if (!top.count(kv.first.as<std::string>())) {
      fail(path, "unknown key '" + kv.first.as<std::string>() +
                     "' (allowed: domain_id, stop_timeout_s, processes, signals, security)");
    }
  }
  if (!root.IsMap()) fail(path, "a deployment file must be a YAML map");
  if (root["domain_id"]) {
    c.domain_id = static_cast<int>(v::yaml_integer(root["domain_id"], path, "domain_id", {-1, v::limits::kDomainId.max}));
  }
  if (root["stop_timeout_s"]) {
    c.stop_timeout_s = v::yaml_number(root["stop_timeout_s"], path, "stop_timeout_s", {0, 3600}, "s");
  }
  if (const YAML::Node sec = root["security"]) {
    if (!sec.IsMap() || !sec["keystore"] || sec.size() != 1) {
      fail(path, "security must be {keystore: DIR} (DIR relative to the file)");
    }
    c.keystore = resolve(base, v::yaml_string(sec["keystore"], path, "security.keystore"));
  }
  const YAML::Node procs = root["processes"];
  if (!procs || !procs.IsSequence() || procs.size() == 0) fail(path, "'processes' must be a non-empty list");
  std::set<std::string> names;
  const std::set<std::string> keys = {"name", "component", "system", "command", "args", "params",
                                      "restart", "restart_backoff_s", "max_restarts",
                                      "start_delay_s", "log_level", "stop_all_on_exit",
                                      "enclave"};
  for (size_t i = 0; i < procs.size(); ++i) {
    const YAML::Node n = procs[i];
    const std::string where = "processes[" + std::to_string(i) + "]";
    if (!n.IsMap()) fail(path, where + " must be a map");
    auto str = [&](const char* key) { return v::yaml_string(n[key], path, where + "." + key); };
    for (const auto& kv : n) {
      if (!keys.count(kv.first.as<std::string>())) {
        fail(path, "unknown key '" + kv.first.as<std::string>() + "' in " + where);
      }
    }
    ProcessSpec p;
    const int kinds = (n["component"] ? 1 : 0) + (n["system"] ? 1 : 0) + (n["command"] ? 1 : 0);
    if (kinds != 1) fail(path, where + " needs exactly one of component, system, command");
    if (n["component"]) {
      const std::string comp = str("component");
      p.name = n["name"] ? str("name") : comp;
      p.argv = {(fs::path(bin_dir) / ("hyfcq-" + comp)).string(), "--name", p.name};
      if (n["params"]) {
        const std::string file = resolve(base, str("params"));
        if (!fs::exists(file)) fail(path, where + " params file '" + file + "' not found");
        if (!fs::is_regular_file(file)) {
          fail(path, where + " params file '" + file + "' is not a regular file");
        }
        p.argv.insert(p.argv.end(), {"--params", file});
      }
      if (n["log_level"]) p.argv.insert(p.argv.end(), {"--log-level", str("log_level")});
    } else if (n["system"]) {
      const std::string file = resolve(base, str("system"));
      if (!fs::exists(file)) fail(path, where + " system file '" + file + "' not found");
      if (!fs::is_regular_file(file)) {
        fail(path, where + " system file '" + file + "' is not a regular file");
      }
      p.name = n["name"] ? str("name") : fs::path(file).stem().string();
      p.argv = {(fs::path(bin_dir) / "hyfcq").string(), "run", file};
    } else {
      p.argv = v::yaml_strings(n["command"], path, where + ".command");
      if (p.argv.empty()) fail(path, where + ".command is empty");
      p.name = n["name"] ? str("name") : fs::path(p.argv[0]).filename().string();
    }
    if (n["args"]) {
      for (const auto& a : v::yaml_strings(n["args"], path, where + ".args")) p.argv.push_back(a);
    }
    try {
      if (n["restart"]) p.restart = parse_restart_policy(str("restart"));
    } catch (const std::invalid_argument& e) {
      fail(path, where + ": " + e.what());
    }
    if (n["restart_backoff_s"]) {
      p.restart_backoff_s = v::yaml_number(n["restart_backoff_s"], path, where + ".restart_backoff_s", {0, 3600}, "s");
    }
    if (n["max_restarts"]) {
      p.max_restarts = static_cast<int>(v::yaml_integer(n["max_restarts"], path, where + ".max_restarts", {0, 1e6}));
    }
    // One check for every start delay (1e300, .inf, .nan are errors, not "never start").
    if (n["start_delay_s"]) {
      p.start_delay_s = v::yaml_number(n["start_delay_s"], path, where + ".start_delay_s", v::limits::kDelayS, "s");
    }
    if (n["stop_all_on_exit"]) p.stop_all_on_exit = v::yaml_bool(n["stop_all_on_exit"], path, where + ".stop_all_on_exit");
    p.enclave = n["enclave"] ? str("enclave") : p.name;
    if (!names.insert(p.name).second) fail(path, "process name '" + p.name + "' used twice");
    c.processes.push_back(std::move(p));
  }
  if (const YAML::Node sigs = root["signals"]) {
    if (!sigs.IsSequence()) fail(path, "signals must be a list");
    for (size_t i = 0; i < sigs.size(); ++i) {
      const std::string where = "signals[" + std::to_string(i) + "]";
      const YAML::Node n = sigs[i];
      if (!n.IsMap() || !n["process"] || !n["at_s"] || !n["signal"]) {
        fail(path, where + " must be {process: NAME, at_s: S, signal: KILL|TERM|INT|STOP|CONT}");
      }
      ScheduledSignal s;
      s.process = v::yaml_string(n["process"], path, where + ".process");
      if (!names.count(s.process)) {
        fail(path, where + " names unknown process '" + s.process + "'" +
                       v::did_you_mean(s.process, std::vector<std::string>(names.begin(), names.end())));
      }
      s.at_s = v::yaml_number(n["at_s"], path, where + ".at_s", v::limits::kDelayS, "s");
      s.signal = parse_signal(path, v::yaml_string(n["signal"], path, where + ".signal"));
      c.signals.push_back(s);
    }
  }
  return c;
}
}  // namespace

Launcher::Launcher(DeploymentConfig config) : config_(std::move(config)) {}

void Launcher::request_stop() { stop_requested_ = 1; }

namespace {
struct Child {
  const ProcessSpec* spec;
  ChildProcess proc;       // stdout + stderr in a pipe, own process group
  int restarts{0};
  int64_t start_at_ns{0};  // when to (re)start; -1 = never again
  bool finished{false};
  bool failed{false};
};

void log_line(const std::string& name, const std::string& line) {
  std::cout << "[" << name << "] " << line << "\n" << std::flush;
}

void spawn(Child& c, int domain_id, const std::string& keystore) {
  SpawnOptions options;
  options.output = SpawnOptions::Output::kPipe;
  options.own_process_group = true;
  options.parent_death_signal = SIGTERM;  // no orphans if the launcher dies
  if (domain_id >= 0) options.env.emplace_back("HYFCQ_DOMAIN_ID", std::to_string(domain_id));
  if (!keystore.empty()) {  // DDS-Security: the participant picks these up
    options.env.emplace_back("HYFCQ_SECURITY_KEYSTORE", keystore);
    options.env.emplace_back("HYFCQ_SECURITY_ENCLAVE", c.spec->enclave);
  }
  c.proc = ChildProcess::spawn(c.spec->argv, options);
}

void drain(Child& c, bool flush_partial) {
  for (const std::string& line : c.proc.read_lines(flush_partial)) log_line(c.spec->name, line);
}
}  // namespace

int Launcher::run() {
  std::vector<Child> children;
  const int64_t t0 = steady_now_ns();
  double delay = 0.0;
  for (const auto& p : config_.processes) {
    delay += p.start_delay_s;
    Child c;
    c.spec = &p;
    c.start_at_ns = t0 + static_cast<int64_t>(delay * 1e9);
    children.push_back(std::move(c));
  }
  std::vector<bool> signal_sent(config_.signals.size(), false);
  bool any_failed = false;
  bool stopping = false;
  int64_t stop_deadline = 0;

  for (;;) {
    const int64_t now = steady_now_ns();
    if (stop_requested_ && !stopping) {
      stopping = true;
      stop_deadline = now + static_cast<int64_t>(config_.stop_timeout_s * 1e9);
      log_line("launch", "stopping all processes");
      for (auto& c : children) {
        c.start_at_ns = -1;
        if (c.proc.running()) c.proc.signal_group(SIGTERM);
      }
    }
    if (stopping && now > stop_deadline) {
      for (auto& c : children) {
        if (c.proc.running()) {
          log_line("launch", c.spec->name + " did not stop in time: SIGKILL");
          c.proc.signal_group(SIGKILL);
        }
      }
      stop_deadline = now + 10 * kNsPerS;
    }
    // Start due processes.
    for (auto& c : children) {
      if (!stopping && !c.proc.running() && c.start_at_ns >= 0 && now >= c.start_at_ns && !c.finished) {
        try {
          spawn(c, config_.domain_id, config_.keystore);
          log_line("launch", "started " + c.spec->name + " (pid " + std::to_string(c.proc.pid()) + ")");
        } catch (const std::exception& e) {
          log_line("launch", "cannot start " + c.spec->name + ": " + e.what());
          c.finished = true;
          c.failed = true;
          any_failed = true;
        }
      }
    }
    // Scheduled signals (fault injection).
    for (size_t i = 0; i < config_.signals.size(); ++i) {
      const auto& s = config_.signals[i];
      if (signal_sent[i] || now - t0 < static_cast<int64_t>(s.at_s * 1e9)) continue;
      signal_sent[i] = true;
      for (auto& c : children) {
        if (c.spec->name == s.process && c.proc.running()) {
          log_line("launch", std::string("sending SIG") + sigabbrev_np(s.signal) + " to " + s.process);
          c.proc.signal_group(s.signal);
        }
      }
    }
    // Output.
    std::vector<pollfd> fds;
    for (auto& c : children) {
      if (c.proc.output_fd() >= 0) fds.push_back({c.proc.output_fd(), POLLIN, 0});
    }
    poll(fds.data(), fds.size(), 20);
    for (auto& c : children) drain(c, false);
    // Reap.
    for (auto& c : children) {
      if (!c.proc.running() || !c.proc.poll()) continue;
      const int status = c.proc.status();
      drain(c, true);
      c.proc.close_output();
      c.proc.signal_group(SIGKILL);  // anything the process left in its group
      const bool success = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      log_line("launch", c.spec->name + " " + describe_wait_status(status));
      if (stopping) {
        c.finished = true;
        continue;
      }
      if (c.spec->stop_all_on_exit) {
        c.finished = true;
        c.failed = !success;
        any_failed = any_failed || !success;
        log_line("launch", c.spec->name + " ended: stopping the deployment");
        request_stop();
        continue;
      }
      const bool restart = c.spec->restart == RestartPolicy::kAlways ||
                           (c.spec->restart == RestartPolicy::kOnFailure && !success);
      if (restart && c.restarts < c.spec->max_restarts) {
        const double backoff = std::min(8.0, c.spec->restart_backoff_s * std::pow(2.0, c.restarts));
        ++c.restarts;
        c.start_at_ns = steady_now_ns() + static_cast<int64_t>(backoff * 1e9);
        log_line("launch", "restarting " + c.spec->name + " in " + std::to_string(backoff).substr(0, 4) +
                               " s (restart " + std::to_string(c.restarts) + "/" +
                               std::to_string(c.spec->max_restarts) + ")");
      } else {
        c.finished = true;
        if (!success) {
          c.failed = true;
          any_failed = true;
          if (restart) log_line("launch", c.spec->name + " reached its restart limit");
          log_line("launch", c.spec->name + " failed: stopping the deployment");
          request_stop();
        }
      }
    }
    const bool all_done = std::all_of(children.begin(), children.end(), [](const Child& c) {
      return !c.proc.running() && (c.finished || c.start_at_ns < 0);
    });
    if (all_done) break;
  }
  return any_failed ? 1 : 0;
}

}  // namespace hyfcq::runtime
