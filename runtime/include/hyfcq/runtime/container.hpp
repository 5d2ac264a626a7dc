#pragma once
/// @file Composition: load a set of components into one process from a YAML system file.
///
/// System file (e.g. config/systems/sim.yaml):
///   executor: lockstep        # lockstep (sim time) | isolated (thread per component) | single
///   rate: 0                   # lockstep only: 0 = as fast as possible, 1 = real time
///   duration_s: 0             # stop after this much (sim or wall) time; 0 = until signal
///   domain_id: -1             # -1 = HYFCQ_DOMAIN_ID or 0
///   transport: localhost      # or {xml: deploy/lan.xml, profile: hyfcq_lan}
///   log_level: info
///   faults: [{topic: odometry, component: mode_manager, drop: 0.3, delay_ms: 50}]
///   components:
///     - {name: mapper, plugin: mapper, params: ../mapper.yaml, log_level: debug}
///     - {name: tracker, plugin: ground_tracker, params: {k_y: 1.5}}
///     - {name: sim, plugin: vehicle_sim, params: ../vehicle_sim.yaml, set: {seed: 7}}
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "hyfcq/runtime/component.hpp"
#include "hyfcq/runtime/executor.hpp"
#include "hyfcq/runtime/fault.hpp"
#include "hyfcq/runtime/participant.hpp"

namespace hyfcq::runtime {

enum class ExecutorKind { kIsolated, kSingle, kLockstep };

struct ComponentEntry {
  std::string name;            ///< instance name (unique in the process)
  std::string plugin;          ///< registered component name
  YAML::Node params;           ///< map (may be null)
  std::string params_source;   ///< file path or "<system file> (inline)"
  std::string log_level{"info"};
};

struct SystemConfig {
  std::string source{"<inline>"};
  ExecutorKind executor{ExecutorKind::kIsolated};
  double real_time_factor{0.0};
  double duration_s{0.0};
  int domain_id{-1};
  TransportConfig transport;
  std::string log_level{"info"};
  std::string participant_name{"hyfcq"};
  FaultPlan faults;
  std::vector<ComponentEntry> components;
};

/// Parses a system file; relative params paths are resolved against the file's directory.
/// @throws std::runtime_error naming the file and the bad key.
SystemConfig load_system_file(const std::string& path);
SystemConfig parse_system(const YAML::Node& root, const std::string& origin,
                          const std::string& base_dir);
/// Parses a transport node ("localhost" or {xml, profile}).
TransportConfig parse_transport(const YAML::Node& node, const std::string& origin,
                                const std::string& base_dir);
ExecutorKind parse_executor_kind(const std::string& text);
/// A fault must name a table topic (or '*') and, with `check_component`, a component of `sys`
/// (a typo would otherwise inject nothing, silently). @throws std::runtime_error naming `where`,
/// the name and the nearest valid names.
void check_fault_target(const FaultSpec& spec, const SystemConfig& sys, const std::string& where,
                        bool check_component);

/// One process hosting components on one participant and one executor.
class Container {
 public:
  /// Creates participant, executor and components (loading plugins as needed).
  /// @throws std::runtime_error (bad plugin, bad parameter, DDS failure) with a clear message.
  explicit Container(SystemConfig config);
  ~Container();

  /// Runs until stop(), a component's request_shutdown, or duration_s. Returns the exit code.
  int run();
  /// Thread-safe.
  void stop(int exit_code = 0);

  Participant& participant() { return *participant_; }
  Executor& executor() { return *executor_; }
  /// nullptr unless the executor is lockstep.
  LockstepExecutor* lockstep() { return lockstep_; }
  Node* node(const std::string& name);
  Component* component(const std::string& name);
  const SystemConfig& config() const { return config_; }

 private:
  SystemConfig config_;
  std::unique_ptr<Participant> participant_;
  std::unique_ptr<Executor> executor_;
  LockstepExecutor* lockstep_{nullptr};
  struct Hosted {
    std::string name;
    std::unique_ptr<Node> node;
    std::unique_ptr<Component> component;
  };
  std::vector<Hosted> hosted_;
  std::atomic<int> exit_code_{0};
  std::atomic<bool> stopped_{false};
};

/// Blocks SIGINT/SIGTERM in the calling thread (call first in main, before any thread starts)
/// and starts a thread that calls `on_signal(signo)` when one arrives.
void watch_termination_signals(std::function<void(int)> on_signal);

/// main() of a standalone component executable bin/hyfcq-<component>.
int standalone_main(int argc, char** argv, const char* component);

}  // namespace hyfcq::runtime
