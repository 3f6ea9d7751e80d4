#pragma once
#include <cstddef>
#include <optional>
#include <vector>

namespace vilog::kernel {

/// Per-window backend time statistics of summary.json, in the input's unit (ms).
///   median  the middle value of the sorted times; for an even count the mean of the two middle
///           values (numpy.median's rule).
///   p99     the 99th percentile by the nearest-rank rule: the sorted value of 1-based rank
///           ceil(0.99 n), an actual window's time, never interpolated (n = 1..100: the maximum).
///   mean, max, count.
struct TimingStatistics {
  double median = 0.0;
  double p99 = 0.0;
  double mean = 0.0;
  double max = 0.0;
  std::size_t count = 0;
};

/// The statistics of the finite values of `times_ms` (non-finite ones are ignored); nullopt when
/// none is left.
std::optional<TimingStatistics> computeTimingStatistics(std::vector<double> times_ms);

/// The nearest-rank percentile of an ascending-sorted, non-empty array: element
/// ceil(percent / 100 · n) − 1 (clamped to [0, n − 1]); `percent` in (0, 100], computed in
/// integer arithmetic for whole percents so that 0.99·100 is exactly rank 99.
double nearestRankPercentile(const std::vector<double>& sorted, int percent);

}  // namespace vilog::kernel
