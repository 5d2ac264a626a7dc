// Bus tests of the hybrid_planner component with the real mapper (scene 1) in a lockstep
// Container: valid requests give a trajectory, bad ones a status with the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <unistd.h>

#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/topics/topics.hpp"
#include "support/bus_component.hpp"

namespace hyfcq {
namespace {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;

struct Seen {
  std::map<uint32_t, m::PlannerStatus> status;
  std::map<uint32_t, m::Trajectory> trajectories;
};
Seen g_seen;

/// Sends scripted plan requests once the map is there, records the answers.
class Requester final : public testing::BusComponent {
 public:
  explicit Requester(rt::Node& node) : BusComponent(node) {
    advertise(rt::topics::kPlanRequest);
    subscribe(rt::topics::kPlannerStatus,
              [](const m::PlannerStatus& s) { g_seen.status[s.request_id()] = s; });
    subscribe(rt::topics::kTrajectory,
              [](const m::Trajectory& t) { g_seen.trajectories[t.request_id()] = t; });
    every(500 * rt::kNsPerMs, [this] { tick(); });
  }

 private:
  void send(uint32_t id, const Eigen::Vector3d& goal, double start_x = 0.0) {
    m::PlanRequest r;
    r.request_id(id);
    r.start_position_m(to_msg(Eigen::Vector3d(start_x, 0.0, 0.0)));
    r.goal_position_m(to_msg(goal));
    r.start_time_ns(now_ns());
    publish(rt::topics::kPlanRequest, r);
  }
  void tick() {
    switch (++ticks_) {
      case 2: send(1, {9.0, 0.0, 0.0}); break;                 // over the wall
      case 3: send(2, {std::nan(""), 0.0, 0.0}); break;        // NaN goal
      case 4: send(3, {40.0, 0.0, 0.0}); break;                // outside the map
      case 5: send(4, {3.0, 0.0, 0.4}); break;                 // inside the block
      case 6: send(5, {1.5, 1.0, 0.0}); break;                 // short ground route
      default: break;
    }
  }
  int ticks_{0};
};
HYFCQ_REGISTER_COMPONENT(Requester, "test_plan_requester")

TEST(HybridPlannerBus, AnswersEveryRequestWithTheRightStatus) {
  const char* src = std::getenv("HYFCQ_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  ASSERT_EQ(chdir(src), 0);
  rt::SystemConfig sys = rt::parse_system(YAML::Load(R"(
executor: lockstep
duration_s: 4.0
components:
  - {plugin: mapper, params: ../../config/mapper.yaml, log_level: warn}
  - {plugin: hybrid_planner, params: ../../config/hybrid_planner.yaml, log_level: error}
  - {plugin: test_plan_requester}
)"), "hybrid_planner_bus_test", std::string(src) + "/config/systems");
  {
    rt::Container c(sys);
    c.run();
  }
  ASSERT_EQ(g_seen.status.size(), 5u);
  EXPECT_EQ(g_seen.status[1].status(), m::PLANNER_STATUS_SOLVED) << g_seen.status[1].reason();
  EXPECT_EQ(g_seen.status[2].status(), m::PLANNER_STATUS_REJECTED);
  EXPECT_NE(g_seen.status[2].reason().find("NaN"), std::string::npos) << g_seen.status[2].reason();
  EXPECT_EQ(g_seen.status[3].status(), m::PLANNER_STATUS_GOAL_INVALID) << g_seen.status[3].reason();
  EXPECT_EQ(g_seen.status[4].status(), m::PLANNER_STATUS_GOAL_INVALID) << g_seen.status[4].reason();
  EXPECT_EQ(g_seen.status[5].status(), m::PLANNER_STATUS_SOLVED) << g_seen.status[5].reason();
  EXPECT_GE(g_seen.status[1].map_version(), 1u);
  ASSERT_EQ(g_seen.trajectories.count(1), 1u);
  ASSERT_EQ(g_seen.trajectories.count(5), 1u);
  EXPECT_EQ(g_seen.trajectories.count(2), 0u);
  const HybridTrajectory over_wall = trajectory_from_msg(g_seen.trajectories[1]);
  const HybridTrajectory ground = trajectory_from_msg(g_seen.trajectories[5]);
  bool flies = false;
  for (auto mode : over_wall.segment_modes) flies = flies || mode == SegmentMode::kAir;
  EXPECT_TRUE(flies) << "the wall cannot be driven around";
  for (auto mode : ground.segment_modes) EXPECT_EQ(mode, SegmentMode::kGround);
  EXPECT_LT((over_wall.spline.position(over_wall.spline.duration_s()) - Eigen::Vector3d(9, 0, 0)).norm(), 0.3);
}

}  // namespace
}  // namespace hyfcq
