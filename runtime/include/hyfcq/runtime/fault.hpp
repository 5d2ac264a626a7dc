#pragma once
/// @file Fault hooks on the receiving side of a subscription (tests and fault campaigns).
/// Off by default: a subscription without a matching FaultSpec pays one null-pointer check.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <mutex>
#include <random>
#include <string>
#include <vector>

namespace hyfcq::runtime {

/// What to do to samples of one topic received by one (or every) component.
struct FaultSpec {
  std::string topic;          ///< logical or DDS topic name
  std::string component;      ///< receiving component instance; empty = every component
  double drop_probability{0.0};
  int64_t delay_ns{0};        ///< added delay (fixed part)
  int64_t jitter_ns{0};       ///< uniform in [-jitter, +jitter], total delay clamped at >= 0
  double duplicate_probability{0.0};
  double corrupt_probability{0.0};  ///< flip random bytes of the serialized payload
  uint64_t seed{1};

  bool active() const {
    return drop_probability > 0 || delay_ns > 0 || jitter_ns > 0 || duplicate_probability > 0 ||
           corrupt_probability > 0;
  }
};

/// Parses "topic[@component]:drop=0.3,delay_ms=50,jitter_ms=20,duplicate=0.1,corrupt=0.05,seed=3".
/// @throws std::invalid_argument naming the bad part.
FaultSpec parse_fault_flag(const std::string& text);
/// Parses one YAML map {topic, component, drop, delay_ms, jitter_ms, duplicate, corrupt, seed}.
FaultSpec parse_fault_yaml(const YAML::Node& node, const std::string& origin);

/// The fault specs of a run; matched per (topic, component) when a subscription is created.
struct FaultPlan {
  std::vector<FaultSpec> specs;
  /// First spec that applies, or nullptr.
  const FaultSpec* find(const std::string& logical_topic, const std::string& dds_topic,
                        const std::string& component) const;
};

/// Decisions for one received sample.
struct FaultDecision {
  bool drop{false};
  int copies{1};          ///< 2 when duplicated
  int64_t delay_ns{0};
  bool corrupt{false};
};

/// Seeded, thread-safe fault decisions and counters for one subscription.
class FaultInjector {
 public:
  FaultInjector(FaultSpec spec, const std::string& salt);
  FaultDecision decide();
  /// Flips 1..4 random bytes after the 4-byte encapsulation header.
  void corrupt(uint8_t* data, size_t size);
  const FaultSpec& spec() const { return spec_; }

  uint64_t dropped() const { return dropped_; }
  uint64_t duplicated() const { return duplicated_; }
  uint64_t delayed() const { return delayed_; }
  uint64_t corrupted() const { return corrupted_; }

 private:
  FaultSpec spec_;
  std::mutex mutex_;
  std::mt19937_64 rng_;
  uint64_t dropped_{0}, duplicated_{0}, delayed_{0}, corrupted_{0};
};

}  // namespace hyfcq::runtime
