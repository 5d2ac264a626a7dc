// tracking_recorder: judges ground tracking of the analytic reference against vehicle_sim's
// ground truth (sim_status): x-y position error and wrapped yaw error versus the reference at
// the same time (paper Table II: E_ap, E_mp, E_ay, E_my), twice:
//   E_ap, E_mp, E_ay, E_my                the whole run: from the moment the reference starts
//                                         from rest, through lead-in, curve and lead-out, to the
//                                         end of the run `settle_s` after it stopped (the robot
//                                         stops too);
//   E_ap_curve, ... E_my_curve            the curve proper only (no lead-in / lead-out).
// Ends the run `settle_s` after the reference stops and writes a metrics JSON (and a CSV).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <vector>

#include "curve_params.hpp"
#include "hyfcq/common/attitude.hpp"
#include "hyfcq/common/msg_conversions.hpp"
#include "hyfcq/metrics/tracking_metrics.hpp"
#include "hyfcq/runtime/component.hpp"
#include "hyfcq/topics/topics.hpp"

namespace hyfcq::experiments {

namespace rt = hyfcq::runtime;
namespace m = hyfcq_msgs::msg;

class TrackingRecorder final : public rt::Component {
 public:
  explicit TrackingRecorder(rt::Node& node)
      : node_(node),
        curve_(declare_curve(node.params())),
        out_file_(node.params().declare_string("out_file", "out/tracking_metrics.json",
                                               "metrics JSON written at shutdown ('' = none)")),
        csv_file_(node.params().declare_string("csv_file", "", "per-sample CSV ('' = none)")),
        settle_s_(node.params().declare_double("settle_s", 1.0, {0.0, 60.0}, "s",
                                               "run on this long after the reference stops")),
        exit_when_done_(node.params().declare_bool("exit_when_done", true,
                                                   "end the process after the reference")),
        sim_sub_(node.create_subscription(rt::topics::kSimStatus,
                                          [this](const m::SimStatus& s) { on_sim(s); })),
        command_sub_(node.create_subscription(rt::topics::kGroundCommand,
                                              [this](const m::ActuatorCommand& c) {
                                                throttle_ = c.throttle();
                                                yaw_rate_cmd_radps_ = c.body_rates_radps().z();
                                              })) {
    start_ns_ = node.now_ns();
  }

  ~TrackingRecorder() override { write(); }

 private:
  struct Row {
    double t_s, x, y, yaw, ref_x, ref_y, ref_yaw;
    double speed_mps, ref_speed_mps, throttle, yaw_rate_cmd_radps;
    bool in_curve;
  };

  void on_sim(const m::SimStatus& s) {
    // The reference at the time of the ground truth (its stamp), not at the time it arrived.
    const int64_t stamp_ns = s.header().stamp_ns() > 0 ? s.header().stamp_ns() : node_.now_ns();
    const double t_s = (stamp_ns - start_ns_) / 1e9;
    max_delivery_delay_s_ = std::max(max_delivery_delay_s_, (node_.now_ns() - stamp_ns) / 1e9);
    collisions_ = s.collision_count();
    const ReferenceSample r = curve_.sample(t_s);
    const Eigen::Vector3d p = to_eigen(s.true_position_m());
    const double yaw = yaw_of(to_eigen(s.true_orientation()).normalized());
    if (t_s >= curve_.start_time_s() && !done_) {
      whole_.add(r.position_m, p, r.yaw_rad, yaw, /*ground=*/true);
      if (r.in_curve) curve_only_.add(r.position_m, p, r.yaw_rad, yaw, /*ground=*/true);
      if (rows_.size() < 100000) {
        rows_.push_back({t_s, p.x(), p.y(), yaw, r.position_m.x(), r.position_m.y(), r.yaw_rad,
                         to_eigen(s.true_velocity_mps()).head<2>().norm(), r.speed_mps, throttle_,
                         yaw_rate_cmd_radps_, r.in_curve});
      }
    }
    if (exit_when_done_ && !done_ && t_s > curve_.end_time_s() + settle_s_) {
      done_ = true;
      node_.request_shutdown("reference finished", 0);
    }
  }

  void write() {
    if (!csv_file_.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(std::filesystem::path(csv_file_).parent_path(), ec);
      std::ofstream csv(csv_file_);
      csv << "t_s,x,y,yaw,ref_x,ref_y,ref_yaw,speed_mps,ref_speed_mps,throttle,yaw_rate_cmd_radps,in_curve\n"
          << std::setprecision(6);
      for (const Row& r : rows_) {
        csv << r.t_s << "," << r.x << "," << r.y << "," << r.yaw << "," << r.ref_x << "," << r.ref_y
            << "," << r.ref_yaw << "," << r.speed_mps << "," << r.ref_speed_mps << "," << r.throttle
            << "," << r.yaw_rate_cmd_radps << "," << (r.in_curve ? 1 : 0) << "\n";
      }
    }
    if (out_file_.empty()) return;
    std::error_code ec;
    std::filesystem::create_directories(std::filesystem::path(out_file_).parent_path(), ec);
    std::ofstream json(out_file_);
    json << std::setprecision(6) << "{\"shape\": \"" << curve_.config().shape << "\", \"completed\": "
         << (done_ ? "true" : "false") << ", \"E_ap\": " << whole_.e_ap_m() << ", \"E_mp\": "
         << whole_.e_mp_m() << ", \"E_ay\": " << whole_.e_ay_rad() << ", \"E_my\": "
         << whole_.e_my_rad() << ", \"samples\": " << whole_.samples()
         << ", \"whole_duration_s\": " << curve_.end_time_s() + settle_s_ - curve_.start_time_s()
         << ", \"E_ap_curve\": " << curve_only_.e_ap_m() << ", \"E_mp_curve\": " << curve_only_.e_mp_m()
         << ", \"E_ay_curve\": " << curve_only_.e_ay_rad() << ", \"E_my_curve\": " << curve_only_.e_my_rad()
         << ", \"samples_curve\": " << curve_only_.samples()
         << ", \"duration_s\": " << curve_.curve_end_time_s() - curve_.curve_start_time_s()
         << ", \"collisions\": " << collisions_ << ", \"distance_m\": " << curve_.total_distance_m()
         << ", \"lead_in_m\": " << curve_.config().lead_in_m << ", \"curve_seed\": " << curve_.config().seed
         << ", \"max_truth_delivery_delay_s\": " << max_delivery_delay_s_ << "}\n";
  }

  rt::Node& node_;
  ReferenceCurve curve_;
  std::string out_file_;
  std::string csv_file_;
  double settle_s_;
  bool exit_when_done_;
  int64_t start_ns_{0};
  bool done_{false};
  uint32_t collisions_{0};
  metrics::TrackingMetrics whole_;       ///< start from rest to the end of the run (headline)
  metrics::TrackingMetrics curve_only_;  ///< on the curve proper
  std::vector<Row> rows_;
  double max_delivery_delay_s_{0.0};  ///< largest (arrival - stamp) of sim_status seen
  double throttle_{0.0};           ///< last ground_command (for the CSV)
  double yaw_rate_cmd_radps_{0.0};
  rt::SubscriptionPtr<m::SimStatus> sim_sub_;
  rt::SubscriptionPtr<m::ActuatorCommand> command_sub_;
};

}  // namespace hyfcq::experiments

HYFCQ_REGISTER_COMPONENT(hyfcq::experiments::TrackingRecorder, "tracking_recorder")
