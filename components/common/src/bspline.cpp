#include "hyfcq/common/bspline.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hyfcq {

UniformBspline::UniformBspline(std::vector<Eigen::Vector3d> control_points, double knot_span_s)
    : control_points_(std::move(control_points)), knot_span_s_(knot_span_s) {
  if (control_points_.size() < static_cast<size_t>(kDegree + 1)) {
    throw std::invalid_argument("UniformBspline: needs at least 4 control points, got " +
                                std::to_string(control_points_.size()));
  }
  if (!(knot_span_s_ > 0.0) || !std::isfinite(knot_span_s_)) {
    throw std::invalid_argument("UniformBspline: knot span must be finite and > 0");
  }
  for (const auto& p : control_points_) {
    if (!p.allFinite()) throw std::invalid_argument("UniformBspline: non-finite control point");
  }
}

int UniformBspline::segment_at(double t_s) const {
  const int segments = segment_count();
  if (segments <= 0) return 0;
  int k = static_cast<int>(std::floor(t_s / knot_span_s_));
  return std::clamp(k, 0, segments - 1);
}

Eigen::Vector3d UniformBspline::evaluate(double t_s, int order) const {
  if (empty() || order < 0 || order > 3) return Eigen::Vector3d::Constant(std::nan(""));
  const double t = std::clamp(t_s, 0.0, duration_s());
  const int k = segment_at(t);
  const double u = std::clamp((t - k * knot_span_s_) / knot_span_s_, 0.0, 1.0);
  // Basis of the uniform cubic B-spline in matrix form: p(u) = [1 u u^2 u^3] M [P_k..P_k+3].
  Eigen::Vector4d powers;
  switch (order) {
    case 0: powers << 1.0, u, u * u, u * u * u; break;
    case 1: powers << 0.0, 1.0, 2.0 * u, 3.0 * u * u; break;
    case 2: powers << 0.0, 0.0, 2.0, 6.0 * u; break;
    default: powers << 0.0, 0.0, 0.0, 6.0; break;
  }
  static const Eigen::Matrix4d kBasis = (Eigen::Matrix4d() << 1, 4, 1, 0,  //
                                         -3, 0, 3, 0,                      //
                                         3, -6, 3, 0,                      //
                                         -1, 3, -3, 1)
                                            .finished() /
                                        6.0;
  const Eigen::Vector4d weights = (powers.transpose() * kBasis).transpose();
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) value += weights[i] * control_points_[k + i];
  return value / std::pow(knot_span_s_, order);
}

UniformBspline UniformBspline::fit(const std::vector<Eigen::Vector3d>& points, double dt,
                                   const Eigen::Vector3d& v0, const Eigen::Vector3d& v1,
                                   const Eigen::Vector3d& a0, const Eigen::Vector3d& a1) {
  if (points.size() < 2) throw std::invalid_argument("UniformBspline::fit: needs >= 2 points");
  if (!(dt > 0.0)) throw std::invalid_argument("UniformBspline::fit: dt must be > 0");
  const int K = static_cast<int>(points.size());
  const int N = K + 2;  // control points
  // Rows: K position constraints, 2 velocity, 2 acceleration.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(K + 4, N);
  const Eigen::Vector3d p_row(1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0);
  const Eigen::Vector3d v_row(-1.0 / (2.0 * dt), 0.0, 1.0 / (2.0 * dt));
  const Eigen::Vector3d a_row(1.0 / (dt * dt), -2.0 / (dt * dt), 1.0 / (dt * dt));
  for (int i = 0; i < K; ++i) A.block<1, 3>(i, i) = p_row.transpose();
  A.block<1, 3>(K, 0) = v_row.transpose();
  A.block<1, 3>(K + 1, K - 1) = v_row.transpose();
  A.block<1, 3>(K + 2, 0) = a_row.transpose();
  A.block<1, 3>(K + 3, K - 1) = a_row.transpose();
  std::vector<Eigen::Vector3d> control(N);
  Eigen::MatrixXd ctrl(N, 3);
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::VectorXd b(K + 4);
    for (int i = 0; i < K; ++i) b[i] = points[i][axis];
    b[K] = v0[axis];
    b[K + 1] = v1[axis];
    b[K + 2] = a0[axis];
    b[K + 3] = a1[axis];
    ctrl.col(axis) = A.colPivHouseholderQr().solve(b);
  }
  for (int i = 0; i < N; ++i) control[i] = ctrl.row(i).transpose();
  return UniformBspline(std::move(control), dt);
}

SegmentMode HybridTrajectory::mode_at(double t_s) const {
  if (segment_modes.empty()) return SegmentMode::kGround;
  const int k = spline.segment_at(t_s);
  return segment_modes[std::min<size_t>(k, segment_modes.size() - 1)];
}

void HybridTrajectory::classify_segments() {
  segment_modes.assign(std::max(0, spline.segment_count()), SegmentMode::kGround);
  constexpr int kSamplesPerSegment = 8;
  for (int k = 0; k < spline.segment_count(); ++k) {
    for (int s = 0; s <= kSamplesPerSegment; ++s) {
      const double t = (k + static_cast<double>(s) / kSamplesPerSegment) * spline.knot_span_s();
      if (spline.position(t).z() >= z_threshold_m) {
        segment_modes[k] = SegmentMode::kAir;
        break;
      }
    }
  }
}

}  // namespace hyfcq
