#pragma once
/// @file Multi-process deployments: start processes in order, prefix their logs, restart
/// them by policy, forward SIGINT/SIGTERM and stop everything cleanly.
///
/// Deployment file (e.g. deploy/sim.yaml):
///   domain_id: 0                   # optional: exported as HYFCQ_DOMAIN_ID to every process
///   stop_timeout_s: 5              # SIGTERM, then SIGKILL after this
///   processes:
///     - name: mapper               # log prefix
///       component: mapper          # runs bin/hyfcq-mapper --name mapper [--params FILE]
///       params: ../config/mapper.yaml
///       restart: on-failure        # never | on-failure | always
///       restart_backoff_s: 0.5     # doubles after each restart, capped at 8 s
///       max_restarts: 5
///       start_delay_s: 0.0         # wait before starting (ordered start)
///       stop_all_on_exit: false    # true: when it ends, stop everything (exit status = its own)
///     - name: sim
///       system: ../config/systems/sim_only.yaml   # runs bin/hyfcq run FILE
///     - name: tool
///       command: [/usr/bin/env, true]             # any command
///       args: [--flag]                            # extra arguments for any kind
///   security: {keystore: ../out/keystore}   # optional DDS-Security (per process: enclave: NAME)
///   signals:                       # fault injection: send a signal at a time
///     - {process: mapper, at_s: 10, signal: KILL}
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace hyfcq::runtime {

enum class RestartPolicy { kNever, kOnFailure, kAlways };

struct ProcessSpec {
  std::string name;
  std::vector<std::string> argv;
  RestartPolicy restart{RestartPolicy::kNever};
  double restart_backoff_s{0.5};
  int max_restarts{5};
  double start_delay_s{0.0};
  bool stop_all_on_exit{false};  ///< when this process ends, stop the deployment (mission done)
  std::string enclave;  ///< DDS-Security enclave (default: name), used when a keystore is set
};

struct ScheduledSignal {
  std::string process;
  double at_s{0.0};
  int signal{0};
};

struct DeploymentConfig {
  std::string source;
  int domain_id{-1};
  /// DDS-Security keystore (`security: {keystore: DIR}`); exported to every process as
  /// HYFCQ_SECURITY_KEYSTORE with HYFCQ_SECURITY_ENCLAVE = its enclave. Empty: no security.
  std::string keystore;
  double stop_timeout_s{5.0};
  std::vector<ProcessSpec> processes;
  std::vector<ScheduledSignal> signals;
};

/// Parses a deployment file. `bin_dir` holds hyfcq and hyfcq-<component> executables.
/// @throws std::runtime_error naming the file and the bad key.
DeploymentConfig load_deployment_file(const std::string& path, const std::string& bin_dir);
RestartPolicy parse_restart_policy(const std::string& text);

/// Runs a deployment in the foreground.
class Launcher {
 public:
  explicit Launcher(DeploymentConfig config);
  /// Starts everything and supervises until all processes ended or a stop was requested.
  /// Returns 0 if every process ended successfully or was stopped by us, 1 otherwise.
  int run();
  /// Async-signal-safe: asks run() to stop all processes.
  void request_stop();

 private:
  DeploymentConfig config_;
  volatile int stop_requested_{0};
};

}  // namespace hyfcq::runtime
