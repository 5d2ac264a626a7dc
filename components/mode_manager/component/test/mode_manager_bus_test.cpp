// Bus tests of the mode_manager component: the real plugin composed in a lockstep Container with
// scripted test components (a fake planner answering PlanRequests, a fake vehicle whose odometry
// follows the active setpoint perfectly, a fake morphing mechanism) and a recorder. CTest runs it
// inside a private network namespace.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "hyfcq/common/bspline.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/map/occupancy_map.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/topics/topics.hpp"
#include "support/bus_component.hpp"

namespace hyfcq::mode_manager {
namespace {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;

constexpr int64_t kMs = rt::kNsPerMs;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kZThresholdM = 0.2;

// ---- scripted world (the lockstep executor runs on the test thread: no locks needed, except in
// the multi-container liveliness test, which only uses the atomics below)

struct VehicleScript {
  bool publish_odometry{true};
  bool nan_odometry{false};
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  double yaw_rad{0.0};
  uint8_t tracker{0};
  std::optional<m::GroundSetpoint> ground;
  std::optional<m::AerialSetpoint> aerial;
  std::optional<m::Goal> goal_to_send;
};
VehicleScript g_vehicle;

enum class PlannerMode {
  kHybrid,
  kSilent,
  kTwoControlPoints,
  kStartInThePast,
  kFail,         ///< answers every request with a failure (PLANNER_STATUS_GOAL_INVALID)
  kForwardOnly,  ///< fails for a goal behind the start heading within 1 m (like the real one)
};

struct PlannerScript {
  PlannerMode mode{PlannerMode::kHybrid};
  double speed_mps{0.5};
  std::vector<m::PlanRequest> requests;
  uint32_t trajectories_sent{0};
};
PlannerScript g_planner;

struct MorphScript {
  uint8_t state{m::MORPH_STATE_CRAWL};
  uint8_t target{m::MORPH_TARGET_CRAWL};
  int64_t morph_started_ns{-1};
  double morph_duration_s{0.4};
  int refuse_commands{0};  ///< the first this many commands are refused (bridge: "airborne")
  std::vector<m::MorphCommand> commands;
};
MorphScript g_morph;

struct Recorded {
  std::vector<m::MissionStatus> statuses;
  std::vector<m::GroundSetpoint> ground;
  std::vector<m::AerialSetpoint> aerial;
  std::vector<uint8_t> trackers;
};
Recorded g_recorded;

/// For the multi-container test (written by the lockstep thread, read by the test thread).
std::atomic<bool> g_planner_lost_hold{false};
std::atomic<bool> g_planning_seen{false};
std::mutex g_reason_mutex;
std::string g_last_reason;

void reset_world() {
  g_vehicle = VehicleScript{};
  g_planner = PlannerScript{};
  g_morph = MorphScript{};
  g_recorded = Recorded{};
  g_planner_lost_hold = false;
  g_planning_seen = false;
}

// ---- test components

/// Odometry at 100 Hz that follows the active tracker's setpoint exactly; sends scripted goals.
class FakeVehicle final : public testing::BusComponent {
 public:
  explicit FakeVehicle(rt::Node& node) : BusComponent(node) {
    advertise(rt::topics::kOdometry, rt::topics::kGoal);
    subscribe(rt::topics::kGroundSetpoint,
              [](const m::GroundSetpoint& s) { g_vehicle.ground = s; });
    subscribe(rt::topics::kAerialSetpoint,
              [](const m::AerialSetpoint& s) { g_vehicle.aerial = s; });
    subscribe(rt::topics::kActiveTracker,
              [](const m::ActiveTracker& a) { g_vehicle.tracker = a.tracker(); });
    every(10 * kMs, [this] { tick(); });
  }

 private:
  void tick() {
    VehicleScript& v = g_vehicle;
    if (v.tracker == m::TRACKER_GROUND && v.ground) {
      v.position_m = to_eigen(v.ground->position_m());
      v.velocity_mps = v.ground->hold() ? Eigen::Vector3d::Zero() : to_eigen(v.ground->velocity_mps());
      v.yaw_rad = v.ground->yaw_rad();
    } else if (v.tracker == m::TRACKER_AERIAL && v.aerial) {
      v.position_m = to_eigen(v.aerial->position_m());
      v.velocity_mps = v.aerial->hold() ? Eigen::Vector3d::Zero() : to_eigen(v.aerial->velocity_mps());
      v.yaw_rad = v.aerial->yaw_rad();
      if (v.position_m.z() < 0.0) {  // the ground stops a descent
        v.position_m.z() = 0.0;
        v.velocity_mps.z() = 0.0;
      }
    } else {
      v.velocity_mps.setZero();
    }
    if (v.goal_to_send) {
      m::Goal g = *v.goal_to_send;
      g.header().stamp_ns(now_ns());
      publish(rt::topics::kGoal, g);
      v.goal_to_send.reset();
    }
    if (!v.publish_odometry) return;
    m::Odometry o;
    o.header().stamp_ns(now_ns());
    o.header().frame_id("world");
    o.position_m(to_msg(v.position_m));
    if (v.nan_odometry) o.position_m().x(kNaN);
    o.velocity_mps(to_msg(v.velocity_mps));
    o.orientation(to_msg(Eigen::Quaterniond(Eigen::AngleAxisd(v.yaw_rad, Eigen::Vector3d::UnitZ()))));
    publish(rt::topics::kOdometry, o);
  }
};
HYFCQ_REGISTER_COMPONENT(FakeVehicle, "test_mm_vehicle")

/// Morph state at 50 Hz; a MorphCommand starts a morph that ends after morph_duration_s.
class FakeMorph final : public testing::BusComponent {
 public:
  explicit FakeMorph(rt::Node& node) : BusComponent(node) {
    advertise(rt::topics::kMorphState);
    subscribe(rt::topics::kMorphCommand, [this](const m::MorphCommand& c) {
      g_morph.commands.push_back(c);
      if (g_morph.refuse_commands > 0) {
        --g_morph.refuse_commands;
        return;
      }
      g_morph.target = c.target();
      g_morph.state = m::MORPH_STATE_MORPHING;
      g_morph.morph_started_ns = now_ns();
    });
    every(20 * kMs, [this] { tick(); });
  }

 private:
  void tick() {
    MorphScript& s = g_morph;
    const double elapsed_s = static_cast<double>(now_ns() - s.morph_started_ns) / 1e9;
    if (s.state == m::MORPH_STATE_MORPHING && elapsed_s >= s.morph_duration_s) {
      s.state = s.target == m::MORPH_TARGET_FLY ? m::MORPH_STATE_FLY : m::MORPH_STATE_CRAWL;
    }
    m::MorphState msg;
    msg.header().stamp_ns(now_ns());
    msg.state(s.state);
    msg.target(s.target);
    msg.progress(s.state == m::MORPH_STATE_MORPHING ? std::min(1.0, elapsed_s / s.morph_duration_s) : 0.0);
    publish(rt::topics::kMorphState, msg);
  }
};
HYFCQ_REGISTER_COMPONENT(FakeMorph, "test_mm_morph")

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

/// Rest-to-rest trajectory from start to goal (UniformBspline::fit through sampled points). From
/// the ground to a goal in the air: crawl the first 40 %, then climb (an air segment).
HybridTrajectory plan_trajectory(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                                 int64_t start_time_ns, double speed_mps) {
  constexpr double kDt = 0.1;
  const double distance = (goal - start).norm();
  const double duration_s = std::max(1.0, 1.5 * distance / speed_mps);
  const int n = static_cast<int>(std::ceil(duration_s / kDt)) + 1;
  const bool climb = start.z() < kZThresholdM && goal.z() >= kZThresholdM;
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < n; ++k) {
    const double tau = static_cast<double>(k) / (n - 1);
    Eigen::Vector3d p = start + smoothstep(tau) * (goal - start);
    if (climb) p.z() = start.z() + smoothstep((tau - 0.4) / 0.3) * (goal.z() - start.z());
    points.push_back(p);
  }
  HybridTrajectory t;
  t.start_time_ns = start_time_ns;
  t.z_threshold_m = kZThresholdM;
  t.spline = UniformBspline::fit(points, kDt, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                 Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  t.classify_segments();
  return t;
}

/// Answers every PlanRequest at once (PlannerStatus + Trajectory), as g_planner.mode says.
class FakePlanner final : public testing::BusComponent {
  static bool goal_behind(const m::PlanRequest& r) {
    const Eigen::Vector3d d = to_eigen(r.goal_position_m()) - to_eigen(r.start_position_m());
    const double forward = std::cos(r.start_yaw_rad()) * d.x() + std::sin(r.start_yaw_rad()) * d.y();
    return forward < 0.0 && d.head<2>().norm() < 1.0;
  }

 public:
  explicit FakePlanner(rt::Node& node) : BusComponent(node) {
    advertise(rt::topics::kPlannerStatus, rt::topics::kTrajectory);
    subscribe(rt::topics::kPlanRequest, [this](const m::PlanRequest& r) { answer(r); });
  }

 private:
  void answer(const m::PlanRequest& r) {
    g_planner.requests.push_back(r);
    if (g_planner.mode == PlannerMode::kSilent) return;
    if (g_planner.mode == PlannerMode::kFail || (g_planner.mode == PlannerMode::kForwardOnly &&
                                                  goal_behind(r))) {
      publish_status(r.request_id(), m::PLANNER_STATUS_GOAL_INVALID,
                     "goal_invalid: goal within the robot radius of an obstacle");
      return;
    }
    m::Trajectory msg;
    if (g_planner.mode == PlannerMode::kTwoControlPoints) {
      msg.degree(3);
      msg.knot_span_s(0.1);
      msg.z_threshold_m(kZThresholdM);
      msg.control_points_m().push_back(r.start_position_m());
      msg.control_points_m().push_back(r.goal_position_m());
      msg.start_time_ns(r.start_time_ns());
    } else {
      int64_t start_ns = r.start_time_ns();
      if (g_planner.mode == PlannerMode::kStartInThePast) start_ns -= 30'000 * kMs;
      msg = trajectory_to_msg(plan_trajectory(to_eigen(r.start_position_m()),
                                              to_eigen(r.goal_position_m()), start_ns,
                                              g_planner.speed_mps));
    }
    msg.header().stamp_ns(now_ns());
    msg.request_id(r.request_id());
    msg.trajectory_id(++g_planner.trajectories_sent);
    msg.goal_position_m(r.goal_position_m());
    publish_status(r.request_id(), m::PLANNER_STATUS_SOLVED, "solved");
    publish(rt::topics::kTrajectory, msg);
  }

  void publish_status(uint32_t request_id, uint8_t code, const std::string& reason) {
    m::PlannerStatus status;
    status.header().stamp_ns(now_ns());
    status.request_id(request_id);
    status.status(code);
    status.reason(reason);
    publish(rt::topics::kPlannerStatus, status);
  }
};
HYFCQ_REGISTER_COMPONENT(FakePlanner, "test_mm_planner")

/// Records the mode manager's outputs.
class Recorder final : public testing::BusComponent {
 public:
  explicit Recorder(rt::Node& node) : BusComponent(node) {
    subscribe(rt::topics::kMissionStatus,
              [](const m::MissionStatus& s) { g_recorded.statuses.push_back(s); });
    subscribe(rt::topics::kGroundSetpoint,
              [](const m::GroundSetpoint& s) { g_recorded.ground.push_back(s); });
    subscribe(rt::topics::kAerialSetpoint,
              [](const m::AerialSetpoint& s) { g_recorded.aerial.push_back(s); });
    subscribe(rt::topics::kActiveTracker,
              [](const m::ActiveTracker& a) { g_recorded.trackers.push_back(a.tracker()); });
  }
};
HYFCQ_REGISTER_COMPONENT(Recorder, "test_mm_recorder")

/// Watches mission_status for the multi-container test (thread-safe flags only).
class StatusWatcher final : public testing::BusComponent {
 public:
  explicit StatusWatcher(rt::Node& node) : BusComponent(node) {
    subscribe(rt::topics::kMissionStatus, [](const m::MissionStatus& s) {
      if (s.state_name() == "PLANNING") g_planning_seen = true;
      if (s.state_name() == "HOLD" && s.reason().find("planner lost") != std::string::npos) {
        g_planner_lost_hold = true;
      }
      std::lock_guard<std::mutex> lock(g_reason_mutex);
      g_last_reason = s.state_name() + ": " + s.reason();
    });
  }
};
HYFCQ_REGISTER_COMPONENT(StatusWatcher, "test_mm_status_watcher")

/// Publishes one OccupancyMap (a 0.4 m cube of obstacle around (2, 0, 0.2)) at start.
class FakeMapper final : public testing::BusComponent {
 public:
  explicit FakeMapper(rt::Node& node) : BusComponent(node) {
    advertise(rt::topics::kMap);
    map::OccupancyMap grid;
    map::PointList obstacle;
    for (double x = 1.8; x <= 2.2; x += 0.05) {
      for (double y = -0.2; y <= 0.2; y += 0.05) {
        for (double z = 0.0; z <= 0.4; z += 0.05) obstacle.emplace_back(x, y, z);
      }
    }
    grid.insert_obstacles(obstacle);
    const std::vector<uint8_t> bytes = grid.serialize();
    m::OccupancyMap msg;
    msg.version(grid.version());
    msg.resolution_m(grid.resolution_m());
    msg.bounds_min_m(to_msg(Eigen::Vector3d(-5.0, -5.0, -0.5)));
    msg.bounds_max_m(to_msg(Eigen::Vector3d(5.0, 5.0, 3.0)));
    msg.occupied_leaf_count(static_cast<uint32_t>(grid.occupied_leaf_count()));
    msg.octomap_binary().assign(bytes.begin(), bytes.end());
    publish(rt::topics::kMap, msg);
  }
};
HYFCQ_REGISTER_COMPONENT(FakeMapper, "test_mm_mapper")

// ---- helpers

/// The lockstep system of the tests: the fakes around the real mode manager (given
/// `mode_manager_params`), with the top-level keys `extra`; `with_map`: the fake mapper first.
std::unique_ptr<rt::Container> make_lockstep_container(const std::string& mode_manager_params,
                                                       const std::string& extra, bool with_map) {
  const std::string mapper = with_map ? "  - {name: mapper, plugin: test_mm_mapper}\n" : "";
  return std::make_unique<rt::Container>(rt::parse_system(YAML::Load(R"(
executor: lockstep
)" + extra + R"(
components:
)" + mapper + R"(  - {name: vehicle, plugin: test_mm_vehicle}
  - {name: morph, plugin: test_mm_morph}
  - {name: planner, plugin: test_mm_planner}
  - {name: mode_manager, plugin: mode_manager, params: )" + mode_manager_params + R"(}
  - {name: recorder, plugin: test_mm_recorder}
)"),
                                                          "mode_manager_bus_test", "."));
}

std::unique_ptr<rt::Container> make_container(const std::string& mode_manager_params = "{}",
                                              const std::string& extra = "") {
  return make_lockstep_container(mode_manager_params, extra, false);
}

std::unique_ptr<rt::Container> make_container_with_map(const std::string& mode_manager_params = "{}") {
  return make_lockstep_container(mode_manager_params, "", true);
}

void run_until_s(rt::Container& c, double t_s) {
  ASSERT_TRUE(c.lockstep()->run_until(static_cast<int64_t>(std::llround(t_s * 1e9))));
}

void send_goal(const Eigen::Vector3d& p, uint32_t id = 7) {
  m::Goal g;
  g.goal_id(id);
  g.position_m(to_msg(p));
  g_vehicle.goal_to_send = g;
}

/// A container of make_container(mode_manager_params), run to 0.2 s, then sent `goal` (id 7).
std::unique_ptr<rt::Container> started_with_goal(const Eigen::Vector3d& goal,
                                                 const std::string& mode_manager_params = "{}") {
  auto c = make_container(mode_manager_params);
  run_until_s(*c, 0.2);
  send_goal(goal);
  return c;
}

const m::MissionStatus& last_status() {
  static const m::MissionStatus kEmpty;
  return g_recorded.statuses.empty() ? kEmpty : g_recorded.statuses.back();
}

/// The state names of the recorded statuses, consecutive duplicates removed.
std::vector<std::string> state_sequence() {
  std::vector<std::string> out;
  for (const auto& s : g_recorded.statuses) {
    if (out.empty() || out.back() != s.state_name()) out.push_back(s.state_name());
  }
  return out;
}

/// True if `expected` appears in `seq` in this order (not necessarily adjacent).
bool contains_in_order(const std::vector<std::string>& seq, const std::vector<std::string>& expected) {
  size_t i = 0;
  for (const auto& s : seq) {
    if (i < expected.size() && s == expected[i]) ++i;
  }
  return i == expected.size();
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : " ") + s;
  return out;
}

bool seen_state(const std::string& state) {
  const auto seq = state_sequence();
  return std::find(seq.begin(), seq.end(), state) != seq.end();
}

// ---- tests

TEST(ModeManagerBus, GoalIsPlannedTrackedOnTheGroundAndReached) {
  reset_world();
  auto c = make_container();
  run_until_s(*c, 0.2);
  EXPECT_EQ(last_status().state_name(), "IDLE");
  const Eigen::Vector3d goal(2.0, 1.0, 0.0);
  send_goal(goal, 42);
  run_until_s(*c, 15.0);

  // One plan request with the start state, goal and a start time.
  ASSERT_EQ(g_planner.requests.size(), 1u);
  const m::PlanRequest& r = g_planner.requests.front();
  EXPECT_GT(r.request_id(), 0u);
  EXPECT_NEAR(r.start_position_m().x(), 0.0, 1e-9);
  EXPECT_NEAR(r.start_position_m().y(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(r.goal_position_m().x(), goal.x());
  EXPECT_DOUBLE_EQ(r.goal_position_m().y(), goal.y());
  EXPECT_EQ(r.start_time_ns(), r.header().stamp_ns());
  EXPECT_GT(r.start_time_ns(), 200 * kMs);

  const auto seq = state_sequence();
  EXPECT_TRUE(contains_in_order(seq, {"IDLE", "PLANNING", "CRAWL_TRACKING", "GOAL_REACHED"}))
      << join(seq);
  EXPECT_FALSE(seen_state("HOLD")) << join(seq);
  const m::MissionStatus& s = last_status();
  EXPECT_EQ(s.state_name(), "GOAL_REACHED");
  EXPECT_EQ(s.state(), m::MISSION_STATE_GOAL_REACHED) << "the code and the name agree";
  EXPECT_EQ(s.goal_id(), 42u);
  EXPECT_TRUE(s.has_goal());
  EXPECT_DOUBLE_EQ(s.goal_m().x(), goal.x());
  EXPECT_LT(s.distance_to_goal_m(), 0.15);
  EXPECT_EQ(s.last_transition(), "CRAWL_TRACKING -> GOAL_REACHED");
  EXPECT_EQ(s.reason(), "goal within tolerance");
  EXPECT_EQ(s.transitions(), 3u);  // IDLE->PLANNING->CRAWL_TRACKING->GOAL_REACHED
  EXPECT_EQ(s.rejected_inputs(), 0u);
  EXPECT_EQ(s.active_tracker(), m::TRACKER_GROUND);

  // Ground setpoints only: moving ones while tracking, hold ones at the goal.
  EXPECT_TRUE(g_recorded.aerial.empty());
  ASSERT_FALSE(g_recorded.ground.empty());
  const auto moving = std::count_if(g_recorded.ground.begin(), g_recorded.ground.end(),
                                    [](const m::GroundSetpoint& sp) { return !sp.hold(); });
  EXPECT_GT(moving, 100);  // the trajectory lasts several seconds at 50 Hz
  EXPECT_TRUE(g_recorded.ground.back().hold());
  for (const auto& sp : g_recorded.ground) {
    EXPECT_TRUE(std::isfinite(sp.position_m().x()) && std::isfinite(sp.yaw_rad()));
  }
  // The tracking error stayed small (the fake vehicle follows the setpoint).
  for (const auto& st : g_recorded.statuses) EXPECT_LT(st.tracking_error_m(), 0.1);
  // Active tracker: on change (ground) and periodically.
  ASSERT_FALSE(g_recorded.trackers.empty());
  EXPECT_EQ(g_recorded.trackers.back(), m::TRACKER_GROUND);
  EXPECT_GT(g_recorded.trackers.size(), 20u);  // 2 Hz for 15 s
  EXPECT_TRUE(g_morph.commands.empty());
}

TEST(ModeManagerBus, ShippedConfigLoadsAndExitOnGoalReachedStopsTheContainer) {
  reset_world();
  // The shipped parameter file loads (unknown keys or bad ranges would throw).
  if (const char* source_dir = std::getenv("HYFCQ_SOURCE_DIR")) {
    EXPECT_NO_THROW(make_container(std::string(source_dir) + "/config/mode_manager.yaml"));
  }
  auto c = make_container("{exit_on_goal_reached: true}", "duration_s: 60");
  send_goal(Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(c->run(), 0);
  EXPECT_LT(c->lockstep()->now_ns(), 60'000 * kMs);  // stopped by the goal, not the duration
  EXPECT_EQ(last_status().state_name(), "GOAL_REACHED");
}

TEST(ModeManagerBus, MissionTimeoutStopsTheContainerWithCode3) {
  reset_world();
  g_planner.mode = PlannerMode::kSilent;
  auto c = make_container("{mission_timeout_s: 3.0}", "duration_s: 60");
  send_goal(Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(c->run(), 3);
  EXPECT_LT(c->lockstep()->now_ns(), 60'000 * kMs);
  EXPECT_NE(last_status().state_name(), "GOAL_REACHED");
}

TEST(ModeManagerBus, NonFiniteGoalIsRefusedWithAReason) {
  reset_world();
  auto c = started_with_goal(Eigen::Vector3d(kNaN, 1.0, 0.0));
  run_until_s(*c, 1.0);
  EXPECT_TRUE(g_planner.requests.empty());
  const m::MissionStatus& s = last_status();
  EXPECT_EQ(s.state_name(), "IDLE");
  EXPECT_FALSE(s.has_goal());
  EXPECT_NE(s.reason().find("goal refused"), std::string::npos) << s.reason();
  EXPECT_NE(s.reason().find("non-finite"), std::string::npos) << s.reason();
  EXPECT_EQ(s.rejected_inputs(), 1u);

  // Goals outside the mission bounds are refused too; a valid goal afterwards is planned.
  send_goal(Eigen::Vector3d(500.0, 0.0, 0.0));
  run_until_s(*c, 1.5);
  EXPECT_NE(last_status().reason().find("outside the mission bounds"), std::string::npos)
      << last_status().reason();
  EXPECT_EQ(last_status().rejected_inputs(), 2u);
  send_goal(Eigen::Vector3d(1.0, 0.0, 0.0));
  run_until_s(*c, 2.0);
  EXPECT_EQ(g_planner.requests.size(), 1u);
  EXPECT_TRUE(seen_state("CRAWL_TRACKING")) << join(state_sequence());
}

TEST(ModeManagerBus, GoalsInAnObstacleOrOutsideTheMapAreRefused) {
  reset_world();
  auto c = make_container_with_map();
  run_until_s(*c, 0.2);
  send_goal(Eigen::Vector3d(2.0, 0.0, 0.2));  // inside the obstacle cube
  run_until_s(*c, 0.5);
  EXPECT_NE(last_status().reason().find("inside an obstacle"), std::string::npos)
      << last_status().reason();
  send_goal(Eigen::Vector3d(8.0, 0.0, 0.0));  // inside the mission bounds, outside the map
  run_until_s(*c, 0.8);
  EXPECT_NE(last_status().reason().find("outside the map bounds"), std::string::npos)
      << last_status().reason();
  EXPECT_EQ(last_status().rejected_inputs(), 2u);
  EXPECT_TRUE(g_planner.requests.empty());
  EXPECT_EQ(last_status().state_name(), "IDLE");
  send_goal(Eigen::Vector3d(3.0, 1.0, 0.0));  // free
  run_until_s(*c, 1.0);
  EXPECT_EQ(g_planner.requests.size(), 1u);
}

TEST(ModeManagerBus, NonFiniteOdometryIsRefusedAndCounted) {
  reset_world();
  auto c = make_container();
  run_until_s(*c, 0.5);
  g_vehicle.nan_odometry = true;
  run_until_s(*c, 1.0);
  const m::MissionStatus& s = last_status();
  EXPECT_NE(s.reason().find("odometry refused: non-finite"), std::string::npos) << s.reason();
  EXPECT_GE(s.rejected_inputs(), 40u);  // 100 Hz for 0.5 s
  // With only garbage odometry a goal cannot be accepted (no fresh odometry).
  send_goal(Eigen::Vector3d(1.0, 0.0, 0.0));
  run_until_s(*c, 2.0);
  EXPECT_TRUE(g_planner.requests.empty());
  EXPECT_NE(last_status().reason().find("no fresh odometry"), std::string::npos)
      << last_status().reason();
}

TEST(ModeManagerBus, StaleOdometryHoldsAndRecovers) {
  reset_world();
  g_planner.speed_mps = 0.2;  // a long trajectory
  auto c = started_with_goal(Eigen::Vector3d(3.0, 0.0, 0.0));
  run_until_s(*c, 3.0);
  ASSERT_EQ(last_status().state_name(), "CRAWL_TRACKING") << join(state_sequence());

  g_vehicle.publish_odometry = false;
  run_until_s(*c, 4.0);
  const m::MissionStatus& s = last_status();
  EXPECT_EQ(s.state_name(), "HOLD");
  EXPECT_EQ(s.last_transition(), "CRAWL_TRACKING -> HOLD");
  EXPECT_NE(s.reason().find("odometry stale"), std::string::npos) << s.reason();
  ASSERT_FALSE(g_recorded.ground.empty());
  EXPECT_TRUE(g_recorded.ground.back().hold());
  EXPECT_DOUBLE_EQ(g_recorded.ground.back().velocity_mps().x(), 0.0);

  // Fresh odometry again: REPLAN (a second request from the held position), then the goal.
  g_vehicle.publish_odometry = true;
  run_until_s(*c, 40.0);
  EXPECT_EQ(g_planner.requests.size(), 2u);
  EXPECT_TRUE(contains_in_order(state_sequence(), {"CRAWL_TRACKING", "HOLD", "REPLAN",
                                                   "CRAWL_TRACKING", "GOAL_REACHED"}))
      << join(state_sequence());
}

TEST(ModeManagerBus, TrajectoryWithTwoControlPointsIsRefused) {
  reset_world();
  g_planner.mode = PlannerMode::kTwoControlPoints;
  auto c = started_with_goal(Eigen::Vector3d(1.0, 0.0, 0.0), "{max_plan_retries: 2}");
  run_until_s(*c, 0.35);
  // Refused at the boundary with the converter's reason; the FSM retries.
  bool refusal_seen = false;
  for (const auto& s : g_recorded.statuses) {
    if (s.reason().find("2 control points") != std::string::npos) refusal_seen = true;
  }
  EXPECT_TRUE(refusal_seen);
  run_until_s(*c, 3.0);
  EXPECT_EQ(g_planner.requests.size(), 3u);  // first + 2 retries
  const m::MissionStatus& s = last_status();
  EXPECT_EQ(s.state_name(), "HOLD");
  EXPECT_NE(s.reason().find("2 control points"), std::string::npos) << s.reason();
  EXPECT_GE(s.rejected_inputs(), 3u);
  EXPECT_FALSE(seen_state("CRAWL_TRACKING"));
  // Holding on the ground.
  ASSERT_FALSE(g_recorded.ground.empty());
  EXPECT_TRUE(g_recorded.ground.back().hold());
}

TEST(ModeManagerBus, TrajectoryStartingFarInThePastIsRefused) {
  reset_world();
  g_planner.mode = PlannerMode::kStartInThePast;
  auto c = started_with_goal(Eigen::Vector3d(1.0, 0.0, 0.0), "{trajectory_start_tolerance_s: 5.0}");
  run_until_s(*c, 3.0);
  const m::MissionStatus& s = last_status();
  EXPECT_EQ(s.state_name(), "HOLD");
  EXPECT_NE(s.reason().find("in the past"), std::string::npos) << s.reason();
  EXPECT_FALSE(seen_state("CRAWL_TRACKING"));
}

TEST(ModeManagerBus, AirSegmentMorphsTakesOffAndFliesToTheGoal) {
  reset_world();
  auto c = make_container();
  run_until_s(*c, 0.2);
  const Eigen::Vector3d goal(3.0, 0.0, 1.0);
  send_goal(goal);
  run_until_s(*c, 40.0);

  const auto seq = state_sequence();
  EXPECT_TRUE(contains_in_order(seq, {"PLANNING", "CRAWL_TRACKING", "STOP_FOR_TAKEOFF",
                                      "CRAWL_TO_FLY", "TAKEOFF", "HOVER", "REPLAN",
                                      "FLY_TRACKING", "GOAL_REACHED"}))
      << join(seq);
  // Exactly one morph command, to FLY.
  ASSERT_EQ(g_morph.commands.size(), 1u);
  EXPECT_EQ(g_morph.commands.front().target(), 1);
  // The junction stopped tracking on the ground: the robot was below the threshold when it
  // morphed; the second plan started in the air.
  ASSERT_EQ(g_planner.requests.size(), 2u);
  EXPECT_LT(g_planner.requests[0].start_position_m().z(), kZThresholdM);
  EXPECT_GT(g_planner.requests[1].start_position_m().z(), 0.8);
  EXPECT_FALSE(g_recorded.aerial.empty());
  EXPECT_EQ(last_status().state_name(), "GOAL_REACHED");
  EXPECT_EQ(last_status().active_tracker(), m::TRACKER_AERIAL);
  EXPECT_TRUE(g_recorded.aerial.back().hold());
  // Trackers: ground, none while morphing, then aerial.
  std::vector<std::string> trackers;
  for (uint8_t t : g_recorded.trackers) {
    const std::string name = std::to_string(t);
    if (trackers.empty() || trackers.back() != name) trackers.push_back(name);
  }
  EXPECT_TRUE(contains_in_order(trackers, {std::to_string(m::TRACKER_GROUND),
                                           std::to_string(m::TRACKER_NONE),
                                           std::to_string(m::TRACKER_AERIAL)}))
      << join(trackers);
}

TEST(ModeManagerBus, AirSegmentWithoutMorphFeedbackHoldsAfterTheMorphTimeout) {
  reset_world();
  g_morph.morph_duration_s = 1e9;  // never finishes
  auto c = started_with_goal(Eigen::Vector3d(3.0, 0.0, 1.0), "{morph_timeout_s: 2.0}");
  run_until_s(*c, 20.0);
  EXPECT_TRUE(contains_in_order(state_sequence(), {"CRAWL_TRACKING", "CRAWL_TO_FLY", "HOLD"}))
      << join(state_sequence());
  ASSERT_EQ(g_morph.commands.size(), 1u);
  EXPECT_EQ(g_morph.commands.front().target(), 1);
  EXPECT_NE(last_status().reason().find("morph to FLY"), std::string::npos)
      << last_status().reason();
}

// Issue 13 (wall seed 13, `nominal`): a morph command refused by the bridge (still "airborne"
// for its detector) is published again until the mechanism follows; no morph-timeout HOLD.
TEST(ModeManagerBus, RefusedMorphCommandIsPublishedAgainAndTheMissionGoesOn) {
  reset_world();
  g_morph.refuse_commands = 1;
  auto c = started_with_goal(Eigen::Vector3d(3.0, 0.0, 1.0));
  run_until_s(*c, 40.0);
  const auto seq = state_sequence();
  EXPECT_TRUE(contains_in_order(seq, {"CRAWL_TO_FLY", "TAKEOFF", "FLY_TRACKING", "GOAL_REACHED"}))
      << join(seq);
  EXPECT_EQ(std::count(seq.begin(), seq.end(), "HOLD"), 0) << join(seq);
  ASSERT_EQ(g_morph.commands.size(), 2u);  // refused, then repeated and followed
  EXPECT_EQ(g_morph.commands.back().target(), 1);
}

// ---- issue 13: turn-around; issue 20: every refused goal / planner failure in flight lands ----

/// Runs until the recorded state is `state` (or t_max_s); returns the time [s] or -1.
double run_until_state_s(rt::Container& c, const std::string& state, double t_max_s) {
  for (double t = c.lockstep()->now_ns() / 1e9; t < t_max_s; t += 0.1) {
    run_until_s(c, t + 0.1);
    if (last_status().state_name() == state) return c.lockstep()->now_ns() / 1e9;
  }
  return -1.0;
}

TEST(ModeManagerBus, GoalJustBehindTheCrawlerIsReachedWithATurnAroundLoop) {
  reset_world();
  g_planner.mode = PlannerMode::kForwardOnly;
  g_vehicle.position_m = {9.27, 0.0, 0.0};  // issue 13: touched down 0.27 m past the goal
  auto c = started_with_goal(Eigen::Vector3d(9.0, 0.0, 0.0));
  ASSERT_GT(run_until_state_s(*c, "GOAL_REACHED", 40.0), 0.0) << join(state_sequence());
  EXPECT_TRUE(contains_in_order(state_sequence(),
                                {"IDLE", "TURN_AROUND", "REPLAN", "CRAWL_TRACKING", "GOAL_REACHED"}))
      << join(state_sequence());
  EXPECT_FALSE(seen_state("HOLD"));
  // Only feasible plan requests: from a pose facing the goal.
  ASSERT_EQ(g_planner.requests.size(), 1u);
  const m::PlanRequest& r = g_planner.requests.front();
  const double bearing = std::atan2(r.goal_position_m().y() - r.start_position_m().y(),
                                    r.goal_position_m().x() - r.start_position_m().x());
  EXPECT_LT(std::abs(std::remainder(bearing - r.start_yaw_rad(), 2.0 * M_PI)), 0.1);
  // The loop was driven forward on the ground tracker: curvature ≤ 1/R (0.5 m).
  int moving = 0;
  for (size_t i = 1; i < g_recorded.ground.size(); ++i) {
    const m::GroundSetpoint& a = g_recorded.ground[i - 1];
    const m::GroundSetpoint& b = g_recorded.ground[i];
    const double step = std::hypot(b.position_m().x() - a.position_m().x(),
                                   b.position_m().y() - a.position_m().y());
    if (b.hold() || a.hold() || step < 1e-3) continue;
    ++moving;
    EXPECT_LE(std::abs(std::remainder(b.yaw_rad() - a.yaw_rad(), 2.0 * M_PI)) / step, 2.0 * 1.05);
  }
  EXPECT_GT(moving, 100);
  EXPECT_LT((g_vehicle.position_m - Eigen::Vector3d(9.0, 0.0, 0.0)).head<2>().norm(), 0.15);
}

TEST(ModeManagerBus, PlannerFailureInFlightLandsAndEndsInGoalFailed) {
  reset_world();
  auto c = started_with_goal(Eigen::Vector3d(3.0, 0.0, 1.0), "{air_hold_timeout_s: 10.0}");
  ASSERT_GT(run_until_state_s(*c, "FLY_TRACKING", 40.0), 0.0) << join(state_sequence());
  g_planner.mode = PlannerMode::kFail;
  send_goal(Eigen::Vector3d(3.0, 1.5, 1.0), 8);
  const double t_goal = c->lockstep()->now_ns() / 1e9;
  const double t_failed = run_until_state_s(*c, "GOAL_FAILED", t_goal + 40.0);
  ASSERT_GT(t_failed, 0.0) << join(state_sequence()) << ": " << last_status().reason();
  EXPECT_LT(t_failed - t_goal, 30.0);
  EXPECT_TRUE(contains_in_order(state_sequence(), {"FLY_TRACKING", "PLANNING", "HOLD", "LAND",
                                                   "FLY_TO_CRAWL", "GOAL_FAILED"}))
      << join(state_sequence());
  const m::MissionStatus& s = last_status();
  EXPECT_NE(s.reason().find("landed safely"), std::string::npos) << s.reason();
  EXPECT_NE(s.reason().find("goal_invalid"), std::string::npos) << s.reason();
  EXPECT_NE(s.reason().find("HOLD in the air for 10.00 s"), std::string::npos) << s.reason();
  EXPECT_NEAR(g_vehicle.position_m.z(), 0.0, 1e-9);
  ASSERT_EQ(g_morph.commands.size(), 2u);  // FLY, then CRAWL after the touchdown
  EXPECT_EQ(g_morph.commands.back().target(), 0);
  EXPECT_EQ(s.active_tracker(), m::TRACKER_GROUND);
  ASSERT_FALSE(g_recorded.ground.empty());
  EXPECT_TRUE(g_recorded.ground.back().hold());
}

TEST(ModeManagerBus, GoalNextToAnObstacleRefusedInFlightLandsSafely) {
  reset_world();
  // The map's cube spans x 1.8 .. 2.2, y -0.2 .. 0.2, z 0 .. 0.4; the default clearance 0.25 m.
  auto c = make_container_with_map();
  run_until_s(*c, 0.2);
  send_goal(Eigen::Vector3d(3.0, 1.0, 1.0));
  ASSERT_GT(run_until_state_s(*c, "FLY_TRACKING", 40.0), 0.0) << join(state_sequence());
  const size_t requests = g_planner.requests.size();
  send_goal(Eigen::Vector3d(2.25, 0.0, 0.2), 8);  // 5 cm from the cube
  const double t_goal = c->lockstep()->now_ns() / 1e9;
  run_until_s(*c, t_goal + 0.5);
  EXPECT_EQ(last_status().state_name(), "HOLD");
  EXPECT_NE(last_status().reason().find("goal refused: (2.25, 0.00, 0.20)"), std::string::npos)
      << last_status().reason();
  EXPECT_EQ(g_planner.requests.size(), requests);  // never planned
  const double t_failed = run_until_state_s(*c, "GOAL_FAILED", t_goal + 40.0);
  ASSERT_GT(t_failed, 0.0) << join(state_sequence()) << ": " << last_status().reason();
  EXPECT_LT(t_failed - t_goal, 30.0);
  EXPECT_NE(last_status().reason().find("goal refused"), std::string::npos)
      << last_status().reason();
  EXPECT_NEAR(g_vehicle.position_m.z(), 0.0, 1e-9);
}

TEST(ModeManagerBus, ReasonNamesTheLatestRefusedGoalNotAnOlderOne) {
  reset_world();
  auto c = make_container_with_map();
  run_until_s(*c, 0.2);
  struct Case {
    Eigen::Vector3d goal;
    std::string expected;
  };
  const std::vector<Case> cases{
      {{2.0, 0.0, 0.2}, "goal refused: (2.00, 0.00, 0.20) is inside an obstacle"},
      {{8.0, 0.0, 0.0}, "goal refused: (8.00, 0.00, 0.00) is outside the map bounds"},
      {{2.1, 0.1, 0.1}, "goal refused: (2.10, 0.10, 0.10) is inside an obstacle"},
      {{9.0, 1.0, 0.0}, "goal refused: (9.00, 1.00, 0.00) is outside the map bounds"},
      {{1e308, 0.0, 0.0}, "goal refused: (1e+308, 0.00, 0.00) is outside the map bounds"}};
  std::vector<std::string> older;
  double t = 0.2;
  uint32_t id = 20;
  for (const Case& k : cases) {
    send_goal(k.goal, ++id);
    t += 0.3;
    run_until_s(*c, t);
    const std::string reason = last_status().reason();
    EXPECT_EQ(reason.rfind(k.expected, 0), 0u) << reason;
    for (const std::string& o : older) EXPECT_EQ(reason.find(o), std::string::npos) << reason;
    older.push_back(k.expected.substr(14, 18));  // the coordinates of this goal
  }
  EXPECT_EQ(last_status().rejected_inputs(), cases.size());
  EXPECT_LT(last_status().reason().size(), 200u);
}

bool wait_for(const std::function<bool()>& condition, int timeout_ms) {
  for (int waited = 0; waited < timeout_ms; waited += 10) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

/// A planner in another participant that publishes planner_status heartbeats and never answers.
class HeartbeatPlanner final : public testing::BusComponent {
 public:
  explicit HeartbeatPlanner(rt::Node& node) : BusComponent(node) {
    advertise(rt::topics::kPlannerStatus);
    every(100 * kMs, [this] {
      m::PlannerStatus s;
      s.header().stamp_ns(now_ns());
      s.reason("heartbeat");
      publish(rt::topics::kPlannerStatus, s);
    });
  }
};
HYFCQ_REGISTER_COMPONENT(HeartbeatPlanner, "test_mm_heartbeat_planner")

TEST(ModeManagerBus, LostPlannerLivelinessHoldsWithPlannerLost) {
  reset_world();
  g_planner.mode = PlannerMode::kSilent;
  // The mode manager paced to wall time (liveliness is a DDS wall-clock lease), a long plan
  // timeout so that only the liveliness loss can explain the HOLD.
  rt::Container mission(rt::parse_system(YAML::Load(R"(
executor: lockstep
rate: 1
name: mission
components:
  - {name: vehicle, plugin: test_mm_vehicle}
  - {name: mode_manager, plugin: mode_manager, params: {plan_timeout_s: 600, max_plan_retries: 0}}
  - {name: watcher, plugin: test_mm_status_watcher}
)"),
                                         "mode_manager_bus_test", "."));
  auto planner = std::make_unique<rt::Container>(rt::parse_system(
      YAML::Load("executor: isolated\nname: planner\n"
                 "components: [{name: planner, plugin: test_mm_heartbeat_planner}]\n"),
      "mode_manager_bus_test", "."));
  std::thread mission_thread([&] { mission.run(); });
  std::thread planner_thread([&] { planner->run(); });
  // Discovery and the first liveliness assertion, then a goal (posted: the vehicle component
  // belongs to the lockstep thread). The silent planner keeps the FSM in PLANNING.
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  mission.node("vehicle")->post([] { send_goal(Eigen::Vector3d(1.0, 0.0, 0.0)); });
  EXPECT_TRUE(wait_for([] { return g_planning_seen.load(); }, 10000));
  EXPECT_FALSE(g_planner_lost_hold.load());
  // The planner process goes away: its liveliness lease (0.5 s) expires.
  planner->stop();
  planner_thread.join();
  planner.reset();
  EXPECT_TRUE(wait_for([] { return g_planner_lost_hold.load(); }, 10000)) << [] {
    std::lock_guard<std::mutex> lock(g_reason_mutex);
    return g_last_reason;
  }();
  mission.stop();
  mission_thread.join();
}

}  // namespace
}  // namespace hyfcq::mode_manager
