#include "hyfcq/vehicle_sim/morph_model.hpp"

#include <algorithm>
#include <stdexcept>

namespace hyfcq::vehicle_sim {
namespace {

MorphStatus::Phase settled_phase(MorphConfiguration c) {
  return c == MorphConfiguration::kFly ? MorphStatus::Phase::kFly : MorphStatus::Phase::kCrawl;
}

}  // namespace

MorphModel::MorphModel(const MorphConfig& config) : config_(config) {
  if (!(config.travel_time_s > 0.0)) {
    throw std::invalid_argument("MorphConfig: travel_time_s must be > 0");
  }
  status_.phase = settled_phase(config.initial);
  status_.target = config.initial;
  status_.progress = 1.0;
}

bool MorphModel::command(MorphConfiguration target, bool allowed) {
  if (target == status_.target) return true;  // already there or on the way
  if (!allowed) return false;
  // Reversing mid-travel: the remaining fraction becomes the travelled one.
  status_.progress = status_.phase == MorphStatus::Phase::kMorphing ? 1.0 - status_.progress : 0.0;
  status_.target = target;
  status_.phase = MorphStatus::Phase::kMorphing;
  return true;
}

void MorphModel::step(double dt_s) {
  if (status_.phase != MorphStatus::Phase::kMorphing) return;
  status_.progress = std::min(1.0, status_.progress + dt_s / config_.travel_time_s);
  if (status_.progress >= 1.0) {
    status_.progress = 1.0;
    status_.phase = settled_phase(status_.target);
  }
}

}  // namespace hyfcq::vehicle_sim
