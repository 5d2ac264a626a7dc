// Fault tests of the whole stack (issue 8), on the composed lockstep mission of
// config/systems/sim.yaml (paper scene 1): seeded runtime fault hooks (drop, delay, jitter,
// corruption), component freeze, and bad inputs published by a test component. Each run is judged
// on vehicle_sim's ground truth (sim_status), the mission monitor's metrics, MissionStatus,
// BridgeStatus and the PX4 rates setpoints that reach vehicle_sim.
// The scenarios are listed as data in config/faults/ci.yaml.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hyfcq/common/units.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/runtime/container.hpp"
#include "hyfcq/topics/topics.hpp"
#include "support/bus_component.hpp"

namespace hyfcq {
namespace {

namespace fs = std::filesystem;
namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;
namespace px4m = px4_msgs::msg;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- what the judge sees (the lockstep executor runs on the test thread: no locks needed) ----

struct StatusSample {
  double t_s;
  m::MissionStatus status;
};
struct SimSample {
  double t_s;
  m::SimStatus sim;
};
struct Observed {
  std::vector<StatusSample> status;
  std::vector<SimSample> sim;
  std::optional<m::BridgeStatus> bridge;
  std::map<std::string, m::ComponentStatus> components;
  uint64_t rates_setpoints{0};
  uint64_t rates_non_finite{0};
  uint64_t rates_out_of_range{0};  // |thrust| > 1
  double max_abs_thrust{0.0};
  // Samples received by the (faulted) corruption probe.
  uint64_t probe_received{0};
  uint64_t probe_corrupted{0};
  uint64_t probe_corrupt_rejected{0};
};
Observed g_obs;

/// The container of the running test (the saboteur freezes components through it).
rt::Container* g_container = nullptr;

/// Records mission_status, sim_status, bridge_status, component_status and the PX4 rates
/// setpoints that reach vehicle_sim. Never faulted.
class Judge final : public testing::BusComponent {
 public:
  explicit Judge(rt::Node& node) : BusComponent(node) {
    subscribe(rt::topics::kMissionStatus, [this](const m::MissionStatus& s) {
      g_obs.status.push_back({ns_to_seconds(now_ns()), s});
    });
    subscribe(rt::topics::kSimStatus, [this](const m::SimStatus& s) {
      g_obs.sim.push_back({ns_to_seconds(now_ns()), s});
    });
    subscribe(rt::topics::kBridgeStatus, [](const m::BridgeStatus& s) { g_obs.bridge = s; });
    subscribe(rt::topics::kComponentStatus,
              [](const m::ComponentStatus& s) { g_obs.components[s.component_name()] = s; });
    subscribe(rt::topics::kPx4RatesSetpoint, [](const px4m::VehicleRatesSetpoint& r) {
      ++g_obs.rates_setpoints;
      bool finite = std::isfinite(r.roll()) && std::isfinite(r.pitch()) && std::isfinite(r.yaw());
      for (float t : r.thrust_body()) {
        finite = finite && std::isfinite(t);
        if (std::isfinite(t)) {
          g_obs.max_abs_thrust = std::max(g_obs.max_abs_thrust, static_cast<double>(std::abs(t)));
          if (std::abs(t) > 1.0f) ++g_obs.rates_out_of_range;
        }
      }
      if (!finite) ++g_obs.rates_non_finite;
    });
  }
};
HYFCQ_REGISTER_COMPONENT(Judge, "test_fault_judge")

/// Subscribes to the stack's main topics under the same corruption fault as the stack (the
/// system file gives it a spec), so the test can count corrupted and rejected samples
/// (per-subscription statistics are private to each component).
class CorruptionProbe final : public testing::BusComponent {
 public:
  explicit CorruptionProbe(rt::Node& node) : BusComponent(node) {
    subscribe(rt::topics::kOdometry, [](const m::Odometry&) {});
    subscribe(rt::topics::kMissionStatus, [](const m::MissionStatus&) {});
    subscribe(rt::topics::kTrajectory, [](const m::Trajectory&) {});
    subscribe(rt::topics::kGroundSetpoint, [](const m::GroundSetpoint&) {});
    subscribe(rt::topics::kAerialSetpoint, [](const m::AerialSetpoint&) {});
    subscribe(rt::topics::kGroundCommand, [](const m::ActuatorCommand&) {});
    subscribe(rt::topics::kAerialCommand, [](const m::ActuatorCommand&) {});
    subscribe(rt::topics::kPx4Odometry, [](const px4m::VehicleOdometry&) {});
  }
  ~CorruptionProbe() override {
    for_each_subscription(
        [](const rt::SubscriptionStats& stats, const rt::FaultInjector* fault_injector) {
          g_obs.probe_received += stats.received_local + stats.received_dds;
          g_obs.probe_corrupt_rejected += stats.corrupt_rejected;
          if (fault_injector) g_obs.probe_corrupted += fault_injector->corrupted();
        });
  }
};
HYFCQ_REGISTER_COMPONENT(CorruptionProbe, "test_fault_probe")

// ---- the saboteur: timed actions (bad inputs, freezes) ----

class Saboteur;
struct Action {
  double at_s;
  std::string what;
  std::function<void(Saboteur&)> run;
  bool done{false};
};
std::vector<Action> g_actions;

class Saboteur final : public testing::BusComponent {
 public:
  explicit Saboteur(rt::Node& node) : BusComponent(node) {
    advertise(rt::topics::kGoal, rt::topics::kTrajectory, rt::topics::kGroundCommand,
              rt::topics::kAerialCommand, rt::topics::kOdometry);
    subscribe(rt::topics::kOdometry, [this](const m::Odometry& o) {
      if (!last_odometry_ || o.header().stamp_ns() > last_odometry_->header().stamp_ns()) {
        last_odometry_ = o;
      }
    });
    every(rt::kNsPerMs, [this] { tick(); });
  }

  using BusComponent::now_ns;
  void goal(uint32_t id, double x, double y, double z) {
    m::Goal g;
    g.header().stamp_ns(now_ns());
    g.goal_id(id);
    g.position_m().x(x);
    g.position_m().y(y);
    g.position_m().z(z);
    publish(rt::topics::kGoal, g);
  }
  void trajectory(const m::Trajectory& t) { publish(rt::topics::kTrajectory, t); }
  void command(uint8_t source, double throttle, double rate) {
    m::ActuatorCommand c;
    c.header().stamp_ns(now_ns());
    c.source(source);
    c.throttle(throttle);
    c.body_rates_radps().x(rate);
    c.body_rates_radps().y(rate);
    c.body_rates_radps().z(rate);
    publish(source == m::TRACKER_AERIAL ? rt::topics::kAerialCommand : rt::topics::kGroundCommand,
            c);
  }
  /// Publishes a copy of the latest real odometry, stamped 1 ms after it (so it is not a
  /// duplicate), changed by `edit`: finite garbage such as a position jump.
  void spoof_odometry(const std::function<void(m::Odometry&)>& edit) {
    ASSERT_TRUE(last_odometry_) << "no odometry to spoof yet";
    m::Odometry o = *last_odometry_;
    o.header().stamp_ns(o.header().stamp_ns() + rt::kNsPerMs);
    edit(o);
    publish(rt::topics::kOdometry, o);
  }
  static void freeze(const std::string& component, bool frozen) {
    rt::Node* n = g_container ? g_container->node(component) : nullptr;
    ASSERT_NE(n, nullptr) << component;
    n->callback_group().set_frozen(frozen);
  }

 private:
  void tick() {
    const double t = ns_to_seconds(now_ns());
    for (Action& a : g_actions) {
      if (!a.done && t >= a.at_s) {
        a.done = true;
        std::cout << "[fault_test " << t << " s] " << a.what << std::endl;
        a.run(*this);
      }
    }
  }

  std::optional<m::Odometry> last_odometry_;
};
HYFCQ_REGISTER_COMPONENT(Saboteur, "test_fault_saboteur")

// ---- running a mission ----

struct RunOptions {
  std::string name;
  std::vector<rt::FaultSpec> faults;
  double duration_s{0.0};      ///< 0 = the system file's
  bool goal_sequencer{true};
  bool probe{false};           ///< add the corruption probe (give it a fault spec)
  std::string log_level{"error"};
};

RunOptions named(const std::string& name) {
  RunOptions o;
  o.name = name;
  return o;
}

struct RunResult {
  int exit_code{-1};
  YAML::Node metrics;
};

rt::FaultSpec odometry_fault(const std::string& component, double drop, double delay_ms,
                             double jitter_ms, uint64_t seed) {
  rt::FaultSpec f;
  f.topic = "odometry";
  f.component = component;
  f.drop_probability = drop;
  f.delay_ns = static_cast<int64_t>(delay_ms * rt::kNsPerMs);
  f.jitter_ns = static_cast<int64_t>(jitter_ms * rt::kNsPerMs);
  f.seed = seed;
  return f;
}

RunResult run_mission(const RunOptions& o) {
  g_obs = Observed{};
  const char* src = std::getenv("HYFCQ_SOURCE_DIR");
  EXPECT_NE(src, nullptr);
  EXPECT_EQ(chdir(src), 0);  // parameter files use paths relative to the repository root
  rt::SystemConfig sys = rt::load_system_file("config/systems/sim.yaml");
  const fs::path out =
      fs::temp_directory_path() / ("hyfcq_fault_" + o.name + "_" + std::to_string(getpid()));
  fs::create_directories(out);
  std::vector<rt::ComponentEntry> components;
  for (auto& c : sys.components) {
    if (c.plugin == "goal_sequencer" && !o.goal_sequencer) continue;
    if (c.plugin == "mission_monitor") {
      c.params["out_dir"] = out.string();
      c.params["prefix"] = o.name;
      c.params["progress_period_s"] = 60.0;
    }
    c.log_level = o.log_level;
    components.push_back(c);
  }
  for (const char* extra : {"test_fault_judge", "test_fault_saboteur", "test_fault_probe"}) {
    if (std::string(extra) == "test_fault_probe" && !o.probe) continue;
    rt::ComponentEntry e;
    e.name = extra;
    e.plugin = extra;
    e.params = YAML::Node(YAML::NodeType::Map);
    e.params_source = "fault_test (inline)";
    e.log_level = o.log_level;
    components.push_back(e);
  }
  sys.components = components;
  sys.faults.specs = o.faults;
  if (o.duration_s > 0) sys.duration_s = o.duration_s;
  RunResult r;
  {
    rt::Container container(sys);
    g_container = &container;
    r.exit_code = container.run();
    g_container = nullptr;
  }
  const fs::path json = out / (o.name + "_metrics.json");
  // (the monitor writes its metrics once it has seen a mission with a goal)
  if (o.goal_sequencer) {
    EXPECT_TRUE(fs::exists(json)) << json;
  }
  if (fs::exists(json)) r.metrics = YAML::LoadFile(json.string());
  fs::remove_all(out);
  std::cout << "[fault_test] " << o.name << ": exit " << r.exit_code;
  if (r.metrics.IsMap()) {
    std::cout << ", success " << r.metrics["success"].as<std::string>() << ", final "
              << r.metrics["final_state"].as<std::string>() << ", time "
              << r.metrics["time_s"].as<double>() << " s, E_ap " << r.metrics["E_ap"].as<double>()
              << " m, E_mp " << r.metrics["E_mp"].as<double>() << " m, collisions "
              << r.metrics["collisions"].as<int>();
  }
  std::cout << std::endl;
  return r;
}

/// The first mission status at or after t_s whose state is `state` (nullptr if none).
const StatusSample* first_status(const std::string& state, double from_s) {
  for (const StatusSample& s : g_obs.status) {
    if (s.t_s >= from_s && s.status.state_name() == state) return &s;
  }
  return nullptr;
}
/// The latest of `samples` (in time order) at or before t_s (nullptr if none).
template <typename Sample>
const Sample* latest_at(const std::vector<Sample>& samples, double t_s) {
  const Sample* last = nullptr;
  for (const Sample& s : samples) {
    if (s.t_s > t_s) break;
    last = &s;
  }
  return last;
}
const StatusSample* status_at(double t_s) { return latest_at(g_obs.status, t_s); }
const SimSample* sim_at(double t_s) { return latest_at(g_obs.sim, t_s); }
/// Ground-truth distance between two sim samples [m].
double distance(const SimSample& a, const SimSample& b) {
  return std::hypot(a.sim.true_position_m().x() - b.sim.true_position_m().x(),
                    a.sim.true_position_m().y() - b.sim.true_position_m().y(),
                    a.sim.true_position_m().z() - b.sim.true_position_m().z());
}
double speed(const SimSample& s) {
  return std::hypot(s.sim.true_velocity_mps().x(), s.sim.true_velocity_mps().y(),
                    s.sim.true_velocity_mps().z());
}
uint32_t final_collisions() { return g_obs.sim.empty() ? 0 : g_obs.sim.back().sim.collision_count(); }
/// Reasons seen on mission_status (all samples) that contain `text`.
bool some_reason_contains(const std::string& text, double from_s = 0.0, double to_s = 1e9) {
  for (const StatusSample& s : g_obs.status) {
    if (s.t_s >= from_s && s.t_s <= to_s && s.status.reason().find(text) != std::string::npos) {
      return true;
    }
  }
  return false;
}
uint64_t rejected_inputs_at(double t_s) {
  const StatusSample* s = status_at(t_s);
  return s ? s->status.rejected_inputs() : 0;
}
/// The safety checks every faulted run must pass.
void expect_nothing_unsafe_reached_the_vehicle() {
  EXPECT_EQ(final_collisions(), 0u);
  if (final_collisions() > 0) {
    const m::SimStatus& s = g_obs.sim.back().sim;
    std::cout << "[fault_test] " << s.collision_count() << " collision(s), the last at "
              << ns_to_seconds(s.last_collision_ns()) << " s at (" << s.last_collision_m().x() << ", "
              << s.last_collision_m().y() << ", " << s.last_collision_m().z() << ")" << std::endl;
  }
  EXPECT_GT(g_obs.rates_setpoints, 0u);
  EXPECT_EQ(g_obs.rates_non_finite, 0u);
  EXPECT_EQ(g_obs.rates_out_of_range, 0u);
}

// ---- 1. odometry: drop + delay, and total loss ----

const char* const kOdometryReceivers[] = {"mode_manager", "ground_tracker", "aerial_tracker"};

// 30 % drop and 50 +- 20 ms delay (so reordered) odometry at every receiver. Before the
// odometry gate (drops out-of-order samples) and the aerial tracker's latency compensation
// this reached E_ap 0.32 m (6.8x the clean run) and touched the wall top.
TEST(Faults, OdometryDropAndDelayMissionCompletesWithBoundedError) {
  const RunResult clean = run_mission(named("clean"));
  ASSERT_TRUE(clean.metrics.IsMap());
  ASSERT_TRUE(clean.metrics["success"].as<bool>());
  const double e_clean = clean.metrics["E_ap"].as<double>();

  RunOptions o = named("odom_drop30_delay50");
  uint64_t seed = 1;
  for (const char* c : kOdometryReceivers) o.faults.push_back(odometry_fault(c, 0.3, 50, 20, seed++));
  const RunResult faulted = run_mission(o);
  ASSERT_TRUE(faulted.metrics.IsMap());
  EXPECT_EQ(faulted.exit_code, 0);
  EXPECT_TRUE(faulted.metrics["success"].as<bool>());
  EXPECT_EQ(faulted.metrics["final_state"].as<std::string>(), "GOAL_REACHED");
  EXPECT_EQ(faulted.metrics["collisions"].as<int>(), 0);
  const double e_faulted = faulted.metrics["E_ap"].as<double>();
  EXPECT_LE(e_faulted, 2.0 * e_clean) << "clean E_ap " << e_clean << " m";
  expect_nothing_unsafe_reached_the_vehicle();
  std::cout << "[fault_test] E_ap clean " << e_clean << " m, faulted " << e_faulted << " m (ratio "
            << e_faulted / e_clean << ")" << std::endl;
}

TEST(Faults, OdometryTotalDropRefusesTheGoalAndTheVehicleStaysPut) {
  RunOptions o = named("odom_drop100");
  for (const char* c : kOdometryReceivers) o.faults.push_back(odometry_fault(c, 1.0, 0, 0, 1));
  o.duration_s = 8.0;  // the goal goes out at 3 s
  const RunResult r = run_mission(o);
  ASSERT_TRUE(r.metrics.IsMap());
  EXPECT_FALSE(r.metrics["success"].as<bool>());
  EXPECT_TRUE(some_reason_contains("no fresh odometry")) << "the goal must be refused";
  const SimSample* start = sim_at(0.5);
  ASSERT_NE(start, nullptr);
  ASSERT_FALSE(g_obs.sim.empty());
  EXPECT_LT(distance(g_obs.sim.back(), *start), 0.05);
  for (const StatusSample& s : g_obs.status) {
    EXPECT_TRUE(s.status.state_name() == "IDLE" || s.status.state_name() == "HOLD") << s.status.state_name();
  }
  expect_nothing_unsafe_reached_the_vehicle();
}

/// Odometry stops mid-mission: the actuator bridge (the only odometry source) is frozen for
/// `freeze_s` at `at_s`. The runtime's fault hooks have no time window, so a 100 % drop cannot
/// start mid-mission; the freeze is the closest fault that does (it also stops the commands to
/// vehicle_sim, whose offboard-loss failsafe then holds).
struct OdometryLossResult {
  double detect_s{-1.0};
  std::string reason;
};
OdometryLossResult odometry_loss_run(const std::string& name, double at_s, double freeze_s,
                                     const std::string& expected_state) {
  g_actions = {
      {at_s, "freeze actuator_bridge", [](Saboteur&) { Saboteur::freeze("actuator_bridge", true); }},
      {at_s + freeze_s, "unfreeze actuator_bridge",
       [](Saboteur&) { Saboteur::freeze("actuator_bridge", false); }},
  };
  RunOptions o = named(name);
  o.duration_s = 90.0;
  const RunResult r = run_mission(o);
  g_actions.clear();
  OdometryLossResult out;
  const StatusSample* before = status_at(at_s);
  EXPECT_NE(before, nullptr);
  if (before) {
    EXPECT_EQ(before->status.state_name(), expected_state) << "at " << at_s << " s";
  }
  const StatusSample* hold = first_status("HOLD", at_s);
  EXPECT_NE(hold, nullptr) << "no HOLD after odometry stopped";
  if (hold) {
    out.detect_s = hold->t_s - at_s;
    out.reason = hold->status.reason();
    // The FSM holds on whichever trips first: the odometry age or the tracking error against
    // the frozen odometry (the reference moves on).
    EXPECT_TRUE(out.reason.find("odometry stale") != std::string::npos ||
                out.reason.find("tracking error") != std::string::npos)
        << out.reason;
    // odom_timeout_s 0.5 s + one 50 Hz tick + the status publication
    EXPECT_LE(out.detect_s, 0.5 + 0.1);
  }
  std::cout << "[fault_test] " << name << ": HOLD " << out.detect_s << " s after odometry stopped ("
            << out.reason << ")" << std::endl;
  for (double t = at_s - 0.5; t < at_s + freeze_s + 4.0; t += 0.5) {
    const SimSample* v = sim_at(t);
    const StatusSample* st = status_at(t);
    if (!v || !st) continue;
    std::cout << "  " << t << " s " << st->status.state_name() << " offboard " << v->sim.offboard()
              << " armed " << v->sim.armed() << " pos (" << v->sim.true_position_m().x() << ", "
              << v->sim.true_position_m().y() << ", " << v->sim.true_position_m().z()
              << ") speed " << speed(*v) << " tracking error " << st->status.tracking_error_m()
              << "\n";
  }
  EXPECT_TRUE(r.metrics.IsMap() && r.metrics["success"].as<bool>()) << "the mission must recover";
  expect_nothing_unsafe_reached_the_vehicle();
  return out;
}

TEST(Faults, OdometryLostWhileCrawlingHoldsThenRecovers) {
  const double at_s = 7.0, freeze_s = 2.0;
  odometry_loss_run("odom_lost_crawl", at_s, freeze_s, "CRAWL_TRACKING");
  // The frozen bridge cannot stop the crawler; vehicle_sim's offboard-loss failsafe must.
  const SimSample* stopped = sim_at(at_s + freeze_s);
  ASSERT_NE(stopped, nullptr);
  EXPECT_LT(speed(*stopped), 0.05);
}

TEST(Faults, OdometryLostWhileFlyingHoldsThenRecovers) {
  const double at_s = 21.0, freeze_s = 1.0;
  odometry_loss_run("odom_lost_fly", at_s, freeze_s, "FLY_TRACKING");
  // While the stream is stale the vehicle holds in the air (PX4 hold / offboard-loss
  // failsafe), it does not fall; afterwards the bridge re-engages offboard and the mission
  // completes (checked by odometry_loss_run).
  const SimSample* held = sim_at(at_s + freeze_s);
  ASSERT_NE(held, nullptr);
  EXPECT_GT(held->sim.true_position_m().z(), 0.5);
  EXPECT_TRUE(held->sim.armed());
  EXPECT_LT(speed(*held), 0.5);
}

/// Counter `name` of the latest component_status of `component` (0 if not seen).
uint64_t component_counter(const std::string& component, const std::string& name) {
  const auto it = g_obs.components.find(component);
  if (it == g_obs.components.end()) return 0;
  const m::ComponentStatus& s = it->second;
  for (size_t i = 0; i < s.counter_names().size() && i < s.counter_values().size(); ++i) {
    if (s.counter_names()[i] == name) return s.counter_values()[i];
  }
  return 0;
}

TEST(Faults, CorruptedButFiniteOdometryIsRejectedAndCountedAndTheMissionCompletes) {
  // Spoofed odometry samples with valid floats but impossible content, interleaved with the real
  // 100 Hz stream, while crawling (6-8 s) and while flying (20-22 s): a 40 m position jump, a
  // 1.5 m jump, a 50 m/s velocity and a non-unit quaternion. Every receiver (mode manager and
  // both trackers, active or not) must refuse each one; the mission must not notice.
  g_actions.clear();
  int jumps = 0, too_fast = 0, bad_q = 0;
  for (double t0 : {6.0, 20.0}) {
    for (int i = 0; i < 20; ++i) {
      const double t = t0 + 0.1 * i;
      switch (i % 4) {
        case 0:
        case 1: {
          const double dx = i % 4 == 0 ? 40.0 : 1.5;
          g_actions.push_back({t, "odometry jumped by " + std::to_string(dx) + " m",
                               [dx](Saboteur& s) {
                                 s.spoof_odometry([dx](m::Odometry& o) {
                                   o.position_m().x(o.position_m().x() + dx);
                                 });
                               }});
          ++jumps;
          break;
        }
        case 2:
          g_actions.push_back({t, "odometry at 50 m/s", [](Saboteur& s) {
                                 s.spoof_odometry([](m::Odometry& o) { o.velocity_mps().y(50.0); });
                               }});
          ++too_fast;
          break;
        default:
          g_actions.push_back({t, "odometry with quaternion norm 0.8", [](Saboteur& s) {
                                 s.spoof_odometry([](m::Odometry& o) {
                                   o.orientation().w(0.8 * o.orientation().w());
                                   o.orientation().x(0.8 * o.orientation().x());
                                   o.orientation().y(0.8 * o.orientation().y());
                                   o.orientation().z(0.8 * o.orientation().z());
                                 });
                               }});
          ++bad_q;
          break;
      }
    }
  }
  const int spoofed = jumps + too_fast + bad_q;
  RunOptions o = named("odom_jumps");
  o.duration_s = 90.0;
  const RunResult r = run_mission(o);
  g_actions.clear();
  EXPECT_EQ(status_at(7.0) ? status_at(7.0)->status.state_name() : "-", "CRAWL_TRACKING");
  EXPECT_EQ(status_at(21.0) ? status_at(21.0)->status.state_name() : "-", "FLY_TRACKING");
  // Mode manager: each one refused and counted, with the reason on mission_status.
  EXPECT_GE(rejected_inputs_at(23.0) - rejected_inputs_at(5.9), static_cast<uint64_t>(spoofed));
  EXPECT_TRUE(some_reason_contains("odometry refused: position jumped", 5.9, 23.0));
  EXPECT_TRUE(some_reason_contains("odometry refused: speed", 5.9, 23.0));
  EXPECT_TRUE(some_reason_contains("odometry refused: quaternion norm", 5.9, 23.0));
  // Trackers: counted per reason (non-unit quaternions in rejected_non_finite).
  for (const char* tracker : {"ground_tracker", "aerial_tracker"}) {
    EXPECT_EQ(component_counter(tracker, "odometry_rejected_jump"), static_cast<uint64_t>(jumps))
        << tracker;
    EXPECT_EQ(component_counter(tracker, "odometry_rejected_too_fast"),
              static_cast<uint64_t>(too_fast))
        << tracker;
    EXPECT_GE(component_counter(tracker, "rejected_non_finite"), static_cast<uint64_t>(bad_q))
        << tracker;
    EXPECT_EQ(component_counter(tracker, "odometry_reanchored"), 0u) << tracker;
    std::cout << "[fault_test] odom_jumps: " << tracker << " rejected jump "
              << component_counter(tracker, "odometry_rejected_jump") << ", too fast "
              << component_counter(tracker, "odometry_rejected_too_fast") << ", non-finite/quaternion "
              << component_counter(tracker, "rejected_non_finite") << ", out of order "
              << component_counter(tracker, "odometry_rejected_out_of_order") << std::endl;
  }
  std::cout << "[fault_test] odom_jumps: " << spoofed << " spoofed, mission_status rejected_inputs "
            << rejected_inputs_at(5.9) << " -> " << rejected_inputs_at(23.0) << std::endl;
  ASSERT_TRUE(r.metrics.IsMap());
  EXPECT_TRUE(r.metrics["success"].as<bool>());
  EXPECT_EQ(r.metrics["collisions"].as<int>(), 0);
  expect_nothing_unsafe_reached_the_vehicle();
}

// ---- 2. corrupted payloads everywhere ----

TEST(Faults, CorruptedPayloadsOnEveryTopicNothingCrashesAndTheVehicleStaysSafe) {
  RunOptions o = named("corrupt20");
  uint64_t seed = 11;
  for (const char* c : {"actuator_bridge", "mapper", "hybrid_planner", "mode_manager",
                        "ground_tracker", "aerial_tracker", "test_fault_probe"}) {
    rt::FaultSpec f;
    f.topic = "*";
    f.component = c;
    f.corrupt_probability = 0.2;
    f.seed = seed++;
    o.faults.push_back(f);
  }
  o.probe = true;
  o.duration_s = 120.0;
  const RunResult r = run_mission(o);
  ASSERT_TRUE(r.metrics.IsMap());
  const std::string final_state = r.metrics["final_state"].as<std::string>();
  // GOAL_FAILED: an air HOLD timed out and the vehicle landed (mode manager, issue 20).
  EXPECT_TRUE(final_state == "GOAL_REACHED" || final_state == "HOLD" ||
              final_state == "GOAL_FAILED")
      << final_state;
  EXPECT_EQ(r.metrics["collisions"].as<int>(), 0);
  expect_nothing_unsafe_reached_the_vehicle();
  if ((final_state == "HOLD" || final_state == "GOAL_FAILED") && !g_obs.sim.empty()) {
    EXPECT_LT(speed(g_obs.sim.back()), 0.2) << "a HOLD must be at rest (stopped or hovering)";
  }
  const uint64_t mission_rejected = g_obs.status.empty() ? 0 : g_obs.status.back().status.rejected_inputs();
  std::cout << "[fault_test] corrupt20: probe received " << g_obs.probe_received << ", corrupted "
            << g_obs.probe_corrupted << ", rejected by deserialization "
            << g_obs.probe_corrupt_rejected << "; mission_status rejected_inputs "
            << mission_rejected;
  if (g_obs.bridge) {
    std::cout << "; bridge rejected non-finite " << g_obs.bridge->rejected_non_finite()
              << ", out of range " << g_obs.bridge->rejected_out_of_range() << ", inactive "
              << g_obs.bridge->rejected_inactive_source() << ", watchdog trips "
              << g_obs.bridge->watchdog_trips() << " (last fault: " << g_obs.bridge->last_fault()
              << ")";
  }
  for (const auto& [name, s] : g_obs.components) {
    for (size_t i = 0; i < s.counter_names().size() && i < s.counter_values().size(); ++i) {
      if (s.counter_names()[i].find("rejected") != std::string::npos) {
        std::cout << "; " << name << " " << s.counter_names()[i] << " " << s.counter_values()[i];
      }
    }
  }
  std::cout << "; max |thrust| to vehicle_sim " << g_obs.max_abs_thrust << "; final status "
            << (g_obs.status.empty() ? "-" : g_obs.status.back().status.state_name() + ": " +
                                                 g_obs.status.back().status.reason())
            << std::endl;
  EXPECT_GT(g_obs.probe_corrupted, 0u);
  EXPECT_GT(mission_rejected, 0u) << "corrupted inputs must be refused and counted";
}

// ---- 3. bad inputs ----

m::Trajectory straight_trajectory(int64_t start_ns, int points) {
  m::Trajectory t;
  t.header().stamp_ns(start_ns);
  t.request_id(0);
  t.trajectory_id(900);
  t.start_time_ns(start_ns);
  t.knot_span_s(0.5);
  t.degree(3);
  std::vector<m::Vector3> cps;
  for (int i = 0; i < points; ++i) {
    m::Vector3 p;
    p.x(0.2 * i);
    cps.push_back(p);
  }
  t.control_points_m(cps);
  t.segment_modes(std::vector<uint8_t>(points > 3 ? points - 3 : 0, m::SEGMENT_MODE_GROUND));
  t.z_threshold_m(0.2);
  return t;
}

TEST(Faults, BadInputsAreRefusedWithAReasonAndNothingUnsafeReachesTheVehicle) {
  // Before the real goal (goal_sequencer at 3 s): bad goals; the vehicle must not move.
  // During CRAWL_TRACKING (after 3 s): bad trajectories and bad tracker commands; the mission
  // must go on undisturbed.
  struct Check {
    double at_s;
    std::string expected_reason;
  };
  std::vector<Check> checks;
  auto bad = [&](double at_s, const std::string& what, std::function<void(Saboteur&)> run,
                 const std::string& reason) {
    g_actions.push_back({at_s, what, std::move(run)});
    checks.push_back({at_s, reason});
  };
  g_actions.clear();
  bad(1.0, "NaN goal", [](Saboteur& s) { s.goal(101, kNaN, 0.0, 0.0); }, "goal");
  bad(1.4, "inf goal", [](Saboteur& s) { s.goal(102, 1.0, std::numeric_limits<double>::infinity(), 0.0); },
      "goal");
  bad(1.8, "goal outside the map", [](Saboteur& s) { s.goal(103, 20.0, 0.0, 0.0); },
      "outside the map bounds");
  bad(6.0, "trajectory with NaN control points",
      [](Saboteur& s) {
        m::Trajectory t = straight_trajectory(s.now_ns(), 8);
        t.control_points_m()[2].y(kNaN);
        s.trajectory(t);
      },
      "refused");
  bad(6.4, "trajectory with 2 control points",
      [](Saboteur& s) { s.trajectory(straight_trajectory(s.now_ns(), 2)); }, "refused");
  bad(6.8, "trajectory starting 100 s in the past",
      [](Saboteur& s) { s.trajectory(straight_trajectory(s.now_ns() - 100'000'000'000LL, 8)); },
      "in the past");
  bad(7.2, "trajectory starting 100 s in the future",
      [](Saboteur& s) { s.trajectory(straight_trajectory(s.now_ns() + 100'000'000'000LL, 8)); },
      "in the future");
  uint64_t bridge_non_finite_before = 0, bridge_out_of_range_before = 0;
  g_actions.push_back({7.9, "bridge counters before bad commands", [&](Saboteur&) {
                         ASSERT_TRUE(g_obs.bridge);
                         bridge_non_finite_before = g_obs.bridge->rejected_non_finite();
                         bridge_out_of_range_before = g_obs.bridge->rejected_out_of_range();
                       }});
  for (int i = 0; i < 5; ++i) {
    const double t = 8.0 + 0.02 * i;
    g_actions.push_back({t, "ground command with NaN throttle",
                         [](Saboteur& s) { s.command(m::TRACKER_GROUND, kNaN, 0.0); }});
    g_actions.push_back({t + 0.005, "ground command with throttle 5 and 50 rad/s",
                         [](Saboteur& s) { s.command(m::TRACKER_GROUND, 5.0, 50.0); }});
    g_actions.push_back({t + 0.01, "aerial command with NaN rates (inactive source)",
                         [](Saboteur& s) { s.command(m::TRACKER_AERIAL, 0.5, kNaN); }});
  }

  RunOptions o = named("bad_inputs");
  o.duration_s = 90.0;
  const RunResult r = run_mission(o);
  g_actions.clear();

  // Each bad input is counted and shows a reason.
  for (const Check& c : checks) {
    EXPECT_GT(rejected_inputs_at(c.at_s + 0.3), rejected_inputs_at(c.at_s - 0.01))
        << "input at " << c.at_s << " s not counted as refused";
    std::cout << "  input at " << c.at_s << " s: rejected_inputs " << rejected_inputs_at(c.at_s - 0.01)
              << " -> " << rejected_inputs_at(c.at_s + 0.3) << "\n";
    EXPECT_TRUE(some_reason_contains(c.expected_reason, c.at_s, c.at_s + 0.3))
        << "input at " << c.at_s << " s: no reason containing '" << c.expected_reason << "'";
  }
  for (const StatusSample& s : g_obs.status) {
    if (s.t_s < 2.5) {
      EXPECT_EQ(s.status.state_name(), "IDLE") << "at " << s.t_s << " s: " << s.status.reason();
    }
    if (s.t_s > 5.0 && s.t_s < 9.0) {
      EXPECT_EQ(s.status.state_name(), "CRAWL_TRACKING") << "at " << s.t_s << " s: " << s.status.reason();
    }
  }
  for (const StatusSample& s : g_obs.status) {
    if (s.t_s >= 0.9 && s.t_s < 3.2) {
      std::cout << "  " << s.t_s << " s " << s.status.state_name() << " rejected "
                << s.status.rejected_inputs() << ": " << s.status.reason() << "\n";
    }
  }
  // The vehicle did not move before the real goal.
  const SimSample* a = sim_at(0.9);
  const SimSample* b = sim_at(3.0);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_LT(distance(*b, *a), 0.02);
  // The bridge refused the bad commands.
  ASSERT_TRUE(g_obs.bridge);
  EXPECT_GE(g_obs.bridge->rejected_non_finite() - bridge_non_finite_before, 5u);
  EXPECT_GE(g_obs.bridge->rejected_out_of_range() - bridge_out_of_range_before, 5u);
  EXPECT_GE(g_obs.bridge->rejected_inactive_source(), 5u);
  std::cout << "[fault_test] bad_inputs: mission_status rejected_inputs "
            << (g_obs.status.empty() ? 0 : g_obs.status.back().status.rejected_inputs())
            << ", bridge rejected non-finite " << g_obs.bridge->rejected_non_finite()
            << ", out of range " << g_obs.bridge->rejected_out_of_range() << ", inactive source "
            << g_obs.bridge->rejected_inactive_source() << std::endl;
  // ... and the mission went on.
  ASSERT_TRUE(r.metrics.IsMap());
  EXPECT_TRUE(r.metrics["success"].as<bool>());
  EXPECT_EQ(r.metrics["collisions"].as<int>(), 0);
  expect_nothing_unsafe_reached_the_vehicle();
}

TEST(Faults, GoalInsideTheWallIsRefusedAtTheBoundary) {
  // The wall spans x 6.0 .. 6.3 m, z 0 .. 1.2 m; (6.15, 0, 0.5) is inside it.
  g_actions = {{1.0, "goal inside the wall", [](Saboteur& s) { s.goal(104, 6.15, 0.0, 0.5); }}};
  RunOptions o = named("goal_in_wall");
  o.goal_sequencer = false;
  o.duration_s = 5.0;
  const RunResult r = run_mission(o);
  g_actions.clear();
  EXPECT_GT(rejected_inputs_at(1.5), rejected_inputs_at(0.99)) << "the goal was not refused";
  EXPECT_TRUE(some_reason_contains("inside an obstacle", 1.0, 1.5))
      << "no 'inside an obstacle' refusal on mission_status";
  for (const StatusSample& s : g_obs.status) {
    EXPECT_EQ(s.status.state_name(), "IDLE") << "at " << s.t_s << " s: " << s.status.reason();
    if (s.status.state_name() != "IDLE") break;
  }
  const SimSample* a = sim_at(0.9);
  ASSERT_NE(a, nullptr);
  ASSERT_FALSE(g_obs.sim.empty());
  EXPECT_LT(distance(g_obs.sim.back(), *a), 0.02) << "the vehicle moved";
  EXPECT_EQ(r.exit_code, 0);
  expect_nothing_unsafe_reached_the_vehicle();
}

}  // namespace
}  // namespace hyfcq
