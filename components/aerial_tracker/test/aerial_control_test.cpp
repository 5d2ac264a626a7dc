#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <random>
#include <stdexcept>

#include "hyfcq/aerial_tracker/aerial_controller.hpp"
#include "hyfcq/common/angles.hpp"

namespace hyfcq::aerial_tracker {
namespace {

constexpr double kG = 9.81;
constexpr int64_t kMs = 1'000'000;

Setpoint hover_at(const Eigen::Vector3d& p, double yaw = 0.0) {
  Setpoint sp;
  sp.position_m = p;
  sp.yaw_rad = yaw;
  return sp;
}

State state_at(const Eigen::Vector3d& p, double yaw = 0.0) {
  State s;
  s.position_m = p;
  s.orientation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  return s;
}

TEST(AerialController, DefaultsArePx4ctrlLike) {
  const Config c;
  EXPECT_TRUE(c.validate().empty());
  EXPECT_DOUBLE_EQ(c.position_gain_kp.x(), 1.5);
  EXPECT_DOUBLE_EQ(c.velocity_gain_kv.z(), 1.5);
  EXPECT_DOUBLE_EQ(c.thrust.hover_throttle_initial, 0.30);
  EXPECT_DOUBLE_EQ(c.thrust.forgetting_factor, 0.998);
  EXPECT_NEAR(c.max_tilt_rad, 30.0 * kPi / 180.0, 1e-12);
  Config bad;
  bad.max_tilt_rad = 1.6;
  EXPECT_THROW(AerialController{bad}, std::invalid_argument);
  bad = Config{};
  bad.thrust.hover_throttle_initial = 0.95;
  EXPECT_THROW(AerialController{bad}, std::invalid_argument);
}

// Level hover, 0.5 m behind the setpoint in x, at rest, yaw 0:
//   v_c = 1.5·0.5 = 0.75, e_v = 0.75, a = (1.5·0.75, 0, g) = (1.125, 0, 9.81)
//   c = a·e_z = 9.81, k = g/0.30 = 32.7 → throttle 0.30
//   θ = atan2(1.125, 9.81) = 0.1141801 about +y; q_d = (cos θ/2, 0, sin θ/2, 0)
//   ω_fb,y = 2·20·sin(θ/2) = 2.2823618; no feed-forward
TEST(AerialController, KnownPositionErrorGivesKnownCommand) {
  AerialController ctrl;
  const Command cmd = ctrl.compute(hover_at({0.5, 0.0, 1.0}), state_at({0.0, 0.0, 1.0}), 0);
  ASSERT_EQ(cmd.status, Status::kOk);
  EXPECT_TRUE(cmd.acceleration_desired_mps2.isApprox(Eigen::Vector3d(1.125, 0.0, kG), 1e-12));
  EXPECT_NEAR(cmd.thrust_to_acc_mps2, kG / 0.3, 1e-12);
  EXPECT_NEAR(cmd.throttle, 0.30, 1e-12);
  EXPECT_NEAR(cmd.attitude_desired.w(), 0.9983708055, 1e-9);
  EXPECT_NEAR(cmd.attitude_desired.y(), 0.0570590458, 1e-9);
  EXPECT_NEAR(cmd.attitude_desired.x(), 0.0, 1e-12);
  EXPECT_NEAR(cmd.attitude_desired.z(), 0.0, 1e-12);
  EXPECT_NEAR(cmd.body_rates_radps.x(), 0.0, 1e-12);
  EXPECT_NEAR(cmd.body_rates_radps.y(), 2.2823618301, 1e-9);
  EXPECT_NEAR(cmd.body_rates_radps.z(), 0.0, 1e-12);
  EXPECT_FALSE(cmd.tilt_limited);
}

TEST(AerialController, VerticalErrorRaisesThrottle) {
  AerialController ctrl;
  // e_z = 0.2 → v_c = 0.3 → a_z = g + 0.45 = 10.26 → throttle 10.26 / 32.7 = 0.3137615.
  const Command cmd = ctrl.compute(hover_at({0.0, 0.0, 1.2}), state_at({0.0, 0.0, 1.0}), 0);
  EXPECT_NEAR(cmd.throttle, 0.3137614679, 1e-9);
  EXPECT_TRUE(cmd.body_rates_radps.isZero(1e-12));
}

TEST(AerialController, ErrorsAreClamped) {
  AerialController ctrl;
  // e_p = 3 m → clamped to 1 m → v_c = 1.5 → e_v clamped to 1 m/s → a_x = 1.5.
  const Command cmd = ctrl.compute(hover_at({3.0, 0.0, 1.0}), state_at({0.0, 0.0, 1.0}), 0);
  EXPECT_NEAR(cmd.acceleration_desired_mps2.x(), 1.5, 1e-12);
}

TEST(AerialController, TiltLimitHoldsAtThirtyDegrees) {
  AerialController ctrl;
  Setpoint sp = hover_at({0.0, 0.0, 1.0});
  sp.acceleration_mps2 = {20.0, 0.0, 0.0};
  const Command cmd = ctrl.compute(sp, state_at({0.0, 0.0, 1.0}), 0);
  EXPECT_TRUE(cmd.tilt_limited);
  EXPECT_NEAR(cmd.acceleration_desired_mps2.x(), 5.6638061408, 1e-9);  // g · tan 30°
  EXPECT_NEAR(cmd.acceleration_desired_mps2.z(), kG, 1e-12);
  const Eigen::Vector3d z_b = cmd.attitude_desired * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::acos(z_b.z()), 30.0 * kPi / 180.0, 1e-9);
  // Free-fall demand: a_z is kept at the minimum collective acceleration.
  sp.acceleration_mps2 = {0.0, 0.0, -12.0};
  const Command low = ctrl.compute(sp, state_at({0.0, 0.0, 1.0}), 0);
  EXPECT_NEAR(low.acceleration_desired_mps2.z(), 3.0, 1e-12);
  EXPECT_NEAR(low.collective_acc_mps2, 3.0, 1e-12);
  EXPECT_GE(low.throttle, 0.0);
}

TEST(AerialController, FeedForwardFromYawRateAndJerk) {
  AerialController ctrl;
  Setpoint sp = hover_at({0.0, 0.0, 1.0});
  sp.yaw_rate_radps = 0.5;
  Command cmd = ctrl.compute(sp, state_at({0.0, 0.0, 1.0}), 0);
  EXPECT_TRUE(cmd.body_rates_radps.isApprox(Eigen::Vector3d(0.0, 0.0, 0.5), 1e-12));
  sp.yaw_rate_radps = 0.0;
  sp.jerk_mps3 = {1.0, 0.0, 0.0};  // ż_B = (1/g, 0, 0) → ω_y = 1/g
  cmd = ctrl.compute(sp, state_at({0.0, 0.0, 1.0}), 0);
  EXPECT_NEAR(cmd.body_rates_radps.y(), 1.0 / kG, 1e-12);
  EXPECT_NEAR(cmd.body_rates_radps.x(), 0.0, 1e-12);
}

TEST(AerialController, FeedForwardMatchesFiniteDifferenceOfAttitude) {
  AerialController ctrl;
  Setpoint sp = hover_at({0.0, 0.0, 1.0}, 0.7);
  sp.acceleration_mps2 = {1.2, -0.8, 0.5};
  sp.jerk_mps3 = {0.9, 1.3, -0.4};
  sp.yaw_rate_radps = 0.6;
  State s = state_at(sp.position_m);
  const Command c0 = ctrl.compute(sp, s, 0);
  const double h = 1e-6;
  Setpoint sp1 = sp;
  sp1.acceleration_mps2 += h * sp.jerk_mps3;
  sp1.yaw_rad += h * sp.yaw_rate_radps;
  const Command c1 = ctrl.compute(sp1, s, 0);
  const Eigen::Matrix3d r0 = c0.attitude_desired.toRotationMatrix();
  const Eigen::Matrix3d r1 = c1.attitude_desired.toRotationMatrix();
  const Eigen::Matrix3d skew = r0.transpose() * (r1 - r0) / h;
  const Eigen::Vector3d w_fd(skew(2, 1), skew(0, 2), skew(1, 0));
  EXPECT_TRUE(c0.feedforward_rates_radps.isApprox(w_fd, 1e-4))
      << c0.feedforward_rates_radps.transpose() << " vs " << w_fd.transpose();
}

TEST(AerialController, YawErrorTakesShortWayAcrossPi) {
  AerialController ctrl;
  // ψ̂ = -3.1, ψ_ref = 3.1: the short way is wrap(3.1 - (-3.1)) = 6.2 - 2π = -0.0831853 rad
  // → ω_z = 2·20·sin(-0.0415927) = -1.6632265 (not +6.2 rad the long way round).
  const Command cmd =
      ctrl.compute(hover_at({0.0, 0.0, 1.0}, 3.1), state_at({0.0, 0.0, 1.0}, -3.1), 0);
  EXPECT_NEAR(cmd.body_rates_radps.z(), -1.6632264973, 1e-9);
  const Command back =
      ctrl.compute(hover_at({0.0, 0.0, 1.0}, -3.1), state_at({0.0, 0.0, 1.0}, 3.1), 0);
  EXPECT_NEAR(back.body_rates_radps.z(), 1.6632264973, 1e-9);
}

TEST(AerialController, FeedbackRatesAreClamped) {
  AerialController ctrl;
  // 90° yaw error: raw ω_z = 40 sin 45° = 28 rad/s → clamped to 4 rad/s.
  const Command cmd =
      ctrl.compute(hover_at({0.0, 0.0, 1.0}, kPi / 2), state_at({0.0, 0.0, 1.0}), 0);
  EXPECT_NEAR(cmd.body_rates_radps.z(), 4.0, 1e-12);
}

TEST(AerialController, NonFiniteInputsGiveSafeOutput) {
  AerialController ctrl;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Setpoint sp = hover_at({nan, 0.0, 1.0});
  Command cmd = ctrl.compute(sp, state_at({0.0, 0.0, 1.0}), 0);
  EXPECT_EQ(cmd.status, Status::kNonFiniteSetpoint);
  EXPECT_NEAR(cmd.throttle, 0.30, 1e-12);  // holds the current position
  EXPECT_TRUE(cmd.body_rates_radps.isZero(1e-12));
  sp = hover_at({0.0, 0.0, 1.0});
  sp.yaw_rate_radps = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ctrl.compute(sp, state_at({0.0, 0.0, 1.0}), 0).status, Status::kNonFiniteSetpoint);
  State s = state_at({0.0, 0.0, 1.0});
  s.velocity_mps.x() = nan;
  cmd = ctrl.compute(hover_at({0.0, 0.0, 1.0}), s, 0);
  EXPECT_EQ(cmd.status, Status::kInvalidState);
  EXPECT_TRUE(cmd.body_rates_radps.isZero());
  EXPECT_NEAR(cmd.throttle, 0.30, 1e-12);
  s = state_at({0.0, 0.0, 1.0});
  s.orientation.coeffs().setZero();
  EXPECT_EQ(ctrl.compute(hover_at({0.0, 0.0, 1.0}), s, 0).status, Status::kInvalidState);
}

TEST(ThrustEstimator, ConvergesToTrueCoefficient) {
  ThrustEstimator est;
  const double k_true = kG / 0.42;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> throttle(0.32, 0.52);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (int i = 0; i < 3000; ++i) {
    const double u = throttle(rng);
    ASSERT_TRUE(est.update(u, k_true * u + noise(rng)));
  }
  EXPECT_NEAR(est.thrust_to_acc_mps2(), k_true, 0.01 * k_true);
  EXPECT_NEAR(est.hover_throttle(), 0.42, 0.005);
  EXPECT_EQ(est.update_count(), 3000);
}

TEST(ThrustEstimator, StaysBoundedAndIgnoresUselessSamples) {
  ThrustEstimator est;
  for (int i = 0; i < 100; ++i) est.update(0.3, 0.0);  // implies k = 0
  EXPECT_NEAR(est.hover_throttle(), 0.8, 1e-12);
  for (int i = 0; i < 100; ++i) est.update(0.3, 1000.0);
  EXPECT_NEAR(est.hover_throttle(), 0.1, 1e-12);
  const double k = est.thrust_to_acc_mps2();
  EXPECT_FALSE(est.update(0.01, 5.0));  // below min_throttle_for_update
  EXPECT_FALSE(est.update(std::nan(""), 5.0));
  EXPECT_DOUBLE_EQ(est.thrust_to_acc_mps2(), k);
  est.reset();
  EXPECT_NEAR(est.hover_throttle(), 0.30, 1e-12);
}

TEST(AerialController, ImuSamplesPairWithDelayedThrottle) {
  AerialController ctrl;
  const double k_true = kG / 0.45;
  // Disabled by default: nothing changes.
  ctrl.compute(hover_at({0.0, 0.0, 1.2}), state_at({0.0, 0.0, 1.0}), 0);
  EXPECT_FALSE(ctrl.add_imu_sample({0.0, 0.0, 9.0}, 40 * kMs));
  ctrl.set_thrust_estimation_enabled(true);
  std::deque<double> sent;
  int updates = 0;
  for (int i = 0; i < 500; ++i) {
    const int64_t t = i * 10 * kMs;
    const double z_ref = 1.0 + 0.2 * std::sin(0.5 * i * 0.01);
    const Command cmd = ctrl.compute(hover_at({0.0, 0.0, z_ref}), state_at({0.0, 0.0, 1.0}), t);
    sent.push_back(cmd.throttle);
    // IMU 40 ms later sees the thrust of this command.
    if (sent.size() > 4) {
      const double u_then = sent[sent.size() - 5];
      updates += ctrl.add_imu_sample({0.0, 0.0, k_true * u_then}, t) ? 1 : 0;
    }
  }
  EXPECT_GT(updates, 400);
  EXPECT_NEAR(ctrl.thrust_estimator().hover_throttle(), 0.45, 1e-3);
  // No throttle in the pairing window → no update.
  EXPECT_FALSE(ctrl.add_imu_sample({0.0, 0.0, 9.0}, 100'000 * kMs));
  ctrl.reset_thrust_estimate();
  EXPECT_NEAR(ctrl.thrust_estimator().hover_throttle(), 0.30, 1e-12);
}

// ---- Closed loop with a point mass that has thrust along body z ---------------------------

/// Rigid body with an ideal-ish rate loop (first-order body-rate lag), thrust k_true · u along
/// body z applied with a 40 ms delay, and linear drag.
struct PointMassQuad {
  Eigen::Vector3d p{Eigen::Vector3d::Zero()}, v{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond q{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d w{Eigen::Vector3d::Zero()};
  double k_true{kG / 0.42};
  std::deque<double> throttle_pipe = std::deque<double>(4, 0.42);  // 4 × 10 ms delay
  double u_applied{0.42};
  static constexpr double kTauRateS = 0.03;
  static constexpr double kDragPerS = 0.1;

  void command(const Command& cmd) {
    throttle_pipe.push_back(cmd.throttle);
    u_applied = throttle_pipe.front();
    throttle_pipe.pop_front();
  }
  void step(const Eigen::Vector3d& w_cmd, double dt) {
    w += (w_cmd - w) * dt / kTauRateS;
    const Eigen::Vector3d dtheta = w * dt;
    if (dtheta.norm() > 0.0)
      q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(dtheta.norm(), dtheta.normalized())))
              .normalized();
    const Eigen::Vector3d acc = q * Eigen::Vector3d(0.0, 0.0, k_true * u_applied) -
                                Eigen::Vector3d(0.0, 0.0, kG) - kDragPerS * v;
    v += acc * dt;
    p += v * dt;
  }
  Eigen::Vector3d specific_force_body() const {
    return q.conjugate() * (q * Eigen::Vector3d(0.0, 0.0, k_true * u_applied) - kDragPerS * v);
  }
  State state() const {
    State s;
    s.position_m = p;
    s.velocity_mps = v;
    s.orientation = q;
    return s;
  }
};

void run_circle(bool estimate, double* mean_err, double* max_err, double* hover_estimate) {
  AerialController ctrl;
  ctrl.set_thrust_estimation_enabled(estimate);
  PointMassQuad quad;
  const double r = 1.5, speed = 1.5, w = speed / r;
  quad.p = {r, 0.0, 1.0};
  quad.v = {0.0, speed, 0.0};
  constexpr int kSubsteps = 10;  // 1 kHz physics, 100 Hz control
  constexpr double kDt = 0.01;
  double sum = 0.0, worst = 0.0;
  int n = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * kDt;
    const double th = w * t;
    Setpoint sp;
    sp.position_m = {r * std::cos(th), r * std::sin(th), 1.0};
    sp.velocity_mps = {-speed * std::sin(th), speed * std::cos(th), 0.0};
    sp.acceleration_mps2 = {-speed * w * std::cos(th), -speed * w * std::sin(th), 0.0};
    sp.jerk_mps3 = {speed * w * w * std::sin(th), -speed * w * w * std::cos(th), 0.0};
    sp.yaw_rad = wrap_angle(th + kPi / 2.0);
    sp.yaw_rate_radps = w;
    const int64_t now_ns = static_cast<int64_t>(k) * 10 * kMs;
    ctrl.add_imu_sample(quad.specific_force_body(), now_ns);
    const Command cmd = ctrl.compute(sp, quad.state(), now_ns);
    EXPECT_EQ(cmd.status, Status::kOk);
    EXPECT_GE(cmd.throttle, 0.0);
    EXPECT_LE(cmd.throttle, 1.0);
    quad.command(cmd);
    for (int s = 0; s < kSubsteps; ++s) quad.step(cmd.body_rates_radps, kDt / kSubsteps);
    if (t > 8.0) {
      const double e = (sp.position_m - quad.p).norm();
      sum += e;
      worst = std::max(worst, e);
      ++n;
    }
  }
  *mean_err = sum / n;
  *max_err = worst;
  *hover_estimate = ctrl.thrust_estimator().hover_throttle();
}

TEST(AerialControllerClosedLoop, TracksCircleWithOnlineThrustMap) {
  double mean_err = 0.0, max_err = 0.0, hover = 0.0;
  run_circle(true, &mean_err, &max_err, &hover);
  EXPECT_LT(mean_err, 0.10);
  EXPECT_LT(max_err, 0.15);
  // Drag and the 30 %→42 % guess: the map converges near the true hover throttle.
  EXPECT_NEAR(hover, 0.42, 0.02);
}

TEST(AerialControllerClosedLoop, WithoutEstimationAWrongThrustMapLosesHeight) {
  double mean_err_est = 0.0, max_err_est = 0.0, hover = 0.0;
  run_circle(true, &mean_err_est, &max_err_est, &hover);
  double mean_err_fixed = 0.0, max_err_fixed = 0.0;
  run_circle(false, &mean_err_fixed, &max_err_fixed, &hover);
  EXPECT_NEAR(hover, 0.30, 1e-12);
  EXPECT_GT(mean_err_fixed, 1.0);  // 0.30 guess vs 0.42 true: the P-P clamps cannot hold it
  EXPECT_LT(mean_err_est, 0.10);   // the RLS is what keeps it up
}

TEST(AerialControllerClosedLoop, RecoversFromStepToHover) {
  AerialController ctrl;
  ctrl.set_thrust_estimation_enabled(true);
  PointMassQuad quad;
  quad.p = {0.0, 0.0, 1.0};
  const Setpoint sp = hover_at({1.0, -0.5, 1.5}, 1.0);
  for (int k = 0; k < 1000; ++k) {
    const int64_t now_ns = static_cast<int64_t>(k) * 10 * kMs;
    ctrl.add_imu_sample(quad.specific_force_body(), now_ns);
    const Command cmd = ctrl.compute(sp, quad.state(), now_ns);
    quad.command(cmd);
    for (int s = 0; s < 10; ++s) quad.step(cmd.body_rates_radps, 0.001);
  }
  EXPECT_LT((quad.p - sp.position_m).norm(), 0.03);
  EXPECT_LT(quad.v.norm(), 0.03);
  EXPECT_NEAR(angle_diff(yaw_of(quad.q), 1.0), 0.0, 0.02);
}

}  // namespace
}  // namespace hyfcq::aerial_tracker
