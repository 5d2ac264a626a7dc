#include "hyfcq/hybrid_planner/obvp.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace hyfcq::hybrid_planner {
namespace {

TEST(Obvp, CubicAndQuarticRootsSatisfyTheirPolynomials) {
  std::array<double, 3> cubic{};
  ASSERT_EQ(solve_cubic(-6.0, 11.0, -6.0, cubic), 3);  // roots 1, 2, 3
  for (const double r : cubic) EXPECT_NEAR(((r - 6.0) * r + 11.0) * r - 6.0, 0.0, 1e-9);
  std::array<double, 4> roots{};
  // Biquadratic (x-1)(x-2)(x+1)(x+2) = x^4 - 5x^2 + 4.
  ASSERT_EQ(solve_depressed_quartic(-5.0, 0.0, 4.0, roots), 4);
  std::sort(roots.begin(), roots.end());
  EXPECT_NEAR(roots[0], -2.0, 1e-9);
  EXPECT_NEAR(roots[3], 2.0, 1e-9);
  // General depressed quartic (Ferrari branch): every returned root satisfies it.
  const int count = solve_depressed_quartic(-7.0, 6.0, 1.0, roots);
  EXPECT_GT(count, 0);
  for (int i = 0; i < count; ++i) {
    const double r = roots[i];
    EXPECT_NEAR(((r * r - 7.0) * r + 6.0) * r + 1.0, 0.0, 1e-8);
  }
}

TEST(Obvp, ClosedFormMinimumMatchesDenseScan) {
  const Eigen::Vector3d p0(0, 0, 0), v0(0.5, -0.2, 0.1), p1(3.0, 2.0, 1.0), v1(0, 0, 0);
  double t_opt = 0.0;
  const double j_opt = obvp_min_cost(p0, v0, p1, v1, 10.0, 0.01, &t_opt);
  double j_scan = 1e18;
  for (double t = 0.01; t < 30.0; t += 1e-3) j_scan = std::min(j_scan, obvp_cost(p0, v0, p1, v1, t, 10.0));
  EXPECT_NEAR(j_opt, j_scan, 1e-4 * j_scan);
  EXPECT_NEAR(obvp_cost(p0, v0, p1, v1, t_opt, 10.0), j_opt, 1e-12);
  // The lower time bound is honoured.
  double t_bounded = 0.0;
  obvp_min_cost(p0, v0, p1, v1, 10.0, 2.0 * t_opt, &t_bounded);
  EXPECT_GE(t_bounded, 2.0 * t_opt - 1e-12);
}

TEST(Obvp, ShotMeetsBoundaryConditionsAndCostMatchesIntegral) {
  const Eigen::Vector3d p0(1, 2, 0), v0(0.3, 0.1, 0), p1(4, 0, 1.5), v1(0, 0, 0);
  const double T = 4.0;
  const CubicShot shot = make_cubic_shot(p0, v0, p1, v1, T);
  EXPECT_TRUE((shot.position(0.0) - p0).norm() < 1e-12);
  EXPECT_TRUE((shot.velocity(0.0) - v0).norm() < 1e-12);
  EXPECT_TRUE((shot.position(T) - p1).norm() < 1e-9);
  EXPECT_TRUE((shot.velocity(T) - v1).norm() < 1e-9);
  double effort = 0.0;
  constexpr int kSteps = 20000;
  for (int k = 0; k < kSteps; ++k) {
    effort += shot.acceleration((k + 0.5) * T / kSteps).squaredNorm() * T / kSteps;
  }
  EXPECT_NEAR(effort + 10.0 * T, obvp_cost(p0, v0, p1, v1, T, 10.0), 1e-6);
}

}  // namespace
}  // namespace hyfcq::hybrid_planner
