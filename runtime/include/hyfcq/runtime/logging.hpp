#pragma once
/// @file spdlog loggers prefixed by component name, with per-component levels.
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace hyfcq::runtime {

using Logger = std::shared_ptr<spdlog::logger>;

/// Logger named after the component ("[mapper] ..."), writing to stderr.
/// @param level "trace", "debug", "info", "warn", "error", "critical" or "off".
/// @throws std::invalid_argument for an unknown level.
Logger make_logger(const std::string& name, const std::string& level = "info");

/// Parses a level name; throws std::invalid_argument naming the allowed values.
spdlog::level::level_enum parse_log_level(const std::string& level);

}  // namespace hyfcq::runtime
