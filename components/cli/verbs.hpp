#pragma once
/// @file hyfcq's own verbs of the `hyfcq` executable (configure functions of cli::Verb).
#include "cli.hpp"

namespace hyfcq::cli {
/// bench latency (bench.cpp): ping-pong round trips, runtime vs raw Fast DDS.
void configure_bench(CLI::App* bench, Action& action);
/// experiment (experiment.cpp): the paper's experiments as seeded lockstep runs.
void configure_experiment(CLI::App* cmd, Action& action);
/// faults run (faults.cpp): fault campaigns over multi-process deployments.
void configure_faults(CLI::App* cmd, Action& action);
}  // namespace hyfcq::cli
