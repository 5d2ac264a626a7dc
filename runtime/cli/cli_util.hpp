#pragma once
/// @file Shared pieces of the hyfcq subcommands: one stop flag set by SIGINT/SIGTERM with an
/// interruptible sleep (every wait of the CLI returns early on a signal), number validators for
/// options (the runtime's shared validation: finite, range, integer), no-overwrite checks and
/// "did you mean" hints for topic names.
#include <CLI/CLI.hpp>

#include <chrono>
#include <string>

#include "hyfcq/runtime/validate.hpp"

namespace hyfcq::cli {

/// Blocks SIGINT/SIGTERM in the calling thread and sets the stop flag when one arrives. Call it
/// before any DDS thread exists (so they inherit the blocked mask). Idempotent.
void install_stop_signals();
/// True once SIGINT/SIGTERM arrived (or request_stop() was called).
bool stop_requested();
/// Sets the stop flag and wakes every sleeper (thread-safe).
void request_stop();
/// Sleeps up to `duration`; returns false early when a stop is requested (true: slept it all).
bool sleep_unless_stopped(std::chrono::duration<double> duration);

/// An option validator: the value must be a finite number within `bounds` (an integer with
/// `integer`). The error reads "--rate: 0 is outside (0.01, 1000] Hz".
CLI::Validator number_in(const runtime::validate::Bounds& bounds, const std::string& unit = "",
                         bool integer = false);
/// A DDS domain id option check: integer in [0, 232].
CLI::Validator domain_id();

/// Throws (naming `flag`) if `path` exists and `force` is false: outputs never overwrite.
void refuse_to_overwrite(const std::string& path, bool force, const std::string& what);

/// Logical and DDS names of every table topic.
std::vector<std::string> table_topic_names();
/// " (did you mean 'odometry'?)" for a topic name that is not in the table, or "".
std::string topic_hint(const std::string& name);

}  // namespace hyfcq::cli
