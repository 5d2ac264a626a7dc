#include "hyfcq/common/mission_state.hpp"

#include <array>

#include "hyfcq/common/enum_names.hpp"

namespace hyfcq {

namespace {
constexpr std::array<const char*, kMissionStateCount> kNames = {
    "IDLE",        "PLANNING",     "CRAWL_TRACKING", "FLY_TRACKING",     "STOP_FOR_TAKEOFF",
    "CRAWL_TO_FLY", "TAKEOFF",     "HOVER",          "LAND",             "FLY_TO_CRAWL",
    "REPLAN",      "GOAL_REACHED", "HOLD",           "STOP_FOR_LANDING", "TURN_AROUND",
    "FLY_TO_LANDING_SPOT", "GOAL_FAILED"};
}  // namespace

const char* to_string(MissionState state) {
  return enum_name<MissionState::kGoalFailed>(state, kNames, "UNKNOWN");
}

std::optional<MissionState> parse_mission_state(std::string_view name) {
  for (size_t i = 0; i < kNames.size(); ++i) {
    if (name == kNames[i]) return static_cast<MissionState>(i);
  }
  return std::nullopt;
}

std::optional<MissionState> mission_state_from_code(uint8_t code) {
  if (code >= kNames.size()) return std::nullopt;
  return static_cast<MissionState>(code);
}

std::vector<std::string> mission_state_names() { return {kNames.begin(), kNames.end()}; }

}  // namespace hyfcq
