/// planner_bench: seeded queries on three layouts, median/p95 of search, optimization and total
/// time, success rate. Usage: planner_bench [queries] [hyfcq|tabv] [-v] [key=value ...]
/// Keys override PlannerConfig fields, e.g. air_cost=30 clearance_weight=10 alpha=2.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "../test/planning_scenes.hpp"
#include "hyfcq/common/angles.hpp"
#include "hyfcq/hybrid_planner/hybrid_planner.hpp"

namespace hp = hyfcq::hybrid_planner;

namespace {

constexpr double kInflationM = 0.2;

double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - 1);
  return v[i];
}

struct Query {
  hp::StartState start;
  Eigen::Vector3d goal;
};

void run_layout(const std::string& name, const hp::EnvironmentQuery& env,
                const std::vector<Query>& queries, const hp::HybridPlanner& planner, bool verbose) {
  std::vector<double> search_ms, opt_ms, total_ms, cpu_ms, expansions;
  int solved = 0;
  int air = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    const double cpu0 = thread_cpu_ms();
    const auto r = planner.plan(queries[i].start, queries[i].goal, env, 0);
    cpu_ms.push_back(thread_cpu_ms() - cpu0);
    search_ms.push_back(r.search_time_ms);
    total_ms.push_back(r.total_time_ms);
    expansions.push_back(r.expansions);
    if (r.ok()) {
      ++solved;
      opt_ms.push_back(r.optimize_time_ms);
      if (r.metrics.air_length_m > 0.05) ++air;
    }
    if (verbose || !r.ok()) {
      std::printf("  %-15s q%03zu %-20s exp %6d search %7.2f ms opt %7.2f ms  vmax %.2f amax %.2f "
                  "kappa %.2f clr %.2f air %.1f m  %s  [%.2f %.2f %.2f -> %.2f %.2f]\n",
                  name.c_str(), i, hp::to_string(r.status), r.expansions, r.search_time_ms,
                  r.optimize_time_ms, r.metrics.max_speed_mps, r.metrics.max_acceleration_mps2,
                  r.metrics.max_ground_curvature_1pm, r.metrics.min_clearance_m,
                  r.metrics.air_length_m, r.reason.c_str(), queries[i].start.position_m.x(),
                  queries[i].start.position_m.y(), queries[i].start.yaw_rad, queries[i].goal.x(),
                  queries[i].goal.y());
      if (verbose && !r.ok() && !r.metrics.collision_free) {
        const auto& spline = r.trajectory.spline;
        const double t = r.metrics.first_collision_time_s;
        const auto p = spline.position(t);
        std::printf("    collision at t %.3f p %.3f %.3f %.3f dist %.3f (segment %d of %d)\n", t,
                    p.x(), p.y(), p.z(), env.distance_m(p), spline.segment_at(t),
                    spline.segment_count());
        const int k = spline.segment_at(t);
        for (int j = std::max(0, k - 2); j < std::min<int>(spline.control_points().size(), k + 6); ++j) {
          const auto& q = spline.control_points()[j];
          std::printf("      q%d %.3f %.3f %.3f d %.3f\n", j, q.x(), q.y(), q.z(), env.distance_m(q));
        }
      }
    }
  }
  std::printf("%-15s | %5.1f %% | %7.2f %7.2f | %7.2f %7.2f | %7.2f %7.2f | %7.2f %7.2f | %6.0f | %3d\n",
              name.c_str(), 100.0 * solved / queries.size(), percentile(search_ms, 0.5),
              percentile(search_ms, 0.95), percentile(opt_ms, 0.5), percentile(opt_ms, 0.95),
              percentile(total_ms, 0.5), percentile(total_ms, 0.95), percentile(cpu_ms, 0.5),
              percentile(cpu_ms, 0.95), percentile(expansions, 0.5),
              air);
}

/// Query i drives leg i % legs (start -> goal 0 -> goal 1 ...), start and goal perturbed by up
/// to 0.3 m and the yaw by up to 0.3 rad (leg 0: the scenario's yaw, later legs: facing the goal).
std::vector<Query> leg_queries(const hyfcq::Scenario& s, const hp::EnvironmentQuery& env, int count,
                               uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(-0.3, 0.3);
  std::vector<Query> q;
  const int legs = static_cast<int>(s.goals_m.size());
  for (int i = 0; i < count; ++i) {
    const int leg = i % legs;
    const Eigen::Vector3d from = leg == 0 ? s.start.position_m : s.goals_m[leg - 1];
    const Eigen::Vector3d to = s.goals_m[leg];
    const double yaw = leg == 0 ? s.start.yaw_rad : std::atan2(to.y() - from.y(), to.x() - from.x());
    Query x;
    x.start.position_m = from + Eigen::Vector3d(d(rng), d(rng), 0.0);
    x.start.yaw_rad = yaw + d(rng);
    x.goal = to + Eigen::Vector3d(d(rng), d(rng), 0.0);
    if (env.is_occupied(x.start.position_m)) x.start.position_m = from;
    if (env.is_occupied(x.goal)) x.goal = to;
    q.push_back(x);
  }
  return q;
}

std::vector<Query> field_queries(const hp::EnvironmentQuery& env, int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> cx(env.bounds_min_m().x() + 1.0, env.bounds_max_m().x() - 1.0);
  std::uniform_real_distribution<double> cy(env.bounds_min_m().y() + 1.0, env.bounds_max_m().y() - 1.0);
  std::uniform_real_distribution<double> yaw(-hyfcq::kPi, hyfcq::kPi);
  auto free_point = [&]() {
    for (;;) {
      const Eigen::Vector3d p(cx(rng), cy(rng), 0.0);
      if (env.distance_m(p) > 0.6) return p;
    }
  };
  std::vector<Query> q;
  while (static_cast<int>(q.size()) < count) {
    Query x;
    x.start.position_m = free_point();
    x.start.yaw_rad = yaw(rng);
    x.goal = free_point();
    if ((x.goal - x.start.position_m).norm() < 8.0) continue;
    q.push_back(x);
  }
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  int queries = 100;
  bool verbose = false;
  hp::PlannerConfig config;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "-v") == 0) {
      verbose = true;
    } else if (std::strcmp(argv[i], "tabv") == 0) {
      config.search.variant = hp::PlannerVariant::kTabv;
    } else if (std::strcmp(argv[i], "hyfcq") == 0) {
      config.search.variant = hp::PlannerVariant::kHyfcq;
    } else if (const char* eq = std::strchr(argv[i], '=')) {
      const std::string key(argv[i], static_cast<size_t>(eq - argv[i]));
      const double value = std::atof(eq + 1);
      auto& sc = config.search;
      auto& oc = config.optimizer;
      if (key == "air_cost") sc.air_cost = value;
      else if (key == "transition_cost") sc.transition_cost = value;
      else if (key == "heuristic_weight") sc.heuristic_weight = value;
      else if (key == "ground_connectivity") sc.ground_connectivity_weight = value;
      else if (key == "cut_off_full") sc.cut_off_full_m = value;
      else if (key == "cut_off_ramp") sc.cut_off_ramp_m = value;
      else if (key == "alpha") sc.min_forward_input_steps = static_cast<int>(value);
      else if (key == "r") sc.input_resolution = static_cast<int>(value);
      else if (key == "tau") sc.primitive_duration_s = value;
      else if (key == "shot_trigger") sc.shot_trigger_distance_m = value;
      else if (key == "resolution") sc.resolution_m = value;
      else if (key == "yaw_bins") sc.yaw_bin_count = static_cast<int>(value);
      else if (key == "clearance_weight") oc.clearance_weight = value;
      else if (key == "clearance") oc.clearance_m = value;
      else if (key == "smoothness_weight") oc.smoothness_weight = value;
      else if (key == "feasibility_weight") oc.feasibility_weight = value;
      else if (key == "curvature_weight") oc.curvature_weight = value;
      else if (key == "max_evaluations") oc.max_evaluations = static_cast<int>(value);
      else {
        std::fprintf(stderr, "unknown key %s\n", key.c_str());
        return 2;
      }
    } else {
      queries = std::max(1, std::atoi(argv[i]));
    }
  }
  const hp::HybridPlanner planner(config);
  std::printf("variant %s, %d queries per layout, v_max %.1f a_max %.1f\n",
              config.search.variant == hp::PlannerVariant::kHyfcq ? "hyfcq" : "tabv", queries,
              config.search.max_velocity_mps, config.search.max_acceleration_mps2);
  std::printf("%-15s | success | search ms med/p95 | optim. ms med/p95 | total ms med/p95 | "
              "total CPU ms med/p95 | med exp | air\n", "layout");
  std::vector<hyfcq::Scenario> scenes{hp::scenes::block_and_wall(), hp::scenes::two_channels(),
                                      hp::scenes::random_field(7)};
  const char* source = "built in code (test/planning_scenes.hpp)";
  try {
    const std::string dir = std::string(HYFCQ_SOURCE_DIR) + "/config/scenarios/";
    scenes = {hyfcq::load_scenario(dir + "scene1_block_wall.yaml"),
              hyfcq::load_scenario(dir + "scene2_channels.yaml"),
              hyfcq::load_scenario(dir + "random_field.yaml")};
    source = "config/scenarios/*.yaml";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scenario files not loaded (%s); using the built-in scenes\n", e.what());
  }
  std::printf("scenes: %s\n", source);
  for (size_t k = 0; k < scenes.size(); ++k) {
    const hp::ScenarioEnvironment env(scenes[k], kInflationM);
    const auto q = k + 1 < scenes.size() ? leg_queries(scenes[k], env, queries, k + 1)
                                         : field_queries(env, queries, k + 1);
    run_layout(scenes[k].name, env, q, planner, verbose);
  }
  return 0;
}
