// goal_sequencer: sends a scenario's goals to the mode manager one after the other (the next
// when MissionStatus reports GOAL_REACHED for the current one) and, when asked, ends the run
// after the last goal (exit 0, after `exit_delay_s`) or after a timeout (exit 3).
#include <filesystem>

#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/common/scenario.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::mission_monitor {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;

class GoalSequencer final : public rt::Component {
 public:
  explicit GoalSequencer(rt::Node& node)
      : node_(node),
        scenario_file_(node.params().declare_string("scenario_file", "config/scenarios/scene1_block_wall.yaml",
                                                    "scenario whose goals_m are sent")),
        start_delay_s_(node.params().declare_double("start_delay_s", 3.0, {0.0, 600.0}, "s",
                                                    "wait before the first goal (arming, map)")),
        exit_when_done_(node.params().declare_bool("exit_when_done", true,
                                                   "end the process after the last goal")),
        exit_delay_s_(node.params().declare_double(
            "exit_delay_s", 0.0, {0.0, 600.0}, "s",
            "with exit_when_done: keep the run going this long after the last goal (the vehicle at rest, "
            "e.g. so a fault campaign sees a restart after an early goal)")),
        timeout_s_(node.params().declare_double("timeout_s", 300.0, {0.0, 1e6}, "s",
                                                "end the run with exit code 3 after this; 0 = never")),
        scenario_(load_scenario(scenario_file_)),
        goal_pub_(node.create_publisher(rt::topics::kGoal)),
        status_sub_(node.create_subscription(rt::topics::kMissionStatus,
                                             [this](const m::MissionStatus& s) { on_status(s); })) {
    if (scenario_.goals_m.empty()) {
      throw std::runtime_error("scenario '" + scenario_file_ + "' has no goals_m");
    }
    start_ns_ = node.now_ns();
    timer_ = node.create_timer(100 * rt::kNsPerMs, [this] { tick(); });
  }

 private:
  void send(size_t index) {
    m::Goal goal;
    goal.header().stamp_ns(node_.now_ns());
    goal.header().frame_id("world");
    goal.goal_id(static_cast<uint32_t>(index + 1));
    goal.position_m(to_msg(scenario_.goals_m[index]));
    goal_pub_.publish(goal);
    sent_ = static_cast<int>(index);
    node_.logger().info("goal {} of {}: ({:.2f}, {:.2f}, {:.2f})", index + 1, scenario_.goals_m.size(),
                        scenario_.goals_m[index].x(), scenario_.goals_m[index].y(), scenario_.goals_m[index].z());
  }

  void tick() {
    const double elapsed_s = (node_.now_ns() - start_ns_) / 1e9;
    if (sent_ < 0 && elapsed_s >= start_delay_s_) send(0);
    if (all_reached_ns_ >= 0 && !done_ && node_.now_ns() - all_reached_ns_ >= exit_delay_ns()) {
      done_ = true;
      node_.request_shutdown("all " + std::to_string(scenario_.goals_m.size()) + " goal(s) reached", 0);
    }
    if (timeout_s_ > 0 && elapsed_s > timeout_s_ && !done_ && all_reached_ns_ < 0) {
      done_ = true;
      node_.request_shutdown("mission timed out after " + std::to_string(timeout_s_) + " s", 3);
    }
  }

  void on_status(const m::MissionStatus& s) {
    if (sent_ < 0 || done_) return;
    const bool reached = mission_state_of(s) == MissionState::kGoalReached && s.goal_id() == static_cast<uint32_t>(sent_ + 1);
    if (!reached) return;
    if (static_cast<size_t>(sent_ + 1) < scenario_.goals_m.size()) {
      send(static_cast<size_t>(sent_ + 1));
    } else if (exit_when_done_ && all_reached_ns_ < 0) {
      all_reached_ns_ = node_.now_ns();
      if (exit_delay_s_ > 0) {
        node_.logger().info("all {} goal(s) reached; ending the run in {:.1f} s", scenario_.goals_m.size(),
                            exit_delay_s_);
      }
      tick();
    }
  }

  int64_t exit_delay_ns() const { return static_cast<int64_t>(exit_delay_s_ * 1e9); }

  rt::Node& node_;
  std::string scenario_file_;
  double start_delay_s_;
  bool exit_when_done_;
  double exit_delay_s_;
  double timeout_s_;
  Scenario scenario_;
  int64_t start_ns_{0};
  int sent_{-1};
  int64_t all_reached_ns_{-1};  ///< when the last goal was reached (node time), -1 before
  bool done_{false};
  rt::Publisher<m::Goal> goal_pub_;
  rt::SubscriptionPtr<m::MissionStatus> status_sub_;
  rt::TimerHandle timer_;
};

}  // namespace hyfcq::mission_monitor

HYFCQ_REGISTER_COMPONENT(hyfcq::mission_monitor::GoalSequencer, "goal_sequencer")
