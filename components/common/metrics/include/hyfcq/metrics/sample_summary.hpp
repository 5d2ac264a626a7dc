#pragma once
/// @file Order statistics of a set of samples (run metrics, latencies): one definition of the
/// mean, median and nearest-rank quantiles for the experiments and the mission monitor.
#include <cstddef>
#include <limits>
#include <vector>

namespace hyfcq::metrics {

/// Mean, median (the middle one, or the mean of the two middle ones), nearest-rank p90 and p95
/// (the ceil(q n)-th smallest) and max of the finite samples; n = how many; NaN when n = 0.
struct SampleSummary {
  std::size_t n{0};
  double mean{std::numeric_limits<double>::quiet_NaN()};
  double median{std::numeric_limits<double>::quiet_NaN()};
  double p90{std::numeric_limits<double>::quiet_NaN()};
  double p95{std::numeric_limits<double>::quiet_NaN()};
  double max{std::numeric_limits<double>::quiet_NaN()};
};

/// Summarizes `samples` (non-finite ones are dropped).
SampleSummary summarize_samples(std::vector<double> samples);

}  // namespace hyfcq::metrics
