#include "hyfcq/common/mission_state.hpp"

#include <gtest/gtest.h>

#include <set>

namespace hyfcq {
namespace {

TEST(MissionState, EveryNameParsesBackToItsState) {
  const auto names = mission_state_names();
  ASSERT_EQ(static_cast<int>(names.size()), kMissionStateCount);
  std::set<std::string> distinct(names.begin(), names.end());
  EXPECT_EQ(distinct.size(), names.size());
  for (int i = 0; i < kMissionStateCount; ++i) {
    const auto state = static_cast<MissionState>(i);
    EXPECT_EQ(names[i], to_string(state));
    const auto parsed = parse_mission_state(to_string(state));
    ASSERT_TRUE(parsed.has_value()) << names[i];
    EXPECT_EQ(*parsed, state);
    EXPECT_EQ(mission_state_from_code(static_cast<uint8_t>(i)), state);
  }
}

TEST(MissionState, UnknownNamesAndCodesAreRefused) {
  EXPECT_FALSE(parse_mission_state("crawl_tracking").has_value());  // names are upper case
  EXPECT_FALSE(parse_mission_state("").has_value());
  EXPECT_FALSE(parse_mission_state("UNKNOWN").has_value());
  EXPECT_FALSE(mission_state_from_code(static_cast<uint8_t>(kMissionStateCount)).has_value());
  EXPECT_FALSE(mission_state_from_code(255).has_value());
  EXPECT_STREQ(to_string(static_cast<MissionState>(200)), "UNKNOWN");
  EXPECT_STREQ(to_string(MissionState::kCrawlTracking), "CRAWL_TRACKING");
  EXPECT_STREQ(to_string(MissionState::kGoalFailed), "GOAL_FAILED");
}

}  // namespace
}  // namespace hyfcq
