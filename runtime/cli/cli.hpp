#pragma once
/// @file Subcommand registration of the hyfcq CLI.
#include <CLI/CLI.hpp>

#include <functional>

namespace hyfcq::cli {

/// Each add_* registers a subcommand; `action` is set to what main() runs after parsing.
using Action = std::function<int()>;
void add_topic_commands(CLI::App& app, Action& action);
void add_bench_commands(CLI::App& app, Action& action);
/// record, replay, bag (runtime/cli/record.cpp; built when it exists).
void add_record_commands(CLI::App& app, Action& action);
/// experiment (runtime/cli/experiment.cpp): the paper's experiments as seeded lockstep runs.
void add_experiment_commands(CLI::App& app, Action& action);
/// security init/enclave/list/check (runtime/cli/security.cpp): DDS-Security keystores.
void add_security_commands(CLI::App& app, Action& action);

/// Directory of the running executable (bin/).
std::string bin_dir();

}  // namespace hyfcq::cli
