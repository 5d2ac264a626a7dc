// reference_player: publishes an analytic ground reference (circle / lemniscate, paper Table II)
// as ground_setpoint (position, velocity, yaw along the curve) at a fixed rate, and selects the
// ground tracker (active_tracker = 1). Before the start time and after the end the setpoint
// rests at the curve's first / last point (zero velocity, hold while at rest).
#include <cmath>

#include "curve_params.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::experiments {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;

class ReferencePlayer final : public rt::Component {
 public:
  explicit ReferencePlayer(rt::Node& node)
      : node_(node),
        curve_(declare_curve(node.params())),
        rate_hz_(node.params().declare_double("rate_hz", 100.0, {1.0, 1000.0}, "Hz", "setpoint rate")),
        hold_at_rest_(node.params().declare_bool("hold_at_rest", true,
                                                 "setpoint.hold before the start and after the end")),
        setpoint_pub_(node.create_publisher(rt::topics::kGroundSetpoint)),
        active_pub_(node.create_publisher(rt::topics::kActiveTracker)) {
    start_ns_ = node.now_ns();
    timer_ = node.create_timer(static_cast<int64_t>(std::llround(1e9 / rate_hz_)), [this] { tick(); });
    node.logger().info("{} reference: {:.2f} m at up to {:.2f} m/s, from {:.1f} s to {:.1f} s",
                       curve_.config().shape, curve_.total_distance_m(), curve_.config().v_max_mps,
                       curve_.start_time_s(), curve_.end_time_s());
  }

 private:
  void tick() {
    const int64_t now = node_.now_ns();
    const double t_s = (now - start_ns_) / 1e9;
    const ReferenceSample r = curve_.sample(t_s);
    m::ActiveTracker active;
    active.header().stamp_ns(now);
    active.tracker(m::TRACKER_GROUND);
    active_pub_.publish(active);
    m::GroundSetpoint sp;
    sp.header(make_header(now, static_cast<uint32_t>(setpoint_pub_.published()), "world"));
    sp.position_m(to_msg(r.position_m));
    sp.velocity_mps(to_msg(r.velocity_mps));
    sp.yaw_rad(r.yaw_rad);
    sp.hold(hold_at_rest_ && (t_s < curve_.start_time_s() || t_s > curve_.end_time_s()));
    setpoint_pub_.publish(std::move(sp));
  }

  rt::Node& node_;
  ReferenceCurve curve_;
  double rate_hz_;
  bool hold_at_rest_;
  int64_t start_ns_{0};
  rt::Publisher<m::GroundSetpoint> setpoint_pub_;
  rt::Publisher<m::ActiveTracker> active_pub_;
  rt::TimerHandle timer_;
};

}  // namespace hyfcq::experiments

HYFCQ_REGISTER_COMPONENT(hyfcq::experiments::ReferencePlayer, "reference_player")
