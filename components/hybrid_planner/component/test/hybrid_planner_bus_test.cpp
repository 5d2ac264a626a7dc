// Bus tests of the hybrid_planner component in a lockstep Container: with the real mapper
// (scene 1), valid requests give a trajectory and bad ones a status with the reason; with a
// scripted map, an obstacle that appears on the current trajectory makes the planner re-plan.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <vector>

#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/map/occupancy_map.hpp"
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

// ---- Re-plan when the map changes -------------------------------------------------------

/// The box that appears across the straight ground route from (0, 0) to (6, 0) [m].
constexpr double kBoxMinX = 3.0, kBoxMaxX = 3.3, kBoxHalfWidthY = 1.0, kBoxTopZ = 0.6;
constexpr double kBoxAppearsS = 2.0;  ///< when the scripted map first holds it [s]

struct Replan {
  std::vector<std::pair<int64_t, m::Trajectory>> trajectories;  ///< (receive time, message)
  std::vector<m::PlannerStatus> statuses;
};
Replan g_replan;

/// An OccupancyMap message of an empty 14 x 10 x 4 m region, or of that region with the box.
m::OccupancyMap scripted_map(uint64_t version, bool with_box, int64_t stamp_ns) {
  map::OccupancyMap occupancy;
  if (with_box) {
    map::PointList box;
    for (double x = kBoxMinX; x <= kBoxMaxX + 1e-9; x += 0.05) {
      for (double y = -kBoxHalfWidthY; y <= kBoxHalfWidthY + 1e-9; y += 0.05) {
        for (double z = 0.0; z <= kBoxTopZ + 1e-9; z += 0.05) {
          box.push_back(Eigen::Vector3d(x, y, z).cast<float>());
        }
      }
    }
    occupancy.insert_obstacles(box);
  }
  m::OccupancyMap msg;
  msg.header(make_header(stamp_ns, static_cast<uint32_t>(version), "world"));
  msg.version(version);
  msg.resolution_m(occupancy.resolution_m());
  msg.bounds_min_m(to_msg(Eigen::Vector3d(-2.0, -5.0, 0.0)));
  msg.bounds_max_m(to_msg(Eigen::Vector3d(12.0, 5.0, 4.0)));
  msg.occupied_leaf_count(static_cast<uint32_t>(occupancy.occupied_leaf_count()));
  msg.octomap_binary(occupancy.serialize());
  return msg;
}

/// Publishes the empty map at 2 Hz until kBoxAppearsS, then the map with the box; sends one
/// ground plan request (0, 0) -> (6, 0) at 0.6 s and records every answer.
class ReplanScript final : public testing::BusComponent {
 public:
  explicit ReplanScript(rt::Node& node) : BusComponent(node) {
    advertise(rt::topics::kMap, rt::topics::kPlanRequest);
    subscribe(rt::topics::kTrajectory,
              [this](const m::Trajectory& t) { g_replan.trajectories.emplace_back(now_ns(), t); });
    subscribe(rt::topics::kPlannerStatus, [](const m::PlannerStatus& s) {
      if (s.request_id() != 0) g_replan.statuses.push_back(s);
    });
    every(100 * rt::kNsPerMs, [this] { tick(); });
  }

 private:
  void tick() {
    const double t_s = static_cast<double>(now_ns()) * 1e-9;
    const bool box = t_s >= kBoxAppearsS;
    if (ticks_++ % 5 == 0 || (box && !box_sent_)) {
      publish(rt::topics::kMap, scripted_map(box ? 2 : 1, box, now_ns()));
      box_sent_ = box_sent_ || box;
    }
    if (!request_sent_ && t_s >= 0.6) {
      m::PlanRequest r;
      r.request_id(7);
      r.start_position_m(to_msg(Eigen::Vector3d::Zero()));
      r.goal_position_m(to_msg(Eigen::Vector3d(6.0, 0.0, 0.0)));
      r.start_time_ns(now_ns());
      publish(rt::topics::kPlanRequest, r);
      request_sent_ = true;
    }
  }
  int ticks_{0};
  bool box_sent_{false};
  bool request_sent_{false};
};
HYFCQ_REGISTER_COMPONENT(ReplanScript, "test_replan_script")

/// Distance [m] from `p` to the box (0 inside).
double distance_to_box_m(const Eigen::Vector3d& p) {
  const Eigen::Vector3d lo(kBoxMinX, -kBoxHalfWidthY, 0.0), hi(kBoxMaxX, kBoxHalfWidthY, kBoxTopZ);
  return (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
}

TEST(HybridPlannerBus, ReplansWhenANewObstacleBlocksTheCurrentTrajectory) {
  rt::SystemConfig sys = rt::parse_system(YAML::Load(R"(
executor: lockstep
duration_s: 5.0
components:
  - {plugin: hybrid_planner, params: {robot_radius_m: 0.2, replan_check_period_s: 0.5},
     log_level: error}
  - {plugin: test_replan_script}
)"),
                                          "hybrid_planner_replan_test", ".");
  {
    rt::Container c(sys);
    c.run();
  }
  ASSERT_GE(g_replan.trajectories.size(), 2u) << "no second trajectory after the box appeared";
  const auto& [first_at_ns, first_msg] = g_replan.trajectories.front();
  const auto& [second_at_ns, second_msg] = g_replan.trajectories[1];
  EXPECT_LT(static_cast<double>(first_at_ns) * 1e-9, kBoxAppearsS);
  EXPECT_EQ(second_msg.request_id(), 7u) << "the re-plan answers the same request";
  EXPECT_GT(second_msg.trajectory_id(), first_msg.trajectory_id());
  // Sent when the map with the box arrived (the planner checks every new map at once).
  EXPECT_GE(static_cast<double>(second_at_ns) * 1e-9, kBoxAppearsS);
  EXPECT_LE(static_cast<double>(second_at_ns) * 1e-9, kBoxAppearsS + 0.3);

  const HybridTrajectory first = trajectory_from_msg(first_msg);
  const HybridTrajectory second = trajectory_from_msg(second_msg);
  // The first route was straight through where the box appears; the re-plan clears it.
  double first_min_m = 1e9, second_min_m = 1e9;
  for (double t = 0.0; t <= first.spline.duration_s(); t += 0.02) {
    first_min_m = std::min(first_min_m, distance_to_box_m(first.spline.position(t)));
  }
  for (double t = 0.0; t <= second.spline.duration_s(); t += 0.02) {
    second_min_m = std::min(second_min_m, distance_to_box_m(second.spline.position(t)));
  }
  EXPECT_LT(first_min_m, 0.2) << "the first route did not cross the box's place";
  EXPECT_GT(second_min_m, 0.1) << "the re-planned route hits the new box";
  const Eigen::Vector3d end = second.spline.position(second.spline.duration_s());
  EXPECT_LT((end - Eigen::Vector3d(6.0, 0.0, 0.0)).norm(), 0.3);
  // It starts on the old trajectory (0.2 s ahead of where the map changed), so tracking goes on.
  const double first_t_s = static_cast<double>(second.start_time_ns - first.start_time_ns) * 1e-9;
  EXPECT_LT((second.spline.position(0.0) - first.spline.position(first_t_s)).norm(), 0.05);
}

}  // namespace
}  // namespace hyfcq
