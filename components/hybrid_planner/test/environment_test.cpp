#include "hyfcq/hybrid_planner/environment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace hyfcq::hybrid_planner {
namespace {

BoxObstacle unit_box() {
  BoxObstacle b;
  b.min_corner_m = {1.0, -0.5, 0.0};
  b.max_corner_m = {2.0, 0.5, 1.0};
  return b;
}

TEST(AnalyticBoxEnvironment, SignedDistanceAndGradient) {
  const AnalyticBoxEnvironment env({unit_box()}, AnalyticEnvironmentConfig{});
  Eigen::Vector3d g;
  EXPECT_NEAR(env.distance_and_gradient({0.5, 0.0, 0.5}, g), 0.5, 1e-12);
  EXPECT_NEAR(g.x(), -1.0, 1e-12);
  EXPECT_NEAR(env.distance_m({1.5, 0.0, 0.5}), -0.5, 1e-12);  // inside: negative
  EXPECT_NEAR(env.distance_m({2.3, 0.9, 0.5}), std::hypot(0.3, 0.4), 1e-12);
  EXPECT_NEAR(env.distance_m({1.5, 0.0, 1.3}), 0.3, 1e-12);
  // Far away: clamped at the truncation distance, zero gradient.
  EXPECT_NEAR(env.distance_and_gradient({-8.0, 8.0, 1.0}, g), env.truncation_m(), 1e-12);
  EXPECT_NEAR(g.norm(), 0.0, 1e-12);
}

TEST(AnalyticBoxEnvironment, GradientMatchesFiniteDifferences) {
  CylinderObstacle cyl;
  cyl.center_xy_m = {-2.0, 1.0};
  cyl.radius_m = 0.4;
  cyl.z_max_m = 2.0;
  const AnalyticBoxEnvironment env({unit_box()}, AnalyticEnvironmentConfig{}, {cyl});
  const std::vector<Eigen::Vector3d> points{{0.4, 0.2, 0.3}, {-2.7, 1.3, 1.0}, {-2.1, 1.5, 2.4},
                                           {1.9, 0.1, 0.5}};
  for (const Eigen::Vector3d& p : points) {
    Eigen::Vector3d g;
    env.distance_and_gradient(p, g);
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d h = Eigen::Vector3d::Zero();
      h[i] = 1e-6;
      const double fd = (env.distance_m(p + h) - env.distance_m(p - h)) / 2e-6;
      EXPECT_NEAR(g[i], fd, 1e-5) << "p " << p.transpose() << " axis " << i;
    }
  }
}

TEST(AnalyticBoxEnvironment, OccupancyIsInflatedBoundedAndIgnoresGround) {
  AnalyticEnvironmentConfig cfg;
  cfg.inflation_m = 0.2;
  const AnalyticBoxEnvironment env({unit_box()}, cfg);
  EXPECT_TRUE(env.is_occupied({0.85, 0.0, 0.0}));   // within inflation of the box
  EXPECT_FALSE(env.is_occupied({0.75, 0.0, 0.0}));  // on the ground, clear of the box
  EXPECT_FALSE(env.is_occupied({-3.0, 2.0, 0.0}));  // ground plane z = 0 is free
  EXPECT_TRUE(env.is_occupied({-3.0, 2.0, -0.05}));  // below the map
  EXPECT_TRUE(env.is_occupied({10.5, 0.0, 1.0}));   // outside the bounds
  EXPECT_TRUE(env.is_occupied({std::nan(""), 0.0, 1.0}));
  EXPECT_FALSE(env.inside({0.0, 0.0, 3.01}));
  EXPECT_TRUE(env.inside({0.0, 0.0, 3.0}));
}

TEST(AnalyticBoxEnvironment, BroadPhaseAgreesWithBruteForce) {
  std::vector<BoxObstacle> boxes;
  for (int i = 0; i < 12; ++i) {
    BoxObstacle b;
    b.min_corner_m = {-9.0 + 1.5 * i, -9.0 + 1.4 * i, 0.0};
    b.max_corner_m = b.min_corner_m + Eigen::Vector3d(0.3 + 0.05 * i, 0.7, 0.5 + 0.1 * i);
    boxes.push_back(b);
  }
  AnalyticEnvironmentConfig cfg;
  cfg.truncation_m = 30.0;  // effectively no clamp: compare against all obstacles
  const AnalyticBoxEnvironment all(boxes, cfg);
  cfg.truncation_m = 1.0;
  const AnalyticBoxEnvironment bucketed(boxes, cfg);
  for (double x = -9.9; x < 10.0; x += 0.37) {
    for (double y = -9.9; y < 10.0; y += 0.41) {
      const Eigen::Vector3d p(x, y, 0.3);
      const double exact = all.distance_m(p);
      EXPECT_NEAR(bucketed.distance_m(p), std::min(exact, 1.0), 1e-12);
      EXPECT_EQ(bucketed.is_occupied(p), all.is_occupied(p));
    }
  }
}

TEST(ScenarioEnvironment, UsesScenarioObstaclesAndBounds) {
  Scenario s;
  s.bounds_min_m = {0.0, 0.0, 0.0};
  s.bounds_max_m = {5.0, 5.0, 2.0};
  s.boxes.push_back(unit_box());
  CylinderObstacle c;
  c.center_xy_m = {4.0, 4.0};
  c.radius_m = 0.3;
  s.cylinders.push_back(c);
  const ScenarioEnvironment env(s, 0.1);
  EXPECT_NEAR(env.distance_m({4.0, 3.5, 0.5}), 0.2, 1e-12);
  EXPECT_TRUE(env.is_occupied({4.0, 3.65, 0.5}));
  EXPECT_FALSE(env.is_occupied({4.0, 3.5, 0.5}));
  EXPECT_TRUE(env.is_occupied({-0.1, 1.0, 0.5}));
  EXPECT_DOUBLE_EQ(env.inflation_m(), 0.1);
}

TEST(AnalyticBoxEnvironment, RejectsInvalidConfiguration) {
  AnalyticEnvironmentConfig cfg;
  cfg.bounds_max_m = cfg.bounds_min_m;
  EXPECT_THROW(AnalyticBoxEnvironment({}, cfg), std::invalid_argument);
  BoxObstacle inverted;
  inverted.min_corner_m = {1, 1, 1};
  EXPECT_THROW(AnalyticBoxEnvironment({inverted}, AnalyticEnvironmentConfig{}), std::invalid_argument);
}

}  // namespace
}  // namespace hyfcq::hybrid_planner
