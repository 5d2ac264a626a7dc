#pragma once
/// @file Servo morphing between the CRAWL and FLY arm configurations.
#include "hyfcq/vehicle_sim/vehicle_config.hpp"

namespace hyfcq::vehicle_sim {

/// Morph state machine: CRAWL --servo FLY--> MORPHING(progress, FLY) --travel time--> FLY, and
/// back. A command towards the other side while morphing reverses the servo from where it is.
class MorphModel {
 public:
  /// @throws std::invalid_argument if travel_time_s <= 0.
  explicit MorphModel(const MorphConfig& config);

  /// Servo command. Returns false (and changes nothing) when `allowed` is false (in the air).
  bool command(MorphConfiguration target, bool allowed);
  void step(double dt_s);

  const MorphStatus& status() const { return status_; }
  bool is(MorphStatus::Phase phase) const { return status_.phase == phase; }

 private:
  MorphConfig config_;
  MorphStatus status_;
};

}  // namespace hyfcq::vehicle_sim
