#include "hyfcq/common/enum_names.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

namespace hyfcq {
namespace {

enum class Phase : uint8_t { kIdle = 0, kRunning, kDone };

const char* to_string(Phase phase) {
  static constexpr std::array kNames{"idle", "running", "done"};
  return enum_name<Phase::kDone>(phase, kNames, "?");
}

TEST(EnumNames, EachEnumeratorHasItsName) {
  EXPECT_STREQ(to_string(Phase::kIdle), "idle");
  EXPECT_STREQ(to_string(Phase::kRunning), "running");
  EXPECT_STREQ(to_string(Phase::kDone), "done");
}

TEST(EnumNames, AValueOutsideTheTableGetsTheFallback) {
  EXPECT_STREQ(to_string(static_cast<Phase>(3)), "?");
  EXPECT_STREQ(to_string(static_cast<Phase>(255)), "?");
}

TEST(EnumNames, WorksInConstantExpressions) {
  static constexpr std::array kNames{"idle", "running", "done"};
  constexpr const char* kName = enum_name<Phase::kDone>(Phase::kRunning, kNames, "?");
  EXPECT_STREQ(kName, "running");
}

}  // namespace
}  // namespace hyfcq
