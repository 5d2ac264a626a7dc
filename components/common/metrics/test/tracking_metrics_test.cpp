#include "hyfcq/metrics/tracking_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hyfcq::metrics {
namespace {

TEST(TrackingMetrics, GroundErrorIgnoresHeightAndYawIsWrapped) {
  TrackingMetrics m;
  m.add({1.0, 0.0, 0.5}, {1.0, 0.3, 0.0}, 3.1, -3.1, true);  // 0.3 m; yaw error 2pi-6.2
  m.add({0.0, 0.0, 0.0}, {0.1, 0.0, 0.0}, 0.0, 0.2, true);   // 0.1 m; 0.2 rad
  EXPECT_EQ(m.samples(), 2u);
  EXPECT_NEAR(m.e_ap_m(), 0.2, 1e-12);
  EXPECT_NEAR(m.e_mp_m(), 0.3, 1e-12);
  EXPECT_NEAR(m.e_my_rad(), 0.2, 1e-9);
  EXPECT_NEAR(m.e_ay_rad(), (2 * M_PI - 6.2 + 0.2) / 2, 1e-9);
}

TEST(TrackingMetrics, AirErrorIs3dAndNonFiniteIsIgnored) {
  TrackingMetrics m;
  m.add_position({0, 0, 1}, {0, 0, 0}, false);
  m.add_position({0, 0, NAN}, {0, 0, 0}, false);
  m.add({0, 0, 0}, {0, 0, 0}, NAN, 0.0, true);
  EXPECT_EQ(m.samples(), 1u);
  EXPECT_EQ(m.ignored(), 2u);
  EXPECT_NEAR(m.e_ap_m(), 1.0, 1e-12);
}

}  // namespace
}  // namespace hyfcq::metrics
