// px4_check: the bring-up check of the live PX4 link (`hyfcq-px4_check`, see the README's
// "Bring-up on the real robot"). Listens to PX4's uXRCE-DDS topics for `check_duration_s`,
// then prints one PASS/FAIL line per item (topics and rates, time sync, frames, status; see
// hyfcq/actuator_bridge/px4_link_check.hpp), writes them to `report_file` if set, and exits with 0 when
// everything passed, 1 otherwise. It sends nothing to PX4.
#include <fstream>
#include <iostream>
#include <string>

#include "hyfcq/actuator_bridge/px4_link_check.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/runtime/topic_namespace.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::actuator_bridge {
namespace {

namespace rt = hyfcq::runtime;
namespace px4m = px4_msgs::msg;

}  // namespace

/// The check component (see the file comment).
class Px4Check final : public rt::Component {
 public:
  explicit Px4Check(rt::Node& node)
      : node_(node),
        px4_topic_(node.params().declare_string(
            "px4_namespace", "", "PX4 uXRCE-DDS namespace, as the bridge's px4_namespace")),
        report_file_(node.params().declare_string("report_file", "",
                                                  "also write the report here ('' = no)")),
        check_(declare_config(node.params())) {
    status_sub_ = node.create_subscription(
        px4_topic_(rt::topics::kPx4Status), [this](const px4m::VehicleStatus& m) {
          check_.on_status(m.timestamp(), node_.now_ns(), m.failsafe(), m.pre_flight_checks_pass(),
                           m.arming_state(), m.nav_state());
        });
    odometry_sub_ = node.create_subscription(
        px4_topic_(rt::topics::kPx4Odometry), [this](const px4m::VehicleOdometry& m) {
          check_.on_odometry(m.timestamp(), node_.now_ns(), m.pose_frame(), m.velocity_frame(),
                             m.q(), m.position(), m.velocity());
        });
    imu_sub_ = node.create_subscription(
        px4_topic_(rt::topics::kPx4SensorCombined), [this](const px4m::SensorCombined& m) {
          check_.on_imu(m.timestamp(), node_.now_ns(), m.accelerometer_m_s2());
        });
    start_ns_ = node.now_ns();
    node.post_after(duration_ns_, [this] { finish(); });
    node.logger().info("checking the PX4 link on rt/{}fmu/... for {} s",
                       px4_topic_.ns().empty() ? "" : px4_topic_.ns() + "/", duration_ns_ * 1e-9);
  }

 private:
  Px4LinkCheck declare_config(rt::Parameters& p) {
    Px4LinkCheckConfig c;
    p.bind("check_duration_s", c.window_s, {0.5, 600}, "s", "how long to listen");
    p.bind("min_status_hz", c.min_status_hz, {0.1, 100}, "Hz",
           "vehicle_status (PX4 v1.14: 2 Hz + on change)");
    p.bind("min_odometry_hz", c.min_odometry_hz, {1, 1000}, "Hz", "vehicle_odometry");
    p.bind("min_imu_hz", c.min_imu_hz, {1, 1000}, "Hz", "sensor_combined");
    p.bind("max_clock_offset_s", c.max_clock_offset_s, {0.001, 10}, "s",
           "|local clock - PX4 stamp|");
    duration_ns_ = rt::seconds_to_ns(c.window_s);
    return Px4LinkCheck(c);
  }

  void finish() {
    const double elapsed_s = (node_.now_ns() - start_ns_) * 1e-9;
    const std::vector<Px4CheckItem> items = check_.report(elapsed_s);
    const std::string text = Px4LinkCheck::format(items);
    std::cout << text << std::flush;
    if (!report_file_.empty()) {
      std::ofstream out(report_file_);
      out << text;
      if (!out) node_.logger().error("cannot write the report to {}", report_file_);
    }
    const bool ok = Px4LinkCheck::all_ok(items);
    node_.request_shutdown(ok ? "PX4 link check passed" : "PX4 link check failed", ok ? 0 : 1);
  }

  rt::Node& node_;
  rt::NamespacedTopics px4_topic_;
  std::string report_file_;
  int64_t duration_ns_{0};
  Px4LinkCheck check_;
  int64_t start_ns_{0};
  rt::SubscriptionPtr<px4m::VehicleStatus> status_sub_;
  rt::SubscriptionPtr<px4m::VehicleOdometry> odometry_sub_;
  rt::SubscriptionPtr<px4m::SensorCombined> imu_sub_;
};

}  // namespace hyfcq::actuator_bridge

HYFCQ_REGISTER_COMPONENT(hyfcq::actuator_bridge::Px4Check, "px4_check")
