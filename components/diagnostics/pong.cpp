// pong: answers every Ping on "ping" with the same Ping on "pong" (latency benchmark).
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::diagnostics {

namespace rt = hyfcq::runtime;

class Pong final : public rt::Component {
 public:
  explicit Pong(rt::Node& node)
      : pub_(node.create_publisher(rt::topics::kPong)),
        sub_(node.create_subscription(rt::topics::kPing,
                                      [this](const hyfcq_msgs::msg::Ping& p) { pub_.publish(p); })) {}

 private:
  rt::Publisher<hyfcq_msgs::msg::Ping> pub_;
  rt::SubscriptionPtr<hyfcq_msgs::msg::Ping> sub_;
};

}  // namespace hyfcq::diagnostics

HYFCQ_REGISTER_COMPONENT(hyfcq::diagnostics::Pong, "pong")
