// mission_monitor: watches a (simulated) mission from the outside: prints progress lines,
// records ground truth against the reference trajectory, and at shutdown prints a summary
// and writes <out_dir>/<prefix>.csv (for plots) and <prefix>_metrics.json.
// Errors are measured against vehicle_sim's ground truth (SimStatus), not the odometry,
// and only while a tracker follows the trajectory (CRAWL_TRACKING / FLY_TRACKING).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "hyfcq/common/attitude.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/metrics/sample_summary.hpp"
#include "hyfcq/metrics/tracking_metrics.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::mission_monitor {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;

namespace {
std::string fmt(double v, int precision = 2) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << v;
  return out.str();
}
}  // namespace

class MissionMonitor final : public rt::Component {
 public:
  explicit MissionMonitor(rt::Node& node)
      : node_(node),
        out_dir_(node.params().declare_string("out_dir", "out", "directory for CSV and JSON")),
        prefix_(node.params().declare_string("prefix", "mission", "file name prefix")),
        progress_period_s_(node.params().declare_double("progress_period_s", 1.0, {0.1, 60.0}, "s",
                                                        "period of progress lines")),
        write_files_(node.params().declare_bool("write_files", true, "write CSV and JSON at shutdown")),
        status_sub_(node.create_subscription(rt::topics::kMissionStatus,
                                             [this](const m::MissionStatus& s) { on_status(s); })),
        sim_sub_(node.create_subscription(rt::topics::kSimStatus,
                                          [this](const m::SimStatus& s) { on_sim(s); })),
        traj_sub_(node.create_subscription(rt::topics::kTrajectory,
                                           [this](const m::Trajectory& t) { on_trajectory(t); })),
        planner_sub_(node.create_subscription(rt::topics::kPlannerStatus,
                                              [this](const m::PlannerStatus& s) { on_planner(s); })) {
    start_ns_ = node.now_ns();
    timer_ = node.create_timer(static_cast<int64_t>(progress_period_s_ * 1e9), [this] { progress(); });
  }

  ~MissionMonitor() override { finish(); }

 private:
  struct Row {
    double t_s;
    std::string state;  ///< name (the CSV's column)
    Eigen::Vector3d p;
    Eigen::Vector3d ref;
    double yaw;
    bool tracking;
  };

  double t_s(int64_t ns) const { return (ns - start_ns_) / 1e9; }

  void on_status(const m::MissionStatus& s) {
    const std::optional<MissionState> state = mission_state_of(s);
    if (!state) {
      if (unknown_states_++ == 0) {
        node_.logger().warn("mission_status state code {} is no mission state: ignored",
                            static_cast<int>(s.state()));
      }
      return;
    }
    if (state != state_) {
      const std::string to = to_string(*state);
      if (state_) {
        transitions_.push_back(fmt(t_s(node_.now_ns()), 2) + " s " + state_name() + " -> " + to +
                               (s.reason().empty() ? "" : " (" + s.reason() + ")"));
        std::cout << "[" << fmt(t_s(node_.now_ns()), 1) << " s] " << state_name() << " -> " << to
                  << (s.reason().empty() ? "" : ": " + s.reason()) << std::endl;
      }
      state_ = state;
      if (state_ == MissionState::kGoalReached) {
        ++goals_reached_;
        goal_time_s_ = t_s(node_.now_ns());
      }
    }
    distance_to_go_m_ = s.distance_to_goal_m();
    has_goal_ = s.has_goal();
  }

  void on_trajectory(const m::Trajectory& t) {
    try {
      trajectory_ = trajectory_from_msg(t);
      ++trajectories_;
    } catch (const std::exception& e) {
      node_.logger().warn("ignoring an invalid trajectory: {}", e.what());
    }
  }

  void on_planner(const m::PlannerStatus& s) {
    if (s.reason() == "heartbeat") return;
    planning_ms_.push_back(s.search_time_ms() + s.optimization_time_ms());
    if (s.status() != m::PLANNER_STATUS_SOLVED) ++planner_failures_;
    if (s.map_replan()) {
      ++map_replans_;
      // The depth frame behind the map (its stamp) to the re-plan's answer, on the node clock.
      if (s.status() == m::PLANNER_STATUS_SOLVED && s.map_stamp_ns() > 0) {
        map_replan_latency_ms_.push_back((s.header().stamp_ns() - s.map_stamp_ns()) / 1e6);
      }
    }
  }

  void on_sim(const m::SimStatus& s) {
    const Eigen::Vector3d p = to_eigen(s.true_position_m());
    if (has_position_) path_length_m_ += (p - position_).norm();
    has_position_ = true;
    position_ = p;
    collisions_ = s.collision_count();
    Row row{t_s(node_.now_ns()), state_name(), p, Eigen::Vector3d::Constant(std::nan("")),
            yaw_of(to_eigen(s.true_orientation())), false};
    const bool tracking = state_ == MissionState::kCrawlTracking || state_ == MissionState::kFlyTracking;
    if (trajectory_) {
      const double tau = (node_.now_ns() - trajectory_->start_time_ns) / 1e9;
      if (tau >= 0.0) {
        row.ref = trajectory_->spline.position(tau);
        if (tracking && tau <= trajectory_->spline.duration_s()) {
          metrics_.add_position(row.ref, p, state_ == MissionState::kCrawlTracking);
          row.tracking = true;
        }
      }
    }
    if (rows_.size() < kMaxRows) rows_.push_back(row);
  }

  void progress() {
    std::cout << "[" << fmt(t_s(node_.now_ns()), 1) << " s] " << std::left << std::setw(17)
              << (state_ ? state_name() : "(no status)") << std::right << " pos (" << fmt(position_.x())
              << ", " << fmt(position_.y()) << ", " << fmt(position_.z()) << ")"
              << (has_goal_ ? "  to go " + fmt(distance_to_go_m_) + " m" : "")
              << "  E_ap " << fmt(metrics_.e_ap_m(), 3) << " m" << std::endl;
  }

  void finish() {
    const double total_s = t_s(node_.now_ns());
    const bool success = goals_reached_ > 0 && state_ == MissionState::kGoalReached && collisions_ == 0;
    double plan_mean = 0, plan_max = 0;
    for (double v : planning_ms_) {
      plan_mean += v;
      plan_max = std::max(plan_max, v);
    }
    if (!planning_ms_.empty()) plan_mean /= planning_ms_.size();
    std::cout << "\n== mission summary\n"
              << "success          " << (success ? "yes" : "no") << " (final state "
              << (state_ ? state_name() : "none") << ", goals reached " << goals_reached_ << ")\n"
              << "time             " << fmt(goal_time_s_ > 0 ? goal_time_s_ : total_s, 2) << " s"
              << (goal_time_s_ > 0 ? " to the goal" : " (goal not reached)") << "\n"
              << "tracking error   E_ap " << fmt(metrics_.e_ap_m(), 3) << " m, E_mp "
              << fmt(metrics_.e_mp_m(), 3) << " m over " << metrics_.samples() << " samples\n"
              << "collisions       " << collisions_ << "\n"
              << "transitions      " << transitions_.size() << "\n";
    for (const auto& t : transitions_) std::cout << "  " << t << "\n";
    std::cout << "planning         " << planning_ms_.size() << " plan(s), mean " << fmt(plan_mean, 1)
              << " ms, max " << fmt(plan_max, 1) << " ms\n";
    const metrics::SampleSummary latency = metrics::summarize_samples(map_replan_latency_ms_);
    const auto ms = [&latency](double v) { return fmt(latency.n > 0 ? v : 0.0, 1); };
    std::cout << "path             " << fmt(path_length_m_, 2) << " m\n"
              << "map re-plans     " << map_replans_ << " (depth frame -> trajectory: mean "
              << ms(latency.mean) << " ms, p95 " << ms(latency.p95) << " ms, max "
              << ms(latency.max) << " ms)\n";
    if (unknown_states_ > 0) {
      std::cout << "ignored          " << unknown_states_
                << " mission_status sample(s) with a state code that is no mission state\n";
    }
    if (!write_files_) return;
    std::error_code ec;
    std::filesystem::create_directories(out_dir_, ec);
    const std::string csv_path = out_dir_ + "/" + prefix_ + ".csv";
    std::ofstream csv(csv_path);
    csv << "t_s,state,x,y,z,ref_x,ref_y,ref_z,yaw,tracking\n";
    for (const Row& r : rows_) {
      csv << fmt(r.t_s, 3) << "," << r.state << "," << fmt(r.p.x(), 4) << "," << fmt(r.p.y(), 4) << ","
          << fmt(r.p.z(), 4) << "," << r.ref.x() << "," << r.ref.y() << "," << r.ref.z() << ","
          << fmt(r.yaw, 4) << "," << (r.tracking ? 1 : 0) << "\n";
    }
    const std::string json_path = out_dir_ + "/" + prefix_ + "_metrics.json";
    std::ofstream json(json_path);
    json << "{\"success\": " << (success ? "true" : "false") << ", \"final_state\": \""
         << state_name() << "\", \"goals_reached\": " << goals_reached_
         << ", \"time_s\": " << fmt(goal_time_s_ > 0 ? goal_time_s_ : total_s, 3)
         << ", \"E_ap\": " << fmt(metrics_.e_ap_m(), 4)
         << ", \"E_mp\": " << fmt(metrics_.e_mp_m(), 4) << ", \"samples\": " << metrics_.samples()
         << ", \"collisions\": " << collisions_ << ", \"transitions\": " << transitions_.size()
         << ", \"trajectories\": " << trajectories_
         << ", \"planner_failures\": " << planner_failures_
         << ", \"planning_ms_mean\": " << fmt(plan_mean, 2)
         << ", \"planning_ms_max\": " << fmt(plan_max, 2)
         << ", \"path_length_m\": " << fmt(path_length_m_, 3)
         << ", \"map_replans\": " << map_replans_ << ", \"map_replan_latency_ms\": [";
    for (size_t i = 0; i < map_replan_latency_ms_.size(); ++i) {
      json << (i ? ", " : "") << fmt(map_replan_latency_ms_[i], 1);
    }
    json << "]}\n";
    std::cout << "wrote " << csv_path << " and " << json_path << std::endl;
  }

  static constexpr size_t kMaxRows = 200000;

  rt::Node& node_;
  std::string out_dir_;
  std::string prefix_;
  double progress_period_s_;
  bool write_files_;
  int64_t start_ns_{0};
  std::optional<MissionState> state_;  ///< last state on mission_status
  uint64_t unknown_states_{0};          ///< statuses with a code that is no mission state
  std::string state_name() const { return state_ ? to_string(*state_) : ""; }
  bool has_goal_{false};
  double distance_to_go_m_{0.0};
  int goals_reached_{0};
  double goal_time_s_{0.0};
  uint32_t collisions_{0};
  int trajectories_{0};
  int planner_failures_{0};
  Eigen::Vector3d position_{Eigen::Vector3d::Zero()};
  bool has_position_{false};
  double path_length_m_{0.0};                  ///< true path, summed over the sim_status samples
  int map_replans_{0};                         ///< the planner's own re-plans after a map change
  std::vector<double> map_replan_latency_ms_;  ///< depth frame stamp -> re-plan answer
  std::optional<HybridTrajectory> trajectory_;
  std::vector<std::string> transitions_;
  std::vector<double> planning_ms_;
  std::vector<Row> rows_;
  metrics::TrackingMetrics metrics_;
  rt::SubscriptionPtr<m::MissionStatus> status_sub_;
  rt::SubscriptionPtr<m::SimStatus> sim_sub_;
  rt::SubscriptionPtr<m::Trajectory> traj_sub_;
  rt::SubscriptionPtr<m::PlannerStatus> planner_sub_;
  rt::TimerHandle timer_;
};

}  // namespace hyfcq::mission_monitor

HYFCQ_REGISTER_COMPONENT(hyfcq::mission_monitor::MissionMonitor, "mission_monitor")
