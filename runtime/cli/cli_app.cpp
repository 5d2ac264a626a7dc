// The CLI framework (verb registry, run_cli) and the runtime's verbs run, launch, component.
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

void configure_run(CLI::App* cmd, Action& action) {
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

void configure_launch(CLI::App* cmd, Action& action) {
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

void configure_component(CLI::App* cmd, Action& action) {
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

std::vector<Verb> runtime_verbs() {
  return {
      {"run", "Compose the components of a system file into this process", configure_run},
      {"launch", "Start and supervise a multi-process deployment file", configure_launch},
      {"topic", "Inspect and publish topics (any project or PX4 type)", configure_topic},
      {"component", "List installed component plugins, describe parameters", configure_component},
      {"security", "DDS-Security keystores: CAs, governance, per-process enclaves (identity + permissions)",
       configure_security},
      {"record", "Record DDS topics into an MCAP file (serialized CDR, viewable in Foxglove)", configure_record},
      {"replay", "Republish an MCAP recording on DDS with its timing, types and QoS", configure_replay},
      {"bag", "Inspect and repair MCAP recordings", configure_bag},
  };
}

void insert_verbs(std::vector<Verb>& list, const std::string& after, const std::vector<Verb>& verbs) {
  auto at = std::find_if(list.begin(), list.end(), [&](const Verb& v) { return v.name == after; });
  if (at != list.end()) ++at;
  list.insert(at, verbs.begin(), verbs.end());
}

int run_cli(const std::string& program, const std::string& description, const std::vector<Verb>& verbs,
            int argc, char** argv) {
  CLI::App app{description};
  app.require_subcommand(1);
  Action action;
  for (const Verb& verb : verbs) verb.configure(app.add_subcommand(verb.name, verb.help), action);
  CLI11_PARSE(app, argc, argv);
  if (!action) return 0;
  try {
    return action();
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace hyfcq::cli
