#include "hyfcq/metrics/sample_summary.hpp"

#include <algorithm>
#include <cmath>

namespace hyfcq::metrics {

SampleSummary summarize_samples(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  SampleSummary s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(s.n);
  s.median = s.n % 2 == 1 ? v[s.n / 2] : 0.5 * (v[s.n / 2 - 1] + v[s.n / 2]);
  const auto nearest_rank = [&v](double q) {
    return v[static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - 1];
  };
  s.p90 = nearest_rank(0.9);
  s.p95 = nearest_rank(0.95);
  s.max = v.back();
  return s;
}

}  // namespace hyfcq::metrics
