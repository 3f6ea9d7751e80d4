#include "output/timing_statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace vilog::kernel {

double nearestRankPercentile(const std::vector<double>& sorted, int percent) {
  if (sorted.empty()) throw std::invalid_argument("percentile of an empty array");
  if (percent <= 0 || percent > 100) throw std::invalid_argument("percent outside (0, 100]");
  const std::size_t n = sorted.size();
  const std::size_t rank = (static_cast<std::size_t>(percent) * n + 99) / 100;  // ceil, >= 1
  return sorted[std::min(rank, n) - 1];
}

std::optional<TimingStatistics> computeTimingStatistics(std::vector<double> times_ms) {
  times_ms.erase(std::remove_if(times_ms.begin(), times_ms.end(),
                                [](double t) { return !std::isfinite(t); }),
                 times_ms.end());
  if (times_ms.empty()) return std::nullopt;
  std::sort(times_ms.begin(), times_ms.end());
  const std::size_t n = times_ms.size();
  TimingStatistics s;
  s.count = n;
  s.median = n % 2 == 1 ? times_ms[n / 2] : 0.5 * (times_ms[n / 2 - 1] + times_ms[n / 2]);
  s.p99 = nearestRankPercentile(times_ms, 99);
  s.mean = std::accumulate(times_ms.begin(), times_ms.end(), 0.0) / static_cast<double>(n);
  s.max = times_ms.back();
  return s;
}

}  // namespace vilog::kernel
