// listener: counts hyfcq_msgs::Ping on "ping" and reports the count on "component_status".
// With `expect` > 0 it asks its process to exit (code 0) once that many arrived.
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::diagnostics {

namespace rt = hyfcq::runtime;

class Listener final : public rt::Component {
 public:
  explicit Listener(rt::Node& node)
      : node_(node),
        expect_(node.params().declare_int("expect", 0, {0, 1e12}, "",
                                          "exit after this many messages; 0 = never")),
        status_period_s_(node.params().declare_double("status_period_s", 0.5, {0.01, 60.0}, "s",
                                                      "status publish period")),
        status_pub_(node.create_publisher(rt::topics::kComponentStatus)),
        sub_(node.create_subscription(rt::topics::kPing,
                                      [this](const hyfcq_msgs::msg::Ping& p) { on_ping(p); })) {
    timer_ = node.create_timer(static_cast<int64_t>(status_period_s_ * 1e9), [this] { report(); });
  }

 private:
  void on_ping(const hyfcq_msgs::msg::Ping& ping) {
    ++received_;
    last_seq_ = ping.seq();
    if (expect_ > 0 && static_cast<int64_t>(received_) == expect_) {
      report();
      node_.request_shutdown("received " + std::to_string(received_) + " messages", 0);
    }
  }

  void report() {
    node_.logger().info("received {} message(s), last seq {}", received_, last_seq_);
    hyfcq_msgs::msg::ComponentStatus status;
    status.header().stamp_ns(node_.now_ns());
    status.component_name(node_.name());
    status.level(hyfcq_msgs::msg::COMPONENT_LEVEL_OK);
    status.message("listening");
    status.counter_names({"received", "last_seq"});
    status.counter_values({received_, last_seq_});
    status_pub_.publish(std::move(status));
  }

  rt::Node& node_;
  int64_t expect_;
  double status_period_s_;
  uint64_t received_{0};
  uint64_t last_seq_{0};
  rt::Publisher<hyfcq_msgs::msg::ComponentStatus> status_pub_;
  rt::SubscriptionPtr<hyfcq_msgs::msg::Ping> sub_;
  rt::TimerHandle timer_;
};

}  // namespace hyfcq::diagnostics

HYFCQ_REGISTER_COMPONENT(hyfcq::diagnostics::Listener, "listener")
