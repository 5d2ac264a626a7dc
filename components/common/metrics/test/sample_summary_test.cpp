#include "hyfcq/metrics/sample_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hyfcq::metrics {
namespace {

TEST(SampleSummary, NearestRankQuantilesMedianAndMeanOfTheFiniteSamples) {
  // 1..20 shuffled, plus samples that are dropped.
  std::vector<double> v = {7, 3, 20, 1, 14, 9, 2, 18, 5, 11, 16, 4, 13, 8, 19, 6, 12, 10, 17, 15};
  v.push_back(std::nan(""));
  v.push_back(INFINITY);
  const SampleSummary s = summarize_samples(v);
  EXPECT_EQ(s.n, 20u);
  EXPECT_DOUBLE_EQ(s.mean, 10.5);
  EXPECT_DOUBLE_EQ(s.median, 10.5);  // even n: the mean of the two middle ones
  EXPECT_DOUBLE_EQ(s.p90, 18.0);     // the ceil(0.9 * 20) = 18th smallest
  EXPECT_DOUBLE_EQ(s.p95, 19.0);     // the 19th
  EXPECT_DOUBLE_EQ(s.max, 20.0);
  const SampleSummary odd = summarize_samples({3.0, 1.0, 2.0});
  EXPECT_DOUBLE_EQ(odd.median, 2.0);
  EXPECT_DOUBLE_EQ(odd.p95, 3.0);  // ceil(2.85) = 3rd
}

TEST(SampleSummary, NoFiniteSampleGivesNaN) {
  const SampleSummary s = summarize_samples({std::nan("")});
  EXPECT_EQ(s.n, 0u);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.p95));
  EXPECT_TRUE(std::isnan(s.max));
}

}  // namespace
}  // namespace hyfcq::metrics
