#include "hyfcq/hybrid_planner/obvp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hyfcq/common/angles.hpp"

namespace hyfcq::hybrid_planner {
namespace {
constexpr double kTinyDurationS = 1e-3;
constexpr double kZeroCoefficient = 1e-12;
}  // namespace

int solve_cubic(double a, double b, double c, std::array<double, 3>& roots) {
  // Depress with x = t - a/3: t^3 + p t + q = 0.
  const double shift = a / 3.0;
  const double p = b - a * a / 3.0;
  const double q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c;
  const double disc = 0.25 * q * q + p * p * p / 27.0;
  if (disc > 0.0) {
    const double sq = std::sqrt(disc);
    roots[0] = std::cbrt(-0.5 * q + sq) + std::cbrt(-0.5 * q - sq) - shift;
    return 1;
  }
  if (p > -kZeroCoefficient) {
    roots[0] = std::cbrt(-q) - shift;  // p == 0 (and then q == 0)
    return 1;
  }
  const double r = 2.0 * std::sqrt(-p / 3.0);
  const double arg = std::clamp(3.0 * q / (2.0 * p) * std::sqrt(-3.0 / p), -1.0, 1.0);
  const double phi = std::acos(arg) / 3.0;
  for (int k = 0; k < 3; ++k) roots[k] = r * std::cos(phi - 2.0 * kPi * k / 3.0) - shift;
  return 3;
}

int solve_depressed_quartic(double a, double b, double c, std::array<double, 4>& roots) {
  int count = 0;
  auto add_quadratic = [&roots, &count](double p, double q) {  // x^2 + p x + q = 0
    const double disc = p * p - 4.0 * q;
    if (disc < 0.0) return;
    const double sq = std::sqrt(disc);
    roots[count++] = 0.5 * (-p + sq);
    roots[count++] = 0.5 * (-p - sq);
  };
  if (std::abs(b) < kZeroCoefficient) {
    // Biquadratic: y = x^2.
    const double disc = a * a - 4.0 * c;
    if (disc < 0.0) return 0;
    const double sq = std::sqrt(disc);
    for (const double y : {0.5 * (-a + sq), 0.5 * (-a - sq)}) {
      if (y >= 0.0) {
        roots[count++] = std::sqrt(y);
        roots[count++] = -std::sqrt(y);
      }
    }
    return count;
  }
  // Ferrari: resolvent cubic m^3 + a m^2 + (a^2/4 - c) m - b^2/8 = 0 has a root m > 0.
  std::array<double, 3> ms{};
  const int m_count = solve_cubic(a, 0.25 * a * a - c, -0.125 * b * b, ms);
  const double m = *std::max_element(ms.begin(), ms.begin() + m_count);
  if (!(m > 0.0)) return 0;
  const double s = std::sqrt(2.0 * m);
  add_quadratic(-s, 0.5 * a + m + b / (2.0 * s));
  add_quadratic(s, 0.5 * a + m - b / (2.0 * s));
  return count;
}

double obvp_cost(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& p1,
                 const Eigen::Vector3d& v1, double T, double rho) {
  const Eigen::Vector3d dp = p1 - p0;
  const double T2 = T * T;
  return 12.0 * dp.squaredNorm() / (T2 * T) - 12.0 * (v0 + v1).dot(dp) / T2 +
         4.0 * (v0.squaredNorm() + v0.dot(v1) + v1.squaredNorm()) / T + rho * T;
}

double obvp_min_cost(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                     const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double rho,
                     double min_duration_s, double* duration_out) {
  const Eigen::Vector3d dp = p1 - p0;
  const double t_min = std::max(min_duration_s, kTinyDurationS);
  double best_t = t_min;
  double best_cost = obvp_cost(p0, v0, p1, v1, t_min, rho);
  if (rho > 0.0) {
    const double q = v0.squaredNorm() + v0.dot(v1) + v1.squaredNorm();
    const double w = (v0 + v1).dot(dp);
    // rho T^4 - 4 q T^2 + 24 w T - 36 |dp|^2 = 0
    std::array<double, 4> roots{};
    const int count = solve_depressed_quartic(-4.0 * q / rho, 24.0 * w / rho,
                                              -36.0 * dp.squaredNorm() / rho, roots);
    for (int i = 0; i < count; ++i) {
      const double t = roots[i];
      if (!(t > t_min) || !std::isfinite(t)) continue;
      const double cost = obvp_cost(p0, v0, p1, v1, t, rho);
      if (cost < best_cost) {
        best_cost = cost;
        best_t = t;
      }
    }
  }
  if (duration_out != nullptr) *duration_out = best_t;
  return best_cost;
}

CubicShot make_cubic_shot(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                          const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double T) {
  CubicShot shot;
  shot.p0 = p0;
  shot.v0 = v0;
  shot.duration_s = T;
  const Eigen::Vector3d d = p1 - p0 - v0 * T;
  const Eigen::Vector3d dv = v1 - v0;
  shot.a = dv / (T * T) - 2.0 * d / (T * T * T);
  shot.b = 3.0 * d / (T * T) - dv / T;
  return shot;
}

}  // namespace hyfcq::hybrid_planner
