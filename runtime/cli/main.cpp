// hyfcq: the project's command line. `hyfcq --help` lists the subcommands.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "cli_util.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/runtime/launcher.hpp"
#include "hyfcq/runtime/security.hpp"

namespace hyfcq::runtime {
/// Prints the topics a system's components use (runtime/src/container.cpp).
int print_topic_uses(SystemConfig sys);
}  // namespace hyfcq::runtime

namespace hyfcq::cli {

namespace rt = hyfcq::runtime;
namespace fs = std::filesystem;

std::string bin_dir() {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

namespace {

void add_run_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("run", "Compose the components of a system file into this process");
  auto file = std::make_shared<std::string>();
  auto duration = std::make_shared<double>(-1.0);
  auto rate = std::make_shared<double>(-1.0);
  auto domain = std::make_shared<int>(-2);
  auto faults = std::make_shared<std::vector<std::string>>();
  auto level = std::make_shared<std::string>();
  auto keystore = std::make_shared<std::string>();
  auto enclave = std::make_shared<std::string>();
  auto describe_topics = std::make_shared<bool>(false);
  cmd->add_option("system", *file, "system YAML (e.g. config/systems/sim.yaml)")->required();
  cmd->add_option("--keystore", *keystore, "DDS-Security keystore (overrides the file's security: and $HYFCQ_SECURITY_KEYSTORE)");
  cmd->add_option("--enclave", *enclave, "enclave in the keystore (default: the file's, $HYFCQ_SECURITY_ENCLAVE, the system name)");
  cmd->add_flag("--describe-topics", *describe_topics,
                "print the DDS topics the components publish/subscribe and exit (security off)");
  namespace lim = rt::validate::limits;
  cmd->add_option("--duration", *duration, "stop after S seconds (sim or wall time); overrides the file")
      ->check(number_in(lim::kDurationS, "s"));
  cmd->add_option("--rate", *rate, "lockstep real-time factor (0 = as fast as possible)")
      ->check(number_in(lim::kRealTimeFactor));
  cmd->add_option("-d,--domain", *domain, "DDS domain id (default: file, $HYFCQ_DOMAIN_ID, 0)")->check(domain_id());
  cmd->add_option("--fault", *faults, "fault hook TOPIC[@COMPONENT]:drop=P,delay_ms=D,jitter_ms=J,duplicate=P,corrupt=P,seed=N");
  cmd->add_option("-l,--log-level", *level, "log level for every component");
  cmd->callback([=, &action] {
    action = [=]() -> int {
      rt::SystemConfig sys = rt::load_system_file(*file);
      if (*duration >= 0) sys.duration_s = *duration;
      if (*rate >= 0) sys.real_time_factor = *rate;
      if (*domain >= -1) sys.domain_id = *domain;
      for (const auto& f : *faults) {
        rt::FaultSpec spec = rt::parse_fault_flag(f);
        rt::check_fault_target(spec, sys, "--fault '" + f + "'", true);
        sys.faults.specs.push_back(spec);
      }
      if (!level->empty()) {
        for (auto& c : sys.components) c.log_level = *level;
      }
      if (!keystore->empty()) sys.transport.security.keystore = *keystore;
      if (!enclave->empty()) sys.transport.security.enclave = *enclave;
      if (*describe_topics) return rt::print_topic_uses(sys);
      std::atomic<rt::Container*> target{nullptr};
      rt::watch_termination_signals([&target](int) {
        if (auto* c = target.load()) c->stop(0);
      });
      rt::Container container(sys);
      target.store(&container);
      std::cerr << "hyfcq run: " << sys.components.size() << " component(s) from " << *file
                << " on domain " << container.participant().domain_id() << "\n";
      const int code = container.run();
      target.store(nullptr);
      return code;
    };
  });
}

rt::Launcher* g_launcher = nullptr;

void add_launch_command(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("launch", "Start and supervise a multi-process deployment file");
  auto file = std::make_shared<std::string>();
  auto domain = std::make_shared<int>(-2);
  auto keystore = std::make_shared<std::string>();
  cmd->add_option("deployment", *file, "deployment YAML (e.g. deploy/sim.yaml)")->required();
  cmd->add_option("-d,--domain", *domain, "DDS domain id exported to every process")->check(domain_id());
  cmd->add_option("--keystore", *keystore,
                  "DDS-Security keystore for every process (overrides the file's security:)");
  cmd->callback([=, &action] {
    action = [=]() -> int {
      rt::DeploymentConfig config = rt::load_deployment_file(*file, bin_dir());
      if (*domain >= -1) config.domain_id = *domain;
      if (!keystore->empty()) config.keystore = *keystore;
      if (!config.keystore.empty()) {
        // Every enclave is checked before anything starts: a bad file stops the deployment
        // here, naming the file and the reason (each process checks again at start-up).
        // `command:` processes (maybe without DDS) are left to their own start-up check.
        for (const auto& p : config.processes) {
          if (fs::path(p.argv.front()).filename().string().rfind("hyfcq", 0) != 0) continue;
          const rt::security::CheckResult r = rt::security::check_enclave(config.keystore, p.enclave);
          if (!r.ok()) {
            throw std::runtime_error(*file + ": process '" + p.name + "': DDS-Security enclave '" +
                                     p.enclave + "' is not usable: " + r.message());
          }
        }
      }
      rt::Launcher launcher(config);
      g_launcher = &launcher;
      struct sigaction sa {};
      sa.sa_handler = [](int) {
        if (g_launcher) g_launcher->request_stop();
      };
      sigemptyset(&sa.sa_mask);
      sigaction(SIGINT, &sa, nullptr);
      sigaction(SIGTERM, &sa, nullptr);
      const int code = launcher.run();
      g_launcher = nullptr;
      return code;
    };
  });
}

void add_component_commands(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("component", "List installed component plugins, describe parameters");
  cmd->require_subcommand(1);
  auto* list = cmd->add_subcommand("list", "Component plugins found beside this executable");
  list->callback([&action] {
    action = [] {
      const fs::path lib = fs::path(bin_dir()).parent_path() / "lib";
      std::vector<std::string> names;
      for (const auto& entry : fs::directory_iterator(lib)) {
        const std::string f = entry.path().filename().string();
        const std::string prefix = "libhyfcq_component_";
        if (f.rfind(prefix, 0) == 0 && entry.path().extension() == ".so") {
          names.push_back(f.substr(prefix.size(), f.size() - prefix.size() - 3));
        }
      }
      std::sort(names.begin(), names.end());
      for (const auto& n : names) std::cout << n << "\n";
      return 0;
    };
  });
  auto* describe = cmd->add_subcommand("describe", "Print a component's parameters (name, type, default, range, unit)");
  auto name = std::make_shared<std::string>();
  describe->add_option("component", *name, "component plugin name")->required();
  describe->callback([=, &action] {
    action = [=] {
      const std::string exe = bin_dir() + "/hyfcq-" + *name;
      if (!fs::exists(exe)) {
        std::cerr << "hyfcq: unknown component '" << *name << "' (" << exe << " not found)\n";
        return 1;
      }
      execl(exe.c_str(), exe.c_str(), "--describe", static_cast<char*>(nullptr));
      std::cerr << "hyfcq: cannot run " << exe << "\n";
      return 1;
    };
  });
}

}  // namespace
/// faults run (runtime/cli/faults.cpp): fault campaigns over multi-process deployments.
void add_faults_commands(CLI::App& app, Action& action);

}  // namespace hyfcq::cli

int main(int argc, char** argv) {
  using namespace hyfcq::cli;
  CLI::App app{"hyfcq: autonomy stack for hybrid flying-crawling quadrotors (DDS, no ROS 2)"};
  app.require_subcommand(1);
  Action action;
  add_run_command(app, action);
  add_launch_command(app, action);
  add_topic_commands(app, action);
  add_component_commands(app, action);
  add_bench_commands(app, action);
  add_experiment_commands(app, action);
  add_security_commands(app, action);
  add_faults_commands(app, action);
#if HYFCQ_HAVE_RECORD
  add_record_commands(app, action);
#endif
  CLI11_PARSE(app, argc, argv);
  if (!action) return 0;
  try {
    return action();
  } catch (const std::exception& e) {
    std::cerr << "hyfcq: error: " << e.what() << "\n";
    return 1;
  }
}
