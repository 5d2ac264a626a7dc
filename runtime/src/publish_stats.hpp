#pragma once
/// @file Private to the runtime: per-topic publication counts of a process and the start gate
/// of a container, both switched on by environment variables (tools such as tests and
/// recordings use them; components never see them):
///   HYFCQ_PUBLISH_REPORT=FILE           at the end of Container::run(), write per DDS topic
///                                       how many samples this process published and how many
///                                       went onto DDS (YAML, see write_publish_report)
///   HYFCQ_WAIT_FOR_REMOTE_READERS_S=S   before Container::run() starts the executor, wait up
///                                       to S seconds until every writer of the process has
///                                       matched a reader of another participant (e.g. a
///                                       running `hyfcq record`), so nothing published is
///                                       missed by it
///   HYFCQ_WAIT_FOR_REMOTE_READERS_MIN=N  ... until every writer has matched N such readers
///                                       (default 1; e.g. two recorders and a test's reader)
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "hyfcq/runtime/participant.hpp"

namespace hyfcq::runtime::detail {

inline constexpr const char* kPublishReportEnv = "HYFCQ_PUBLISH_REPORT";
inline constexpr const char* kWaitForRemoteReadersEnv = "HYFCQ_WAIT_FOR_REMOTE_READERS_S";
inline constexpr const char* kWaitForRemoteReadersMinEnv = "HYFCQ_WAIT_FOR_REMOTE_READERS_MIN";
/// After every writer matched, the readers' side of the match may lag by a few ms.
inline constexpr int64_t kRemoteMatchSettleMs = 250;

/// Publications of one DDS topic by the writers of one participant.
struct TopicPublishCounts {
  uint64_t published{0};         ///< Publisher::publish calls (in-process and DDS)
  uint64_t dds_written{0};       ///< samples DDS accepted (DataWriter::write returned true)
  uint64_t dds_write_failed{0};  ///< DataWriter::write returned false
};

/// True when HYFCQ_PUBLISH_REPORT is set (counting costs a map lookup per publish otherwise
/// avoided).
bool publish_counting_enabled();

/// Counts so far of `participant`'s writers, per DDS topic name.
std::map<std::string, TopicPublishCounts> publish_counts(const Participant& participant);

/// Waits up to `timeout_s` until every writer of `participant` has `min_readers` readers of
/// other participants matched. @returns the DDS names of the topics short of that (empty: all).
std::vector<std::string> wait_for_remote_readers(const Participant& participant, double timeout_s,
                                                 int min_readers = 1);

/// Applies HYFCQ_WAIT_FOR_REMOTE_READERS_S / _MIN (no-op when unset or 0); reports on stderr.
/// @throws std::runtime_error naming the variable when its value is not a number >= 0 (>= 1).
void start_gate_from_env(const Participant& participant);

/// Writes HYFCQ_PUBLISH_REPORT if set:
///   participant: hyfcq_sim
///   topics:
///     rt/hyfcq/odometry: {published: 3500, dds_written: 3500, dds_write_failed: 0}
/// @returns false (after an error on stderr naming the file and the reason) if it cannot.
bool write_publish_report_from_env(const Participant& participant);

}  // namespace hyfcq::runtime::detail
