#include "hyfcq/experiments/reference_curve.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hyfcq/common/config_checks.hpp"
#include "hyfcq/common/splitmix64.hpp"

namespace hyfcq::experiments {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kTable = 20000;  ///< samples for the perimeter and max |p'(u)|
// Random curves: three curvature waves of wavelength 2-6 m (several turns on a 6-10 m curve,
// none tighter than max_curvature_1pm), amplitudes summing to 70-100 % of the bound (est.).
constexpr int kRandomWaves = 3;
constexpr double kRandomMinWavelengthM = 2.0;
constexpr double kRandomMaxWavelengthM = 6.0;
constexpr double kRandomMinBoundFraction = 0.7;
constexpr double kRandomMaxBias = 0.6;  ///< constant term, relative to the waves' raw amplitudes <= 1
constexpr double kRandomBoundMargin = 0.999;
constexpr double kRandomStepM = 0.005;  ///< position table spacing (Simpson's rule per step)
}  // namespace

uint64_t SeededRandom::next() { return splitmix64_next(state_); }

double SeededRandom::uniform(double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
}

double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

std::string CurveConfig::validate() const {
  if (shape != "circle" && shape != "lemniscate" && shape != "random") {
    return "shape must be circle, lemniscate or random";
  }
  if (shape == "random" && laps != 1.0) return "a random curve is open: laps must be 1";
  if (!(max_curvature_1pm > 0.0) || !std::isfinite(max_curvature_1pm)) {
    return "max_curvature_1pm must be finite and > 0";
  }
  if (!(radius_m > 0.0)) return "radius_m must be > 0";
  if (!(length_m > 0.0) || !(width_m > 0.0)) return "length_m and width_m must be > 0";
  if (!(v_max_mps > 0.0)) return "v_max_mps must be > 0";
  if (!(ramp_s >= 0.0)) return "ramp_s must be >= 0";
  if (!(laps > 0.0)) return "laps must be > 0";
  if (!(lead_in_m >= 0.0) || !std::isfinite(lead_in_m)) return "lead_in_m must be finite and >= 0";
  if (!std::isfinite(start_time_s) || !start_xy_m.allFinite() || !std::isfinite(start_yaw_rad)) {
    return "start must be finite";
  }
  return {};
}

/// Distance covered tau into a raised-cosine speed ramp from 0 to v over T.
double ramp_distance(double v, double T, double tau) {
  return T > 0.0 ? v * (0.5 * tau - T / (2.0 * kPi) * std::sin(kPi * tau / T)) : 0.0;
}
double ramp_speed(double v, double T, double tau) {
  return T > 0.0 ? v * 0.5 * (1.0 - std::cos(kPi * tau / T)) : v;
}

void ReferenceCurve::world(double u, Eigen::Vector2d& p, Eigen::Vector2d& dp) const {
  Eigen::Vector2d pl, dpl;
  local(u, pl, dpl);
  p = rotation_ * pl + offset_;
  dp = rotation_ * dpl;
}

void ReferenceCurve::make_random() {
  SeededRandom rng(config_.seed);
  for (int k = 0; k < kRandomWaves; ++k) {
    Wave w;
    w.wavenumber_radpm = 2.0 * kPi / rng.uniform(kRandomMinWavelengthM, kRandomMaxWavelengthM);
    w.phase_rad = rng.uniform(0.0, 2.0 * kPi);
    w.amplitude_1pm = rng.uniform(-1.0, 1.0);
    waves_.push_back(w);
  }
  // A constant term (wavenumber 0: kappa = a) so that curves also loop round, not only weave.
  bias_1pm_ = rng.uniform(-kRandomMaxBias, kRandomMaxBias);
  // Scale so the largest |kappa| on this curve (on the table grid; between grid points it
  // exceeds that by < 1e-4 relative for wavelengths >= 2 m) is 70-100 % of the bound, less a
  // 0.1 % margin: bounded, and every curve turns that tightly somewhere.
  double peak = 0.0;
  for (double s = 0.0; s <= config_.length_m; s += kRandomStepM) peak = std::max(peak, std::abs(curvature_1pm(s)));
  const double target = config_.max_curvature_1pm * kRandomBoundMargin * rng.uniform(kRandomMinBoundFraction, 1.0);
  for (Wave& w : waves_) w.amplitude_1pm *= target / std::max(peak, 1e-12);
  bias_1pm_ *= target / std::max(peak, 1e-12);
  const int steps = static_cast<int>(std::ceil(config_.length_m / kRandomStepM));
  positions_.assign(1, Eigen::Vector2d::Zero());
  for (int k = 0; k < steps; ++k) {
    positions_.push_back(random_step(positions_.back(), k * kRandomStepM, (k + 1) * kRandomStepM));
  }
}

double ReferenceCurve::curvature_1pm(double s_m) const {
  double kappa = bias_1pm_;
  for (const Wave& w : waves_) kappa += w.amplitude_1pm * std::sin(w.wavenumber_radpm * s_m + w.phase_rad);
  return kappa;
}

double ReferenceCurve::random_heading(double s_m) const {
  // The integral of curvature_1pm from 0 to s.
  double heading = bias_1pm_ * s_m;
  for (const Wave& w : waves_) {
    heading += w.amplitude_1pm / w.wavenumber_radpm *
               (std::cos(w.phase_rad) - std::cos(w.wavenumber_radpm * s_m + w.phase_rad));
  }
  return heading;
}

Eigen::Vector2d ReferenceCurve::random_step(const Eigen::Vector2d& p0, double s0_m, double s1_m) const {
  // Simpson's rule on the unit tangent.
  auto tangent = [this](double s) {
    const double heading = random_heading(s);
    return Eigen::Vector2d(std::cos(heading), std::sin(heading));
  };
  return p0 + (s1_m - s0_m) / 6.0 * (tangent(s0_m) + 4.0 * tangent(0.5 * (s0_m + s1_m)) + tangent(s1_m));
}

Eigen::Vector2d ReferenceCurve::random_position(double s_m) const {
  // From the last tabulated point at or below s.
  const int last = static_cast<int>(positions_.size()) - 1;
  const int k = std::clamp(static_cast<int>(std::floor(s_m / kRandomStepM)), 0, last);
  return random_step(positions_[k], k * kRandomStepM, s_m);
}

void ReferenceCurve::local(double u, Eigen::Vector2d& p, Eigen::Vector2d& dp) const {
  if (config_.shape == "random") {
    // u in [0, 2 pi] maps linearly onto the arc length: |p'(u)| = length / 2 pi everywhere.
    const double s = std::clamp(u / (2.0 * kPi), 0.0, 1.0) * config_.length_m;
    const double heading = random_heading(s);
    p = random_position(s);
    dp = config_.length_m / (2.0 * kPi) * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  } else if (config_.shape == "circle") {
    // Counter-clockwise circle through the origin, centre on the left: tangent +x at u = 0.
    const double r = config_.radius_m;
    p = {r * std::sin(u), r * (1.0 - std::cos(u))};
    dp = {r * std::cos(u), r * std::sin(u)};
  } else {
    // Lemniscate of Gerono through the origin: x = a sin u, y = b sin u cos u.
    const double a = 0.5 * config_.length_m;
    const double b = config_.width_m;  // |sin u cos u| <= 1/2: lateral extent = width
    p = {a * std::sin(u), b * std::sin(u) * std::cos(u)};
    dp = {a * std::cos(u), b * std::cos(2.0 * u)};
  }
}

ReferenceCurve::ReferenceCurve(const CurveConfig& config) : config_(config) {
  require_valid(config, "reference curve");
  if (config.shape == "random") make_random();
  Eigen::Vector2d p, dp, p_prev;
  local(0.0, p_prev, dp);
  double max_rate = dp.norm();
  for (int k = 1; k <= kTable; ++k) {
    local(2.0 * kPi * k / kTable, p, dp);
    perimeter_m_ += (p - p_prev).norm();
    max_rate = std::max(max_rate, dp.norm());
    p_prev = p;
  }
  // Rotate so the tangent at u = 0 is the start heading, and place the origin at the start.
  local(0.0, p, dp);
  const double tangent0 = std::atan2(dp.y(), dp.x());
  rotation_ = Eigen::Rotation2Dd(config.start_yaw_rad - tangent0).toRotationMatrix();
  const Eigen::Vector2d heading0(std::cos(config.start_yaw_rad), std::sin(config.start_yaw_rad));
  offset_ = config.start_xy_m + config.lead_in_m * heading0;  // the curve begins after the lead-in
  total_u_ = 2.0 * kPi * config.laps;
  w_peak_ = config.v_max_mps / max_rate;
  if (config.lead_in_m > 0.0) {
    // Ramps on the straights, the curve at the cruise rate throughout.
    Eigen::Vector2d p_end, dp_end;
    local(total_u_, p_end, dp_end);
    lead_in_speed_mps_ = w_peak_ * dp.norm();
    lead_out_speed_mps_ = w_peak_ * dp_end.norm();
    lead_s_ = 2.0 * config.lead_in_m / lead_in_speed_mps_;
    ramp_s_ = 0.0;
    cruise_s_ = curve_s_ = total_u_ / w_peak_;
    duration_s_ = lead_s_ + curve_s_ + 2.0 * config.lead_in_m / lead_out_speed_mps_;
    return;
  }
  // Raised-cosine ramps cover w T / 2 each; shorten them if the path is too short.
  ramp_s_ = config.ramp_s;
  if (w_peak_ * ramp_s_ > total_u_) ramp_s_ = total_u_ / w_peak_;
  cruise_s_ = (total_u_ - w_peak_ * ramp_s_) / w_peak_;
  duration_s_ = 2.0 * ramp_s_ + cruise_s_;
  curve_s_ = duration_s_;
}

double ReferenceCurve::parameter(double t_s) const {
  if (lead_s_ > 0.0) {
    const double tc = t_s - curve_start_time_s();
    return std::clamp(w_peak_ * tc, 0.0, total_u_);
  }
  const double t = t_s - config_.start_time_s;
  if (t <= 0.0) return 0.0;
  if (t >= duration_s_) return total_u_;
  const double w = w_peak_, T = ramp_s_;
  auto ramp_travel = [&](double tau) {  // parameter covered tau into a ramp-up
    return T > 0.0 ? w * (0.5 * tau - T / (2.0 * kPi) * std::sin(kPi * tau / T)) : 0.0;
  };
  if (t < T) return ramp_travel(t);
  if (t < T + cruise_s_) return 0.5 * w * T + w * (t - T);
  return total_u_ - ramp_travel(duration_s_ - t);  // symmetric ramp-down
}

double ReferenceCurve::parameter_rate(double t_s) const {
  if (lead_s_ > 0.0) {
    return t_s >= curve_start_time_s() && t_s <= curve_end_time_s() ? w_peak_ : 0.0;
  }
  const double t = t_s - config_.start_time_s;
  if (t <= 0.0 || t >= duration_s_) return 0.0;
  const double T = ramp_s_;
  if (t < T) return w_peak_ * 0.5 * (1.0 - std::cos(kPi * t / T));
  if (t < T + cruise_s_) return w_peak_;
  return w_peak_ * 0.5 * (1.0 - std::cos(kPi * (duration_s_ - t) / T));
}

ReferenceSample ReferenceCurve::sample(double t_s) const {
  const double t = t_s - config_.start_time_s;
  if (lead_s_ > 0.0 && (t_s < curve_start_time_s() || t_s > curve_end_time_s())) {
    // On a straight: before the curve along its start tangent, after it along its end tangent.
    const bool before = t_s < curve_start_time_s();
    const double u = before ? 0.0 : total_u_;
    Eigen::Vector2d p, dp;
    world(u, p, dp);
    const Eigen::Vector2d tangent = dp.normalized();
    const double v = before ? lead_in_speed_mps_ : lead_out_speed_mps_;
    const double T = 2.0 * config_.lead_in_m / v;  // ramp duration on this straight
    double along = 0.0, speed = 0.0;
    if (before) {
      const double tau = std::max(t, 0.0);
      along = ramp_distance(v, T, tau) - config_.lead_in_m;  // <= 0: behind the curve's start
      speed = t > 0.0 ? ramp_speed(v, T, tau) : 0.0;
    } else {
      const double tau = std::min(t_s - curve_end_time_s(), T);  // into the ramp-down
      along = config_.lead_in_m - ramp_distance(v, T, T - tau);
      speed = tau < T ? ramp_speed(v, T, T - tau) : 0.0;
    }
    ReferenceSample out;
    const Eigen::Vector2d pw = p + along * tangent;
    out.position_m = {pw.x(), pw.y(), 0.0};
    out.velocity_mps = {speed * tangent.x(), speed * tangent.y(), 0.0};
    out.yaw_rad = std::atan2(tangent.y(), tangent.x());
    out.speed_mps = speed;
    out.moving = t >= 0.0 && t <= duration_s_;
    out.in_curve = false;
    return out;
  }
  const double w = parameter_rate(t_s);
  Eigen::Vector2d p, dp;
  local(parameter(t_s), p, dp);
  const Eigen::Vector2d pw = rotation_ * p + offset_;
  const Eigen::Vector2d dw = rotation_ * dp;
  const Eigen::Vector2d tw = dw.normalized();
  ReferenceSample out;
  out.position_m = {pw.x(), pw.y(), 0.0};
  out.velocity_mps = {w * dw.x(), w * dw.y(), 0.0};
  out.yaw_rad = std::atan2(tw.y(), tw.x());
  out.speed_mps = w * dw.norm();
  out.moving = t >= 0.0 && t <= duration_s_;
  out.in_curve = out.moving;
  return out;
}

}  // namespace hyfcq::experiments
