// hyfcq security: DDS-Security keystores and enclaves (sros2-like, simpler).
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli.hpp"
#include "cli_util.hpp"
#include "hyfcq/runtime/launcher.hpp"
#include "hyfcq/runtime/security.hpp"
#include "hyfcq/runtime/topic_registry.hpp"

namespace hyfcq::cli {

namespace rt = hyfcq::runtime;
namespace sec = hyfcq::runtime::security;
namespace fs = std::filesystem;

namespace {

sec::DomainRange parse_domains(const std::string& text) {
  sec::DomainRange d;
  if (text.empty()) return d;
  const size_t dash = text.find('-');
  try {
    d.min = std::stoi(text.substr(0, dash));
    d.max = dash == std::string::npos ? d.min : std::stoi(text.substr(dash + 1));
  } catch (const std::exception&) {
    throw sec::SecurityError("--domains '" + text + "' is not MIN-MAX (e.g. 0-230)");
  }
  if (d.min < 0 || d.max > 232 || d.min > d.max) {
    throw sec::SecurityError("--domains '" + text + "' is not a range within 0-232");
  }
  return d;
}

/// A topic given on the command line: a DDS name (rt/...) or a logical name of the topic table.
std::string dds_topic(const std::string& name) {
  if (name.rfind("rt/", 0) == 0) return name;
  if (const rt::TopicInfo* t = rt::find_topic(name)) return t->dds_name;
  throw sec::SecurityError("unknown topic '" + name +
                           "' (give a topic of `hyfcq topic list` or a DDS name rt/...)");
}

/// Runs `argv --describe-topics` (security off, domain 232) and adds what it reports.
void add_described_topics(const std::vector<std::string>& argv, const std::string& what,
                          sec::TopicPermissions& topics) {
  std::vector<std::string> cmd = argv;
  cmd.push_back("--describe-topics");
  const sec::ToolResult r = sec::run_tool(cmd, {{"HYFCQ_DOMAIN_ID", "232"}},
                                          {sec::kKeystoreEnv, sec::kEnclaveEnv});
  if (r.exit_code != 0) {
    throw sec::SecurityError("cannot derive the topics of " + what + ": " + cmd.front() +
                             " --describe-topics exited with " + std::to_string(r.exit_code) +
                             ":\n" + r.err + r.out);
  }
  std::istringstream in(r.out);
  std::string kind, topic, type;
  int n = 0;
  while (in >> kind >> topic >> type) {
    if (kind == "publish") topics.publish.insert(topic), ++n;
    if (kind == "subscribe") topics.subscribe.insert(topic), ++n;
  }
  if (n == 0) throw sec::SecurityError(what + " reported no topics:\n" + r.err + r.out);
}

/// Topics of one process of a deployment file.
sec::TopicPermissions deployment_topics(const rt::ProcessSpec& p, const std::string& file) {
  sec::TopicPermissions t;
  const std::string exe = fs::path(p.argv.front()).filename().string();
  if (exe.rfind("hyfcq", 0) != 0) {
    throw sec::SecurityError(file + ": process '" + p.name + "' is a command (" + p.argv.front() +
                             "): give its topics with --publish/--subscribe");
  }
  add_described_topics(p.argv, "process '" + p.name + "' of " + file, t);
  return t;
}

void print_topics(const std::string& name, const sec::TopicPermissions& t) {
  std::cout << "enclave " << name << ": publish " << t.publish.size() << ", subscribe "
            << t.subscribe.size() << " topic(s)\n";
  for (const auto& p : t.publish) std::cout << "  publish   " << p << "\n";
  for (const auto& s : t.subscribe) std::cout << "  subscribe " << s << "\n";
}

}  // namespace

void configure_security(CLI::App* cmd, Action& action) {
  cmd->require_subcommand(1);
  cmd->footer(
      "Typical use:\n"
      "  hyfcq security init out/keystore\n"
      "  hyfcq security enclave out/keystore --deployment deploy/sim_secure.yaml   # every process\n"
      "  hyfcq security enclave out/keystore recorder --subscribe odometry --subscribe map\n"
      "  hyfcq security check out/keystore\n"
      "  hyfcq launch deploy/sim_secure.yaml\n"
      "Processes pick the keystore up from HYFCQ_SECURITY_KEYSTORE (enclave: "
      "HYFCQ_SECURITY_ENCLAVE, default the participant name), --keystore/--enclave, or a "
      "system/deployment file's `security: {keystore: DIR}`.");

  // init
  auto* init = cmd->add_subcommand("init", "Create a keystore: identity CA, permissions CA, signed governance");
  auto ks_init = std::make_shared<std::string>();
  auto ca_days = std::make_shared<int>(3650);
  auto domains_init = std::make_shared<std::string>("0-230");
  init->add_option("keystore", *ks_init, "keystore directory (created; must not be a keystore yet)")->required();
  init->add_option("--days", *ca_days, "validity of the CA certificates [days]")->check(number_in({1, 36500}, "days", true));
  init->add_option("--domains", *domains_init, "DDS domain ids the governance covers, MIN-MAX");
  init->callback([=, &action] {
    action = [=] {
      sec::InitOptions o;
      o.ca_validity_days = *ca_days;
      o.domains = parse_domains(*domains_init);
      sec::init_keystore(*ks_init, o);
      std::cout << "keystore " << *ks_init << ": identity CA, permissions CA, governance "
                << "(domains " << o.domains.min << "-" << o.domains.max << ": discovery, liveliness "
                << "and every topic encrypted, access controlled)\n";
      return 0;
    };
  });

  // enclave
  auto* enc = cmd->add_subcommand(
      "enclave",
      "Create a process identity (key + certificate) and its signed permissions; topics from a "
      "deployment's process, a component, a system file, or --publish/--subscribe");
  auto ks = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>();
  auto deployment = std::make_shared<std::string>();
  auto component = std::make_shared<std::string>();
  auto system = std::make_shared<std::string>();
  auto pubs = std::make_shared<std::vector<std::string>>();
  auto subs = std::make_shared<std::vector<std::string>>();
  auto days = std::make_shared<int>(365);
  auto backdate = std::make_shared<int>(0);
  auto domains = std::make_shared<std::string>("0-230");
  enc->add_option("keystore", *ks, "keystore directory")->required();
  enc->add_option("name", *name,
                  "enclave name (with --deployment: a process name; omitted: every process)");
  enc->add_option("--deployment", *deployment, "derive the topics from this deployment file's process NAME");
  enc->add_option("--component", *component, "derive the topics from this component (bin/hyfcq-COMPONENT)");
  enc->add_option("--system", *system, "derive the topics from this system file (all its components)");
  enc->add_option("--publish", *pubs, "also allow publishing this topic (logical or rt/... name; repeatable)");
  enc->add_option("--subscribe", *subs, "also allow subscribing this topic (repeatable)");
  enc->add_option("--days", *days, "certificate and permissions validity [days]")->check(number_in({0, 36500}, "days", true));
  enc->add_option("--backdate-days", *backdate,
                  "validity starts this many days ago (with --days smaller: an expired enclave, for tests)")
      ->check(number_in({0, 36500}, "days", true));
  enc->add_option("--domains", *domains, "DDS domain ids the permissions allow, MIN-MAX");
  enc->callback([=, &action] {
    action = [=] {
      sec::EnclaveOptions base;
      base.validity_days = *days;
      base.backdate_days = *backdate;
      base.domains = parse_domains(*domains);
      for (const auto& t : *pubs) base.topics.publish.insert(dds_topic(t));
      for (const auto& t : *subs) base.topics.subscribe.insert(dds_topic(t));
      std::vector<std::pair<std::string, sec::EnclaveOptions>> todo;
      if (!deployment->empty()) {
        const rt::DeploymentConfig d = rt::load_deployment_file(*deployment, bin_dir());
        bool found = false;
        for (const auto& p : d.processes) {
          if (!name->empty() && p.name != *name) continue;
          found = true;
          sec::EnclaveOptions o = base;
          const sec::TopicPermissions t = deployment_topics(p, *deployment);
          o.topics.publish.insert(t.publish.begin(), t.publish.end());
          o.topics.subscribe.insert(t.subscribe.begin(), t.subscribe.end());
          todo.emplace_back(p.enclave, o);
        }
        if (!found) throw sec::SecurityError(*deployment + ": no process '" + *name + "'");
      } else {
        if (name->empty()) throw sec::SecurityError("give an enclave NAME (or --deployment FILE)");
        sec::EnclaveOptions o = base;
        if (!component->empty()) {
          add_described_topics({bin_dir() + "/hyfcq-" + *component}, "component '" + *component + "'",
                               o.topics);
        }
        if (!system->empty()) {
          add_described_topics({bin_dir() + "/hyfcq", "run", *system}, "system " + *system, o.topics);
        }
        if (o.topics.publish.empty() && o.topics.subscribe.empty()) {
          throw sec::SecurityError("enclave '" + *name +
                                   "' would allow no topic: give --deployment, --component, "
                                   "--system, --publish or --subscribe");
        }
        todo.emplace_back(*name, o);
      }
      for (const auto& [enclave, o] : todo) {
        sec::create_enclave(*ks, enclave, o);
        print_topics(enclave, o.topics);
      }
      return 0;
    };
  });

  // list
  auto* list = cmd->add_subcommand("list", "List the enclaves of a keystore with their state");
  auto ks_list = std::make_shared<std::string>();
  list->add_option("keystore", *ks_list, "keystore directory")->required();
  list->callback([=, &action] {
    action = [=] {
      for (const auto& e : sec::list_enclaves(*ks_list)) {
        const sec::CheckResult r = sec::check_enclave(*ks_list, e);
        const sec::TopicPermissions t = sec::read_enclave_topics(*ks_list, e);
        std::cout << e << "  publish " << t.publish.size() << ", subscribe " << t.subscribe.size()
                  << "  " << (r.ok() ? std::string("ok") : r.message()) << "\n";
      }
      return 0;
    };
  });

  // check
  auto* check = cmd->add_subcommand(
      "check", "Verify enclaves: files present, signatures, validity, key/certificate, subject");
  auto ks_check = std::make_shared<std::string>();
  auto names = std::make_shared<std::vector<std::string>>();
  check->add_option("keystore", *ks_check, "keystore directory")->required();
  check->add_option("enclaves", *names, "enclaves to check (default: all)");
  check->callback([=, &action] {
    action = [=] {
      std::vector<std::string> todo = *names;
      if (todo.empty()) todo = sec::list_enclaves(*ks_check);
      if (todo.empty()) {
        std::cerr << "hyfcq security check: no enclaves in '" << *ks_check << "'\n";
        return 1;
      }
      int bad = 0;
      for (const auto& e : todo) {
        const sec::CheckResult r = sec::check_enclave(*ks_check, e);
        std::cout << e << ": " << (r.ok() ? "ok" : std::string(sec::to_string(r.status)) + ": " +
                                                        r.message())
                  << "\n";
        bad += r.ok() ? 0 : 1;
      }
      return bad == 0 ? 0 : 1;
    };
  });
}

}  // namespace hyfcq::cli
