#include "hyfcq/actuator_bridge/px4_link_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hyfcq/px4/px4_types.hpp"

namespace hyfcq::actuator_bridge {
namespace {

constexpr double kGravityMps2 = 9.80665;

std::string fixed(double v, int digits) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << v;
  return o.str();
}

bool finite3(const std::array<float, 3>& a) {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

}  // namespace

Px4LinkCheck::Px4LinkCheck(Px4LinkCheckConfig config) : config_(config) {
  if (!(config_.window_s > 0.0) || !(config_.max_clock_offset_s > 0.0)) {
    throw std::invalid_argument("Px4LinkCheckConfig: window_s and max_clock_offset_s > 0");
  }
}

void Px4LinkCheck::on_status(uint64_t stamp_us, int64_t now_ns, bool failsafe,
                             bool preflight_pass, uint8_t arming_state, uint8_t nav_state) {
  ++status_count_;
  offsets_s_.push_back(static_cast<double>(now_ns) * 1e-9 - static_cast<double>(stamp_us) * 1e-6);
  any_failsafe_ = any_failsafe_ || failsafe;
  preflight_pass_ = preflight_pass;
  arming_state_ = arming_state;
  nav_state_ = nav_state;
}

void Px4LinkCheck::on_odometry(uint64_t stamp_us, int64_t now_ns, uint8_t pose_frame,
                               uint8_t velocity_frame, const std::array<float, 4>& q,
                               const std::array<float, 3>& position,
                               const std::array<float, 3>& velocity) {
  ++odometry_count_;
  offsets_s_.push_back(static_cast<double>(now_ns) * 1e-9 - static_cast<double>(stamp_us) * 1e-6);
  last_pose_frame_ = pose_frame;
  last_velocity_frame_ = velocity_frame;
  if (pose_frame != px4::kPoseFrameNed || (velocity_frame != px4::kVelocityFrameNed &&
                                           velocity_frame != px4::kVelocityFrameBodyFrd)) {
    ++bad_frames_;
  }
  const double qn = std::sqrt(static_cast<double>(q[0]) * q[0] + static_cast<double>(q[1]) * q[1] +
                              static_cast<double>(q[2]) * q[2] + static_cast<double>(q[3]) * q[3]);
  if (!finite3(position) || !finite3(velocity) || !std::isfinite(qn) || std::abs(qn - 1.0) > 0.01) {
    ++bad_values_;
  }
}

void Px4LinkCheck::on_imu(uint64_t stamp_us, int64_t now_ns, const std::array<float, 3>& accel_frd) {
  (void)stamp_us;
  (void)now_ns;
  if (!finite3(accel_frd)) {
    ++bad_values_;
    return;
  }
  ++imu_count_;
  accel_z_sum_ += accel_frd[2];
}

std::vector<Px4CheckItem> Px4LinkCheck::report(double elapsed_s) const {
  std::vector<Px4CheckItem> items;
  const double t = std::max(elapsed_s, 1e-3);
  auto rate_item = [&](const std::string& topic, uint64_t count, double min_hz,
                       const std::string& fix) {
    const double hz = static_cast<double>(count) / t;
    Px4CheckItem it{topic + " rate", count > 0 && hz >= min_hz,
                    fixed(hz, 1) + " Hz (" + std::to_string(count) + " samples in " +
                        fixed(t, 1) + " s; need >= " + fixed(min_hz, 1) + " Hz)"};
    if (count == 0) it.detail = "missing: no sample in " + fixed(t, 1) + " s; " + fix;
    items.push_back(it);
  };
  const std::string link_fix =
      "check the MicroXRCEAgent, UXRCE_DDS_CFG, the bridge's px4_namespace and ROS_DOMAIN_ID";
  rate_item("fmu/out/vehicle_status", status_count_, config_.min_status_hz, link_fix);
  rate_item("fmu/out/vehicle_odometry", odometry_count_, config_.min_odometry_hz,
            link_fix + "; EKF2 must run (EKF2_EN)");
  rate_item("fmu/out/sensor_combined", imu_count_, config_.min_imu_hz, link_fix);

  if (offsets_s_.empty()) {
    items.push_back({"time sync", false, "no PX4 stamp seen"});
  } else {
    std::vector<double> sorted = offsets_s_;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double median = sorted[sorted.size() / 2];
    Px4CheckItem it{"time sync", std::abs(median) <= config_.max_clock_offset_s,
                    "local clock - PX4 stamp: median " + fixed(median * 1e3, 1) + " ms (need |.| <= " +
                        fixed(config_.max_clock_offset_s * 1e3, 0) + " ms)"};
    if (!it.ok) it.detail += "; set UXRCE_DDS_SYNCT = 1 and sync the companion clock (chrony)";
    items.push_back(it);
  }
  if (odometry_count_ > 0) {
    Px4CheckItem it{"odometry frames", bad_frames_ == 0 && bad_values_ == 0,
                    "pose_frame " + std::to_string(last_pose_frame_) + ", velocity_frame " +
                        std::to_string(last_velocity_frame_) + "; " + std::to_string(bad_frames_) +
                        " samples in a frame other than NED / body FRD, " +
                        std::to_string(bad_values_) + " non-finite or non-unit"};
    items.push_back(it);
  }
  if (imu_count_ > 0) {
    const double az = accel_z_sum_ / static_cast<double>(imu_count_);
    items.push_back({"imu frame (at rest)",
                     std::abs(az + kGravityMps2) <= config_.gravity_tolerance_mps2,
                     "mean FRD accelerometer z " + fixed(az, 2) +
                         " m/s^2 (expect about -9.81 at rest; +g or 0 = wrong frame or moving)"});
  }
  if (status_count_ > 0) {
    items.push_back({"autopilot status", !any_failsafe_ && preflight_pass_,
                     std::string(any_failsafe_ ? "failsafe seen" : "no failsafe") +
                         (preflight_pass_ ? ", preflight checks pass" : ", PREFLIGHT CHECKS FAIL") +
                         ", arming_state " + std::to_string(arming_state_) + ", nav_state " +
                         std::to_string(nav_state_)});
  }
  return items;
}

bool Px4LinkCheck::all_ok(const std::vector<Px4CheckItem>& items) {
  return std::all_of(items.begin(), items.end(), [](const Px4CheckItem& i) { return i.ok; });
}

std::string Px4LinkCheck::format(const std::vector<Px4CheckItem>& items) {
  std::ostringstream o;
  for (const Px4CheckItem& i : items) {
    o << (i.ok ? "PASS " : "FAIL ") << i.name << ": " << i.detail << "\n";
  }
  o << (all_ok(items) ? "PX4 link check: all passed\n" : "PX4 link check: FAILED\n");
  return o.str();
}

}  // namespace hyfcq::actuator_bridge
