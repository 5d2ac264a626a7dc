#pragma once
/// @file The mission states of the mode manager, shared by everything that reads
/// MissionStatus (the mission monitor, the goal sequencer, the fault campaigns): one enum, one
/// name table. The values are the IDL's MISSION_STATE_* constants (mission.idl; checked at
/// compile time in common/dds msg_conversions.cpp). Pure, no DDS headers.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hyfcq {

enum class MissionState : uint8_t {
  kIdle = 0,
  kPlanning,        ///< first plan for a new goal requested; holding
  kCrawlTracking,   ///< ground tracker follows the trajectory
  kFlyTracking,     ///< aerial tracker follows the trajectory
  kStopForTakeoff,  ///< ground→air junction ahead: stopping on the ground
  kCrawlToFly,      ///< morph command FLY sent; waiting for the FLY configuration
  kTakeoff,         ///< climbing to takeoff_height_m above the morph point
  kHover,           ///< holding the takeoff point for hover_duration_s
  kLand,            ///< descending until touchdown is detected
  kFlyToCrawl,      ///< morph command CRAWL sent; waiting for the CRAWL configuration
  kReplan,          ///< re-plan after a transition or recovery requested; holding
  kGoalReached,
  kHold,              ///< failsafe; see the mode manager's HoldCause and the reason string
  kStopForLanding,    ///< air→ground junction ahead: braking to a hover before the descent
  kTurnAround,        ///< crawling a forward loop of R_min until the goal is ahead (then REPLAN)
  kFlyToLandingSpot,  ///< flying back along the flown path to a spot that is free below
  kGoalFailed,        ///< the goal was given up; on the ground, stopped (see the reason)
};

/// Number of mission states (the last value + 1).
constexpr int kMissionStateCount = static_cast<int>(MissionState::kGoalFailed) + 1;

/// The state's name as logged and as written in campaign files, e.g. "CRAWL_TRACKING".
const char* to_string(MissionState state);

/// The state of a name ("CRAWL_TRACKING"), or nullopt if no state has it.
std::optional<MissionState> parse_mission_state(std::string_view name);

/// The state of an IDL code (MissionStatus.state), or nullopt if out of range.
std::optional<MissionState> mission_state_from_code(uint8_t code);

/// Every state's name, in value order.
std::vector<std::string> mission_state_names();

}  // namespace hyfcq
