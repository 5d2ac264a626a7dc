// heartbeat: publishes PlannerStatus on "planner_status" periodically. The topic has a
// liveliness lease, so readers see this process die (tests of QoS events).
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::diagnostics {

namespace rt = hyfcq::runtime;

class Heartbeat final : public rt::Component {
 public:
  explicit Heartbeat(rt::Node& node)
      : node_(node),
        period_s_(node.params().declare_double("period_s", 0.1, {0.001, 60.0}, "s", "publish period")),
        pub_(node.create_publisher(rt::topics::kPlannerStatus)) {
    timer_ = node.create_timer(static_cast<int64_t>(period_s_ * 1e9), [this] {
      hyfcq_msgs::msg::PlannerStatus s;
      s.header().stamp_ns(node_.now_ns());
      s.reason("heartbeat");
      pub_.publish(std::move(s));
    });
  }

 private:
  rt::Node& node_;
  double period_s_;
  rt::Publisher<hyfcq_msgs::msg::PlannerStatus> pub_;
  rt::TimerHandle timer_;
};

}  // namespace hyfcq::diagnostics

HYFCQ_REGISTER_COMPONENT(hyfcq::diagnostics::Heartbeat, "heartbeat")
