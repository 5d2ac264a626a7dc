#include "hyfcq/runtime/container.hpp"

#include <pthread.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>
#include <stdexcept>
#include <thread>

#include "hyfcq/runtime/security.hpp"
#include "hyfcq/runtime/validate.hpp"
#include "publish_stats.hpp"

namespace hyfcq::runtime {

namespace fs = std::filesystem;

namespace {
[[noreturn]] void fail(const std::string& origin, const std::string& what) {
  throw std::runtime_error(origin + ": " + what);
}

void check_keys(const YAML::Node& node, const std::string& origin, const std::string& where,
                const std::set<std::string>& allowed) {
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(origin, "unknown key '" + key + "' in " + where + " (allowed: " + list + ")");
    }
  }
}

std::string resolve(const std::string& base_dir, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(base_dir) / path).lexically_normal().string();
}

/// Input files named by parameters (`*_file` keys, e.g. scenario_file) are written relative to
/// the repository root, where the tools run. So that a system file works from any working
/// directory, a relative `*_file` value that does not exist relative to the working directory
/// is looked up relative to `base_dir` (the directory of the file that set it) and its parent
/// directories; the first match replaces it (absolute). Values found nowhere are left as they
/// are (outputs, or the component's own "not found" error).
void resolve_file_params(YAML::Node params, const std::string& base_dir) {
  if (!params || !params.IsMap()) return;
  const std::string suffix = "_file";
  for (auto kv : params) {
    const std::string key = kv.first.as<std::string>();
    if (key.size() <= suffix.size() || key.compare(key.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    if (!kv.second.IsScalar()) continue;
    const std::string value = kv.second.Scalar();
    std::error_code ec;
    if (value.empty() || fs::path(value).is_absolute() || fs::exists(value, ec)) continue;
    for (fs::path dir = fs::absolute(base_dir.empty() ? "." : base_dir, ec).lexically_normal();;
         dir = dir.parent_path()) {
      if (fs::exists(dir / value, ec)) {
        params[key] = (dir / value).lexically_normal().string();
        break;
      }
      if (dir == dir.root_path() || dir.empty()) break;
    }
  }
}
}  // namespace

void check_fault_target(const FaultSpec& spec, const SystemConfig& sys, const std::string& where,
                        bool check_component) {
  if (spec.topic != "*" && find_topic(spec.topic) == nullptr) {
    std::vector<std::string> names;
    for (const TopicInfo* t : all_topics()) names.insert(names.end(), {t->name, t->dds_name});
    throw std::runtime_error(where + ": topic '" + spec.topic + "' is not in the topic table" +
                             validate::did_you_mean(spec.topic, names) +
                             " (`hyfcq run FILE --describe-topics` lists a system's topics)");
  }
  if (!check_component || spec.component.empty() || spec.component == "*") return;
  std::vector<std::string> names;
  for (const auto& c : sys.components) names.push_back(c.name);
  if (std::find(names.begin(), names.end(), spec.component) == names.end()) {
    throw std::runtime_error(where + ": component '" + spec.component + "' is not in " + sys.source +
                             validate::did_you_mean(spec.component, names));
  }
}

ExecutorKind parse_executor_kind(const std::string& text) {
  if (text == "isolated") return ExecutorKind::kIsolated;
  if (text == "single") return ExecutorKind::kSingle;
  if (text == "lockstep") return ExecutorKind::kLockstep;
  throw std::invalid_argument("executor '" + text + "' is not one of lockstep, isolated, single");
}

TransportConfig parse_transport(const YAML::Node& node, const std::string& origin,
                                const std::string& base_dir) {
  TransportConfig t;
  if (!node || node.IsNull()) return t;
  if (node.IsScalar()) {
    if (node.as<std::string>() == "localhost") return t;
    fail(origin, "transport '" + node.as<std::string>() +
                     "' is not 'localhost' (other transports: {xml: FILE, profile: NAME})");
  }
  check_keys(node, origin, "transport", {"xml", "profile", "shm_segment_bytes"});
  if (node["xml"]) {
    t.kind = TransportConfig::Kind::kXmlProfile;
    t.xml_file = resolve(base_dir, node["xml"].as<std::string>());
    if (!node["profile"]) fail(origin, "transport.xml needs transport.profile");
    t.xml_profile = node["profile"].as<std::string>();
    if (!fs::exists(t.xml_file)) fail(origin, "transport XML file '" + t.xml_file + "' not found");
  }
  if (node["shm_segment_bytes"]) t.shm_segment_bytes = node["shm_segment_bytes"].as<uint32_t>();
  return t;
}

SystemConfig parse_system(const YAML::Node& root, const std::string& origin,
                          const std::string& base_dir) {
  if (!root.IsMap()) fail(origin, "a system file must be a YAML map");
  check_keys(root, origin, "the system file",
             {"executor", "rate", "duration_s", "domain_id", "transport", "log_level", "faults",
              "components", "name", "description", "security"});
  SystemConfig c;
  c.source = origin;
  try {
    namespace v = validate;
    if (root["executor"]) c.executor = parse_executor_kind(v::yaml_string(root["executor"], origin, "executor"));
    if (root["rate"]) c.real_time_factor = v::yaml_number(root["rate"], origin, "rate", v::limits::kRealTimeFactor);
    if (root["duration_s"]) {
      c.duration_s = v::yaml_number(root["duration_s"], origin, "duration_s", v::limits::kDurationS, "s");
    }
    if (root["domain_id"]) {
      // -1: $HYFCQ_DOMAIN_ID or 0.
      c.domain_id = static_cast<int>(v::yaml_integer(root["domain_id"], origin, "domain_id",
                                                     {-1, v::limits::kDomainId.max}));
    }
    if (root["log_level"]) c.log_level = v::yaml_string(root["log_level"], origin, "log_level");
    if (root["name"]) c.participant_name = v::yaml_string(root["name"], origin, "name");
  } catch (const validate::ValueError& e) {
    throw std::runtime_error(e.what());
  } catch (const std::invalid_argument& e) {
    fail(origin, e.what());
  }
  c.transport = parse_transport(root["transport"], origin, base_dir);
  if (const YAML::Node sec = root["security"]) {
    // security: {keystore: DIR (relative to the file), enclave: NAME (default: name)}
    if (!sec.IsMap()) fail(origin, "security must be a map {keystore: DIR, enclave: NAME}");
    check_keys(sec, origin, "security", {"keystore", "enclave"});
    if (!sec["keystore"]) fail(origin, "security needs 'keystore'");
    c.transport.security.keystore = resolve(base_dir, sec["keystore"].as<std::string>());
    if (sec["enclave"]) c.transport.security.enclave = sec["enclave"].as<std::string>();
  }
  if (const YAML::Node faults = root["faults"]) {
    if (!faults.IsSequence()) fail(origin, "faults must be a list");
    for (size_t i = 0; i < faults.size(); ++i) {
      try {
        const std::string where = origin + " faults[" + std::to_string(i) + "]";
        c.faults.specs.push_back(parse_fault_yaml(faults[i], where));
        check_fault_target(c.faults.specs.back(), c, where, false);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(e.what());
      }
    }
  }
  const YAML::Node comps = root["components"];
  if (!comps || !comps.IsSequence() || comps.size() == 0) {
    fail(origin, "'components' must be a non-empty list");
  }
  std::set<std::string> names;
  for (size_t i = 0; i < comps.size(); ++i) {
    const YAML::Node n = comps[i];
    const std::string where = "components[" + std::to_string(i) + "]";
    if (!n.IsMap()) fail(origin, where + " must be a map");
    check_keys(n, origin, where, {"name", "plugin", "params", "set", "log_level"});
    ComponentEntry e;
    if (!n["plugin"]) fail(origin, where + " needs 'plugin'");
    try {
      e.plugin = validate::yaml_string(n["plugin"], origin, where + ".plugin");
      e.name = n["name"] ? validate::yaml_string(n["name"], origin, where + ".name") : e.plugin;
      e.log_level = n["log_level"] ? validate::yaml_string(n["log_level"], origin, where + ".log_level") : c.log_level;
    } catch (const validate::ValueError& ex) {
      throw std::runtime_error(ex.what());
    }
    if (!names.insert(e.name).second) fail(origin, "component name '" + e.name + "' used twice");
    if (const YAML::Node p = n["params"]) {
      if (p.IsScalar()) {
        const std::string file = resolve(base_dir, p.as<std::string>());
        if (!fs::exists(file)) fail(origin, where + " params file '" + file + "' not found");
        // A directory or a device (found by fuzz_yaml_loaders: `params: .`) is not a file.
        if (!fs::is_regular_file(file)) {
          fail(origin, where + " params file '" + file + "' is not a regular file");
        }
        try {
          e.params = YAML::LoadFile(file);
        } catch (const YAML::Exception& ex) {
          fail(file, std::string("invalid YAML: ") + ex.what());
        }
        e.params_source = file;
        resolve_file_params(e.params, fs::path(file).parent_path().string());
      } else if (p.IsMap()) {
        e.params = YAML::Clone(p);
        resolve_file_params(e.params, base_dir);
        e.params_source = origin + " (" + where + ".params)";
      } else if (!p.IsNull()) {
        fail(origin, where + ".params must be a file name or a map");
      }
    }
    if (const YAML::Node overrides = n["set"]) {
      // `set:` overrides single keys of the params file (e.g. the scenario of every component).
      if (!overrides.IsMap()) fail(origin, where + ".set must be a map");
      YAML::Node merged = e.params ? YAML::Clone(e.params) : YAML::Node(YAML::NodeType::Map);
      YAML::Node set = YAML::Clone(overrides);
      resolve_file_params(set, base_dir);
      for (const auto& kv : set) merged[kv.first.as<std::string>()] = kv.second;
      e.params = merged;
      e.params_source = (e.params_source.empty() ? std::string("defaults") : e.params_source) +
                        " + " + origin + " (" + where + ".set)";
    }
    if (e.params_source.empty()) e.params_source = "defaults";
    c.components.push_back(std::move(e));
  }
  return c;
}

SystemConfig load_system_file(const std::string& path) {
  YAML::Node root = validate::load_yaml_file(path, "system");
  try {
    return parse_system(root, path, fs::path(path).parent_path().string());
  } catch (const YAML::Exception& e) {
    // A value of the wrong kind (found by fuzz_yaml_loaders): name the file too.
    throw std::runtime_error(path + ": bad value: " + e.what());
  }
}

// ---------------------------------------------------------------- Container

Container::Container(SystemConfig config) : config_(std::move(config)) {
  // Check every plugin and log level before touching DDS, so config errors come first.
  for (const auto& e : config_.components) {
    parse_log_level(e.log_level);
    load_component_plugin(e.plugin);
  }
  ParticipantConfig pc;
  pc.name = config_.participant_name;
  pc.domain_id = config_.domain_id;
  pc.transport = config_.transport;
  participant_ = std::make_unique<Participant>(pc);
  switch (config_.executor) {
    case ExecutorKind::kLockstep: {
      auto ls = std::make_unique<LockstepExecutor>(config_.real_time_factor);
      lockstep_ = ls.get();
      executor_ = std::move(ls);
      break;
    }
    case ExecutorKind::kSingle:
      executor_ = std::make_unique<ThreadedExecutor>(ThreadedExecutor::Mode::kSingle);
      break;
    case ExecutorKind::kIsolated:
      executor_ = std::make_unique<ThreadedExecutor>(ThreadedExecutor::Mode::kIsolated);
      break;
  }
  for (const auto& e : config_.components) {
    NodeContext ctx;
    ctx.name = e.name;
    ctx.participant = participant_.get();
    ctx.executor = executor_.get();
    ctx.group = std::make_shared<CallbackGroup>(e.name);
    ctx.logger = make_logger(e.name, e.log_level);
    ctx.params = std::make_unique<Parameters>(e.name, e.params, e.params_source);
    ctx.faults = &config_.faults;
    ctx.request_shutdown = [this](const std::string&, int code) { stop(code); };
    executor_->add_group(ctx.group);
    Hosted h;
    h.name = e.name;
    h.node = std::make_unique<Node>(std::move(ctx));
    const ComponentFactory* factory = ComponentRegistry::instance().find(e.plugin);
    try {
      h.component = (*factory)(*h.node);
    } catch (const ParameterError&) {
      throw;
    } catch (const std::exception& ex) {
      throw std::runtime_error("component '" + e.name + "' (" + e.plugin +
                               ") failed to start: " + ex.what());
    }
    h.node->params().check_unknown_keys();
    hosted_.push_back(std::move(h));
  }
}

Container::~Container() {
  stop(exit_code_.load());
  // No callback may run while components are destroyed; the executor (and its clock) stays
  // alive until they are gone, then DDS goes.
  if (executor_) executor_->shutdown();
  for (auto it = hosted_.rbegin(); it != hosted_.rend(); ++it) it->component.reset();
  hosted_.clear();
  executor_.reset();
  participant_.reset();
}

int Container::run() {
  detail::start_gate_from_env(*participant_);  // HYFCQ_WAIT_FOR_REMOTE_READERS_S (recordings)
  if (lockstep_ != nullptr) {
    if (config_.duration_s > 0) {
      lockstep_->run_until(static_cast<int64_t>(config_.duration_s * 1e9));
    } else {
      lockstep_->spin();
    }
  } else {
    std::thread timer;
    if (config_.duration_s > 0) {
      timer = std::thread([this] {
        const int64_t end = steady_now_ns() + static_cast<int64_t>(config_.duration_s * 1e9);
        while (!stopped_.load() && steady_now_ns() < end) {
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        stop(exit_code_.load());
      });
    }
    executor_->spin();
    if (timer.joinable()) timer.join();
  }
  if (!detail::write_publish_report_from_env(*participant_) && exit_code_.load() == 0) exit_code_.store(1);
  return exit_code_.load();
}

void Container::stop(int exit_code) {
  if (stopped_.exchange(true)) return;
  exit_code_.store(exit_code);
  if (executor_) executor_->stop();
}

Node* Container::node(const std::string& name) {
  for (auto& h : hosted_) {
    if (h.name == name) return h.node.get();
  }
  return nullptr;
}

Component* Container::component(const std::string& name) {
  for (auto& h : hosted_) {
    if (h.name == name) return h.component.get();
  }
  return nullptr;
}

// ---------------------------------------------------------------- signals

void watch_termination_signals(std::function<void(int)> on_signal) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set, on_signal = std::move(on_signal)]() mutable {
    for (;;) {
      int signo = 0;
      if (sigwait(&set, &signo) == 0) on_signal(signo);
    }
  }).detach();
}

// ---------------------------------------------------------------- standalone main

int print_topic_uses(SystemConfig sys) {
  // Construct the components (without running them) on an unused domain with security off,
  // and list the topics their writers and readers were created on.
  unsetenv(security::kKeystoreEnv);
  unsetenv(security::kEnclaveEnv);
  sys.transport.security = SecurityConfig{};
  sys.transport.kind = TransportConfig::Kind::kNoNetwork;  // nothing is sent or bound
  sys.domain_id = 232;
  sys.duration_s = 0;
  for (auto& e : sys.components) e.log_level = "warn";
  Container container(sys);
  for (const auto& [topic, use] : container.participant().topic_uses()) {
    if (use.publishes) std::cout << "publish " << topic << " " << use.type_name << "\n";
    if (use.subscribes) std::cout << "subscribe " << topic << " " << use.type_name << "\n";
  }
  return 0;
}

int standalone_main(int argc, char** argv, const char* component) {
  CLI::App app{std::string("hyfcq component '") + component +
               "' as its own process (discovers the others over DDS)."};
  std::string params_file, name = component, log_level = "info", executor = "isolated";
  std::string transport_xml, transport_profile;
  int domain = -1;
  double duration = 0.0;
  std::vector<std::string> faults;
  std::vector<std::string> overrides;
  bool describe = false;
  bool describe_topics = false;
  bool unsafe_defaults = false;
  std::string keystore, enclave;
  app.add_option("-p,--params", params_file, "YAML parameter file of this component");
  app.add_option("-n,--name", name, "instance name (log prefix, fault targeting)");
  // The shared validation (validate.hpp) for the numbers of the command line, as in `hyfcq`.
  auto number_check = [](validate::Bounds bounds, std::string unit, bool integer) {
    return [=](const std::string& text) {
      const auto problem = validate::problem(text, bounds, unit, integer);
      return problem ? *problem : std::string();
    };
  };
  app.add_option("-d,--domain", domain, "DDS domain id (default: $HYFCQ_DOMAIN_ID or 0)")
      ->check(number_check(validate::limits::kDomainId, "", true));
  app.add_option("-l,--log-level", log_level, "trace|debug|info|warn|error|off");
  app.add_option("--duration", duration, "exit after this many seconds (0 = until SIGINT/SIGTERM)")
      ->check(number_check(validate::limits::kDurationS, "s", false));
  app.add_option("--fault", faults, "fault hook TOPIC[@COMPONENT]:drop=P,delay_ms=D,... (repeatable)");
  app.add_option("--set", overrides, "override one parameter: KEY=VALUE (YAML value; repeatable)");
  app.add_option("--transport-xml", transport_xml, "opt-in Fast DDS XML profile file (deploy/)");
  app.add_option("--transport-profile", transport_profile, "participant profile name in that file");
  app.add_option("--keystore", keystore,
                 "DDS-Security keystore (hyfcq security init); default: $HYFCQ_SECURITY_KEYSTORE");
  app.add_option("--enclave", enclave,
                 "enclave in the keystore (default: $HYFCQ_SECURITY_ENCLAVE, else --name)");
  app.add_flag("--describe", describe, "print the component's parameters and exit");
  app.add_flag("--describe-topics", describe_topics,
               "print the DDS topics the component publishes/subscribes ('publish|subscribe "
               "TOPIC TYPE' lines; security off, domain 232) and exit");
  app.add_flag("--unsafe-fastdds-default-transport", unsafe_defaults,
               "use Fast DDS's default transports (multicast on every interface); only for the "
               "packet-capture test's positive control inside a private namespace")
      ->group("");
  CLI11_PARSE(app, argc, argv);

  try {
    SystemConfig sys;
    sys.source = std::string("hyfcq-") + component;
    sys.participant_name = name;
    sys.executor = ExecutorKind::kIsolated;
    sys.duration_s = duration;
    sys.domain_id = domain;
    sys.log_level = log_level;
    if (!transport_xml.empty()) {
      sys.transport.kind = TransportConfig::Kind::kXmlProfile;
      sys.transport.xml_file = transport_xml;
      sys.transport.xml_profile = transport_profile;
    }
    if (unsafe_defaults) sys.transport.kind = TransportConfig::Kind::kUnsafeFastDdsDefaults;
    sys.transport.security.keystore = keystore;
    sys.transport.security.enclave = enclave;
    for (const auto& f : faults) {
      sys.faults.specs.push_back(parse_fault_flag(f));
      check_fault_target(sys.faults.specs.back(), sys, "--fault '" + f + "'", false);
    }
    ComponentEntry e;
    e.name = name;
    e.plugin = component;
    e.log_level = log_level;
    e.params_source = "defaults";
    if (!params_file.empty()) {
      if (!fs::exists(params_file)) {
        std::cerr << "error: params file '" << params_file << "' not found\n";
        return 2;
      }
      e.params = YAML::LoadFile(params_file);
      e.params_source = params_file;
    }
    for (const auto& o : overrides) {
      const size_t eq = o.find('=');
      if (eq == std::string::npos || eq == 0) {
        std::cerr << "error: --set '" << o << "' must be KEY=VALUE\n";
        return 2;
      }
      if (!e.params || !e.params.IsMap()) e.params = YAML::Node(YAML::NodeType::Map);
      e.params[o.substr(0, eq)] = YAML::Load(o.substr(eq + 1));
      e.params_source += " + --set " + o.substr(0, eq);
    }
    sys.components.push_back(e);
    if (describe_topics) return print_topic_uses(sys);
    if (describe) {
      // Construct the component on an isolated executor to collect its declarations, on a
      // participant without network or discovery (describing opens no socket).
      sys.duration_s = 0;
      sys.transport = TransportConfig{};
      sys.transport.kind = TransportConfig::Kind::kNoNetwork;
      unsetenv(security::kKeystoreEnv);
      unsetenv(security::kEnclaveEnv);
      Container container(sys);
      std::cout << container.node(name)->params().describe();
      return 0;
    }
    std::atomic<Container*> target{nullptr};
    watch_termination_signals([&target](int) {
      if (Container* c = target.load()) c->stop(0);
    });
    Container container(sys);
    target.store(&container);
    const int code = container.run();
    target.store(nullptr);
    return code;
  } catch (const std::exception& ex) {
    std::cerr << "hyfcq-" << component << ": error: " << ex.what() << "\n";
    return 1;
  }
}

}  // namespace hyfcq::runtime
