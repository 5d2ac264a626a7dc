// Composed lockstep missions of the full stack (vehicle_sim + bridge + mapper + planner + mode
// manager + trackers), judged on vehicle_sim's ground truth by the mission monitor.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <set>

#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq {
namespace {

namespace fs = std::filesystem;
namespace rt = hyfcq::runtime;

struct MissionResult {
  int exit_code{-1};
  YAML::Node metrics;
  std::string log;
};

// ---- the mode manager's states as seen on mission_status (issue 13: turn-around) ------------

std::vector<std::string> g_states;  ///< consecutive duplicates removed
double g_first_goal_reached_s{-1.0};  ///< node time of the first GOAL_REACHED
double g_last_status_s{-1.0};         ///< node time of the last mission_status

class StateRecorder final : public rt::Component {
 public:
  explicit StateRecorder(rt::Node& node)
      : status_sub_(node.create_subscription(rt::topics::kMissionStatus,
                                             [&node](const hyfcq_msgs::msg::MissionStatus& s) {
                                               const double t_s = static_cast<double>(node.now_ns()) / 1e9;
                                               g_last_status_s = t_s;
                                               if (s.state_name() == "GOAL_REACHED" && g_first_goal_reached_s < 0) {
                                                 g_first_goal_reached_s = t_s;
                                               }
                                               if (g_states.empty() || g_states.back() != s.state_name()) {
                                                 g_states.push_back(s.state_name());
                                               }
                                             })) {
    g_states.clear();
    g_first_goal_reached_s = -1.0;
    g_last_status_s = -1.0;
  }

 private:
  rt::SubscriptionPtr<hyfcq_msgs::msg::MissionStatus> status_sub_;
};
HYFCQ_REGISTER_COMPONENT(StateRecorder, "test_state_recorder")

// ---- an operator that sends a bad goal once the vehicle is airborne (issue 20) -----------------

struct InjectorLog {
  double inject_t_s{-1.0};     ///< when the bad goal was sent (sim time)
  double failed_t_s{-1.0};     ///< first GOAL_FAILED
  std::string failed_reason;
  std::vector<std::string> states;  ///< consecutive duplicates removed
  std::vector<std::string> reasons_after_inject;
  Eigen::Vector3d final_position_m{Eigen::Vector3d::Constant(-1.0)};
  uint8_t final_morph_state{255};
  bool final_on_ground{false};
};
InjectorLog g_injector;

/// On the first FLY_TRACKING, sends goal_m (goal id 99); 3 s after GOAL_FAILED ends the run.
class BadGoalInjector final : public rt::Component {
 public:
  explicit BadGoalInjector(rt::Node& node)
      : node_(node),
        goal_m_(node.params().declare_doubles("goal_m", {5.95, 0.0, 0.5}, {-100.0, 100.0}, "m",
                                              "goal sent once airborne")),
        goal_pub_(node.create_publisher(rt::topics::kGoal)),
        status_sub_(node.create_subscription(rt::topics::kMissionStatus,
                                             [this](const hyfcq_msgs::msg::MissionStatus& s) { on_status(s); })),
        sim_sub_(node.create_subscription(rt::topics::kSimStatus, [](const hyfcq_msgs::msg::SimStatus& s) {
          g_injector.final_position_m = to_eigen(s.true_position_m());
          g_injector.final_morph_state = s.morph_state();
          g_injector.final_on_ground = s.on_ground();
        })) {
    g_injector = InjectorLog{};
  }

 private:
  double now_s() const { return static_cast<double>(node_.now_ns()) / 1e9; }

  void on_status(const hyfcq_msgs::msg::MissionStatus& s) {
    InjectorLog& log = g_injector;
    if (log.states.empty() || log.states.back() != s.state_name()) log.states.push_back(s.state_name());
    if (log.inject_t_s >= 0.0 &&
        (log.reasons_after_inject.empty() || log.reasons_after_inject.back() != s.reason())) {
      log.reasons_after_inject.push_back(s.state_name() + ": " + s.reason());
    }
    if (log.inject_t_s < 0.0 && s.state_name() == "FLY_TRACKING") {
      hyfcq_msgs::msg::Goal g;
      g.header().stamp_ns(node_.now_ns());
      g.header().frame_id("world");
      g.goal_id(99);
      g.position_m(to_msg(Eigen::Vector3d(goal_m_[0], goal_m_[1], goal_m_[2])));
      goal_pub_.publish(g);
      log.inject_t_s = now_s();
    }
    if (log.failed_t_s < 0.0 && s.state_name() == "GOAL_FAILED") {
      log.failed_t_s = now_s();
      log.failed_reason = s.reason();
      stop_timer_ = node_.create_timer(3'000'000'000, [this] {
        node_.request_shutdown("bad-goal mission ended in GOAL_FAILED", 0);
      });
    }
  }

  rt::Node& node_;
  std::vector<double> goal_m_;
  rt::Publisher<hyfcq_msgs::msg::Goal> goal_pub_;
  rt::SubscriptionPtr<hyfcq_msgs::msg::MissionStatus> status_sub_;
  rt::SubscriptionPtr<hyfcq_msgs::msg::SimStatus> sim_sub_;
  rt::TimerHandle stop_timer_;
};
HYFCQ_REGISTER_COMPONENT(BadGoalInjector, "test_bad_goal_injector")

/// Appends a component of this test (registered above) with inline params (YAML map).
void add_test_component(rt::SystemConfig& sys, const std::string& name, const std::string& plugin,
                        const std::string& params_yaml) {
  rt::ComponentEntry e;
  e.name = name;
  e.plugin = plugin;
  e.params = YAML::Load(params_yaml);
  e.params_source = "mission_test (inline)";
  e.log_level = "warn";
  sys.components.push_back(e);
}

/// Runs config/systems/sim.yaml with every scenario_file replaced by `scenario`; `adjust` may
/// change the system (parameters, extra components) before it starts.
MissionResult run_mission(const std::string& scenario, const std::string& name,
                          const std::function<void(rt::SystemConfig&)>& adjust = {}) {
  const char* src = std::getenv("HYFCQ_SOURCE_DIR");
  EXPECT_NE(src, nullptr);
  EXPECT_EQ(chdir(src), 0);  // parameter files use paths relative to the repository root
  rt::SystemConfig sys = rt::load_system_file("config/systems/sim.yaml");
  const fs::path out = fs::temp_directory_path() / ("hyfcq_mission_" + name + "_" + std::to_string(getpid()));
  fs::create_directories(out);
  for (auto& c : sys.components) {
    if (c.params && c.params["scenario_file"]) c.params["scenario_file"] = scenario;
    if (c.plugin == "mission_monitor") {
      c.params["out_dir"] = out.string();
      c.params["prefix"] = name;
      c.params["progress_period_s"] = 10.0;
    }
    c.log_level = "warn";
  }
  if (adjust) adjust(sys);
  MissionResult r;
  {
    rt::Container container(sys);
    r.exit_code = container.run();
  }
  const fs::path json = out / (name + "_metrics.json");
  EXPECT_TRUE(fs::exists(json)) << json;
  if (fs::exists(json)) r.metrics = YAML::LoadFile(json.string());
  fs::remove_all(out);
  return r;
}

TEST(Mission, Scene1CrawlsAroundTheBlockFliesOverTheWallAndLands) {
  const MissionResult r = run_mission("config/scenarios/scene1_block_wall.yaml", "scene1");
  EXPECT_EQ(r.exit_code, 0);  // the goal sequencer ends the run when the goal is reached
  ASSERT_TRUE(r.metrics);
  EXPECT_TRUE(r.metrics["success"].as<bool>());
  EXPECT_EQ(r.metrics["final_state"].as<std::string>(), "GOAL_REACHED");
  EXPECT_EQ(r.metrics["collisions"].as<int>(), 0);
  EXPECT_GE(r.metrics["trajectories"].as<int>(), 2);  // the first plan, then a replan after take-off
  EXPECT_GE(r.metrics["transitions"].as<int>(), 10);  // ... TAKEOFF, HOVER, REPLAN, FLY, LAND, FLY_TO_CRAWL ...
  EXPECT_GT(r.metrics["samples"].as<int>(), 100);
  EXPECT_LT(r.metrics["E_ap"].as<double>(), 0.15);  // measured 0.069 m
  EXPECT_LT(r.metrics["E_mp"].as<double>(), 0.5);
  EXPECT_LT(r.metrics["time_s"].as<double>(), 120.0);
}

/// Issue 20: once airborne over scene 1, a goal 5 cm in front of the wall is sent. Whether the
/// mode manager refuses it (map clearance) or the planner does (clearance 0, the planner refuses
/// three times), the vehicle must end landed, morphed to CRAWL, in GOAL_FAILED with the reason,
/// within 30 s simulated and without a collision.
void expect_bad_goal_in_flight_lands_safely(double goal_clearance_m, const std::string& name,
                                            const std::string& expected_reason) {
  const MissionResult r =
      run_mission("config/scenarios/scene1_block_wall.yaml", name, [&](rt::SystemConfig& sys) {
        for (auto& c : sys.components) {
          if (c.plugin == "mode_manager") c.params["goal_clearance_m"] = goal_clearance_m;
        }
        add_test_component(sys, "operator", "test_bad_goal_injector", "{goal_m: [5.95, 0.0, 0.5]}");
      });
  const InjectorLog& log = g_injector;
  std::string trace;
  for (const auto& s : log.reasons_after_inject) trace += "\n  " + s;
  EXPECT_EQ(r.exit_code, 0) << trace;  // ended by the injector, not by a timeout
  ASSERT_GE(log.inject_t_s, 0.0) << "never airborne";
  ASSERT_GE(log.failed_t_s, 0.0) << "no GOAL_FAILED:" << trace;
  std::cout << "[mission_test] " << name << ": bad goal at " << log.inject_t_s
            << " s, GOAL_FAILED after " << log.failed_t_s - log.inject_t_s << " s: "
            << log.failed_reason << std::endl;
  EXPECT_LT(log.failed_t_s - log.inject_t_s, 30.0) << trace;
  EXPECT_NE(log.failed_reason.find(expected_reason), std::string::npos) << log.failed_reason;
  EXPECT_NE(log.failed_reason.find("landed safely"), std::string::npos) << log.failed_reason;
  // Landed (ground truth), folded to CRAWL, on the near side of the wall (x < 6.0 m).
  EXPECT_TRUE(log.final_on_ground);
  EXPECT_LT(log.final_position_m.z(), 0.1);
  EXPECT_EQ(log.final_morph_state, hyfcq_msgs::msg::MORPH_STATE_CRAWL);
  EXPECT_LT(log.final_position_m.x(), 6.0);
  ASSERT_TRUE(r.metrics);
  EXPECT_EQ(r.metrics["collisions"].as<int>(), 0);
  EXPECT_EQ(r.metrics["final_state"].as<std::string>(), "GOAL_FAILED");
}

TEST(Mission, GoalNextToTheWallRefusedInFlightLandsSafely) {
  expect_bad_goal_in_flight_lands_safely(0.25, "bad_goal_refused", "goal refused: (5.95, 0.00, 0.50)");
}

TEST(Mission, GoalNextToTheWallThePlannerRefusesInFlightLandsSafely) {
  expect_bad_goal_in_flight_lands_safely(0.0, "bad_goal_planner", "planner failed");
}

TEST(Mission, OpenFloorGoalIsReachedOnTheGround) {
  const MissionResult r = run_mission("config/scenarios/open_floor.yaml", "open_floor");
  EXPECT_EQ(r.exit_code, 0);
  ASSERT_TRUE(r.metrics);
  EXPECT_TRUE(r.metrics["success"].as<bool>());
  EXPECT_EQ(r.metrics["collisions"].as<int>(), 0);
  EXPECT_EQ(r.metrics["trajectories"].as<int>(), 1);  // no take-off: one ground plan
  EXPECT_LE(r.metrics["transitions"].as<int>(), 3);   // IDLE -> PLANNING -> CRAWL_TRACKING -> GOAL_REACHED
  EXPECT_LT(r.metrics["E_ap"].as<double>(), 0.15);
}

/// Issue 15: the map starts empty, the depth camera feeds the mapper, and a box appears across
/// the straight path at t = 7 s, about 3 m ahead of the robot
/// (config/scenarios/appearing_box.yaml). The robot must see it in time: the planner re-plans on
/// the map that shows it, and the robot goes around or over it to the goal without touching it.
TEST(Mission, ObstacleThatAppearsOnThePathIsSeenAndAvoided) {
  const MissionResult r = run_mission(
      "config/scenarios/appearing_box.yaml", "appearing_box", [](rt::SystemConfig& sys) {
        for (auto& c : sys.components) {
          if (c.plugin == "vehicle_sim") c.params["camera_enabled"] = true;
          if (c.plugin == "mapper") {
            c.params["scenario_file"] = "";                        // nothing known at the start
            c.params["bounds_min_m"] = YAML::Load("[-1, -3, 0]");  // the scenario's bounds
            c.params["bounds_max_m"] = YAML::Load("[11, 3, 3]");
            c.params["occupancy_threshold"] = 0.7;
            c.params["publish_rate_hz"] = 30.0;
          }
          if (c.plugin == "hybrid_planner") c.params["extend_obstacles_upward_m"] = 0.5;
          if (c.plugin == "mode_manager") c.params["land_facing_ground_route_m"] = 0.5;
        }
      });
  EXPECT_EQ(r.exit_code, 0);
  ASSERT_TRUE(r.metrics);
  EXPECT_TRUE(r.metrics["success"].as<bool>());
  EXPECT_EQ(r.metrics["collisions"].as<int>(), 0);
  EXPECT_GE(r.metrics["map_replans"].as<int>(), 1) << "the planner re-planned on a new map";
  const auto latency = r.metrics["map_replan_latency_ms"].as<std::vector<double>>();
  ASSERT_FALSE(latency.empty());
  // Lockstep time: a map message per camera frame (33 ms), planning takes no simulated time.
  for (double ms : latency) EXPECT_LE(ms, 100.0);
  // 10 m straight ahead: a detour around (or a hop over) the 1.6 m wide box is longer.
  EXPECT_GT(r.metrics["path_length_m"].as<double>(), 10.2);
}

/// The goal sequencer's exit_delay_s keeps the run going after the last goal (fault campaigns:
/// a restart or SIGCONT after an early goal is still seen); the exit code stays 0.
TEST(Mission, GoalSequencerEndsTheRunExitDelayAfterTheLastGoal) {
  static constexpr double kExitDelayS = 2.0;
  const MissionResult r = run_mission("config/scenarios/open_floor.yaml", "exit_delay", [](rt::SystemConfig& sys) {
    for (auto& c : sys.components) {
      if (c.plugin == "goal_sequencer") c.params["exit_delay_s"] = kExitDelayS;
    }
    add_test_component(sys, "state_recorder", "test_state_recorder", "{}");
  });
  EXPECT_EQ(r.exit_code, 0);
  ASSERT_TRUE(r.metrics);
  EXPECT_TRUE(r.metrics["success"].as<bool>());
  ASSERT_GE(g_first_goal_reached_s, 0.0);
  // mission_status comes at 5 Hz: the last one at most a period (plus a margin) before the end.
  EXPECT_GE(g_last_status_s - g_first_goal_reached_s, kExitDelayS - 0.3);
  EXPECT_LT(g_last_status_s - g_first_goal_reached_s, kExitDelayS + 1.0);
  EXPECT_EQ(g_states.back(), "GOAL_REACHED");
}

/// Issue 13: a ground goal 0.7 m straight behind the crawler (it cannot pivot; the planner's
/// ground search only drives forward). The mode manager must reach it through TURN_AROUND (a
/// forward loop, then a plan with the goal ahead), without a HOLD or the mission timeout and
/// without a collision, on the `nominal` vehicle profile (seed 5: slip, lag, VIO drift).
TEST(Mission, GoalBehindTheCrawlerIsReachedThroughATurnAround) {
  const fs::path scenario = fs::temp_directory_path() / ("hyfcq_goal_behind_" + std::to_string(getpid()) + ".yaml");
  {
    const char* src = std::getenv("HYFCQ_SOURCE_DIR");
    ASSERT_NE(src, nullptr);
    YAML::Node open_floor = YAML::LoadFile(std::string(src) + "/config/scenarios/open_floor.yaml");
    open_floor["goals_m"] = YAML::Load("[[-0.7, 0.0, 0.0]]");
    std::ofstream(scenario) << open_floor << "\n";
  }
  const MissionResult r = run_mission(scenario.string(), "goal_behind", [](rt::SystemConfig& sys) {
    for (auto& c : sys.components) {
      if (c.plugin == "vehicle_sim") {
        c.params["profile"] = "nominal";
        c.params["seed"] = 5;
      }
      if (c.plugin == "goal_sequencer") c.params["timeout_s"] = 60.0;
    }
    add_test_component(sys, "state_recorder", "test_state_recorder", "{}");
  });
  fs::remove(scenario);
  std::string states;
  for (const auto& s : g_states) states += " " + s;
  EXPECT_EQ(r.exit_code, 0) << states;  // the goal sequencer ended the run: no timeout
  ASSERT_TRUE(r.metrics);
  EXPECT_TRUE(r.metrics["success"].as<bool>()) << states;
  EXPECT_EQ(r.metrics["final_state"].as<std::string>(), "GOAL_REACHED") << states;
  EXPECT_EQ(r.metrics["collisions"].as<int>(), 0);
  const auto seen = [&](const std::string& s) { return std::find(g_states.begin(), g_states.end(), s); };
  ASSERT_NE(seen("TURN_AROUND"), g_states.end()) << "no TURN_AROUND:" << states;
  EXPECT_LT(seen("TURN_AROUND"), seen("GOAL_REACHED")) << states;
  EXPECT_EQ(seen("HOLD"), g_states.end()) << states;
  EXPECT_EQ(seen("GOAL_FAILED"), g_states.end()) << states;
  std::cout << "[mission_test] goal behind: states" << states << "; time " << r.metrics["time_s"].as<double>()
            << " s, E_ap " << r.metrics["E_ap"].as<double>() << " m" << std::endl;
}

}  // namespace
}  // namespace hyfcq
