// talker: publishes hyfcq_msgs::Ping on "ping" at a fixed rate (diagnostics and tests).
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::diagnostics {

namespace rt = hyfcq::runtime;

class Talker final : public rt::Component {
 public:
  explicit Talker(rt::Node& node)
      : node_(node),
        rate_hz_(node.params().declare_double("rate_hz", 10.0, {0.1, 10000.0}, "Hz",
                                              "publish rate")),
        payload_bytes_(node.params().declare_int("payload_bytes", 16, {0, 64 << 20}, "B",
                                                 "padding bytes per message")),
        count_(node.params().declare_int("count", 0, {0, 1e12}, "", "messages to send; 0 = forever")),
        pub_(node.create_publisher(rt::topics::kPing)) {
    timer_ = node.create_timer(static_cast<int64_t>(1e9 / rate_hz_), [this] { tick(); });
  }

 private:
  void tick() {
    if (count_ > 0 && static_cast<int64_t>(seq_) >= count_) return;
    hyfcq_msgs::msg::Ping ping;
    ping.seq(seq_++);
    ping.sent_ns(node_.now_ns());
    ping.payload().assign(static_cast<size_t>(payload_bytes_), 0x5a);
    pub_.publish(std::move(ping));
    if (seq_ == 1 || seq_ % 100 == 0) node_.logger().debug("sent {}", seq_);
  }

  rt::Node& node_;
  double rate_hz_;
  int64_t payload_bytes_;
  int64_t count_;
  uint64_t seq_{0};
  rt::Publisher<hyfcq_msgs::msg::Ping> pub_;
  rt::TimerHandle timer_;
};

}  // namespace hyfcq::diagnostics

HYFCQ_REGISTER_COMPONENT(hyfcq::diagnostics::Talker, "talker")
