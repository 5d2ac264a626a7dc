#pragma once
/// @file Minimum-effort two-point boundary value problem of the double integrator (Fast-Planner's
/// heuristic and one-shot): J(T) = 12|dp|^2/T^3 - 12(v0+v1).dp/T^2 + 4(|v0|^2+v0.v1+|v1|^2)/T
/// + rho*T, minimized in closed form through the quartic dJ/dT = 0 (Ferrari + Cardano).
#include <Eigen/Core>
#include <array>

namespace hyfcq::hybrid_planner {

/// Real roots of x^3 + a x^2 + b x + c = 0 written to roots; returns their count (1 or 3).
int solve_cubic(double a, double b, double c, std::array<double, 3>& roots);
/// Real roots of x^4 + a x^2 + b x + c = 0 (depressed quartic); returns their count (0..4).
int solve_depressed_quartic(double a, double b, double c, std::array<double, 4>& roots);

/// J(T) above.
double obvp_cost(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, const Eigen::Vector3d& p1,
                 const Eigen::Vector3d& v1, double duration_s, double time_weight);

/// Minimizer of J over T >= min_duration_s. Writes the optimal duration; returns J there.
double obvp_min_cost(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                     const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double time_weight,
                     double min_duration_s, double* duration_out);

/// The optimal cubic p(t) = p0 + v0 t + b t^2 + a t^3 for a fixed duration.
struct CubicShot {
  Eigen::Vector3d p0{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v0{Eigen::Vector3d::Zero()};
  Eigen::Vector3d b{Eigen::Vector3d::Zero()};
  Eigen::Vector3d a{Eigen::Vector3d::Zero()};
  double duration_s{0.0};

  Eigen::Vector3d position(double t) const { return p0 + t * (v0 + t * (b + t * a)); }
  Eigen::Vector3d velocity(double t) const { return v0 + t * (2.0 * b + 3.0 * t * a); }
  Eigen::Vector3d acceleration(double t) const { return 2.0 * b + 6.0 * t * a; }
};

CubicShot make_cubic_shot(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                          const Eigen::Vector3d& p1, const Eigen::Vector3d& v1, double duration_s);

}  // namespace hyfcq::hybrid_planner
