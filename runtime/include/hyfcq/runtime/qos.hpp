#pragma once
/// @file QoS profiles of the topic table (mapped onto Fast DDS QoS in participant.cpp).
#include <cstdint>
#include <string>

namespace hyfcq::runtime {

enum class Reliability : uint8_t { kBestEffort, kReliable };
enum class Durability : uint8_t { kVolatile, kTransientLocal };

/// What a topic needs from DDS. Zero durations mean "infinite / not used".
struct QosProfile {
  Reliability reliability{Reliability::kReliable};
  Durability durability{Durability::kVolatile};
  int32_t history_depth{10};        ///< KEEP_LAST depth
  int64_t deadline_ns{0};           ///< expected max period between samples; 0 = none
  int64_t liveliness_lease_ns{0};   ///< writer liveliness lease (AUTOMATIC); 0 = infinite
  bool large_data{false};           ///< samples may exceed 64 kB (async publish, big buffers)

  std::string describe() const;
};

/// Common profiles.
namespace qos {
/// High-rate state streams (odometry, IMU): best effort, keep last few.
inline QosProfile sensor(int32_t depth = 5, int64_t deadline_ns = 0) {
  return {Reliability::kBestEffort, Durability::kVolatile, depth, deadline_ns, 0, false};
}
/// Commands and setpoints: best effort, newest only.
inline QosProfile command(int64_t deadline_ns = 0) {
  return {Reliability::kBestEffort, Durability::kVolatile, 1, deadline_ns, 0, false};
}
/// Latched state (goal, trajectory, morph state): reliable, transient local, newest only.
inline QosProfile latched(int64_t lease_ns = 0) {
  return {Reliability::kReliable, Durability::kTransientLocal, 1, 0, lease_ns, false};
}
/// Events and status: reliable, volatile.
inline QosProfile events(int32_t depth = 10, int64_t lease_ns = 0) {
  return {Reliability::kReliable, Durability::kVolatile, depth, 0, lease_ns, false};
}
}  // namespace qos

}  // namespace hyfcq::runtime
