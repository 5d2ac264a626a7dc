#pragma once
/// @file The command-line framework: a registry of verbs (top-level subcommands) and the
/// function an application's main() runs. The runtime provides run, launch, topic, component,
/// security, record, replay and bag (runtime_verbs()); an application adds its own verbs
/// (hyfcq's: components/cli) and builds its executable from both.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace hyfcq::cli {

/// What main() runs after parsing: set by the callback of the chosen (sub)command.
using Action = std::function<int()>;

/// One top-level verb: its name and one-line help (what `--help` lists), and the function
/// that declares its options and subcommands on the CLI11 subcommand made for it and sets
/// `action` when it is chosen.
struct Verb {
  std::string name;
  std::string help;
  std::function<void(CLI::App* cmd, Action& action)> configure;
};

/// The runtime's verbs in `--help` order: run, launch, topic, component, security, record,
/// replay, bag.
std::vector<Verb> runtime_verbs();
/// Inserts `verbs` after the verb named `after` in `list` (at the end if there is none).
void insert_verbs(std::vector<Verb>& list, const std::string& after, const std::vector<Verb>& verbs);
/// Parses argv against `verbs` (one is required) and runs the chosen action; an exception is
/// printed as "<program>: error: <what>" and returns 1.
int run_cli(const std::string& program, const std::string& description, const std::vector<Verb>& verbs,
            int argc, char** argv);

// The runtime's verbs (configure functions of runtime_verbs()).
/// topic list/echo/hz/pub/info (runtime/cli/topic.cpp).
void configure_topic(CLI::App* topic, Action& action);
/// record, replay, bag (runtime/cli/record.cpp).
void configure_record(CLI::App* rec, Action& action);
void configure_replay(CLI::App* rep, Action& action);
void configure_bag(CLI::App* bag, Action& action);
/// security init/enclave/list/check (runtime/cli/security.cpp): DDS-Security keystores.
void configure_security(CLI::App* cmd, Action& action);

/// Directory of the running executable (bin/).
std::string bin_dir();

}  // namespace hyfcq::cli
