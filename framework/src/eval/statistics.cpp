#include "eval/statistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vilog::eval {
namespace {

/// Pairwise summation (numpy sums this way too): rounding error grows with log n, not n.
double pairwiseSum(const double* x, std::size_t n) {
  if (n <= 8) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += x[i];
    return s;
  }
  const std::size_t half = n / 2;
  return pairwiseSum(x, half) + pairwiseSum(x + half, n - half);
}

}  // namespace

ErrorStatistics computeStatistics(const std::vector<double>& errors) {
  if (errors.empty()) throw std::invalid_argument("no error values to compute statistics of");
  const std::size_t n = errors.size();
  const double count = static_cast<double>(n);
  ErrorStatistics stats;
  std::vector<double> squared(n);
  for (std::size_t i = 0; i < n; ++i) squared[i] = errors[i] * errors[i];
  stats.sse = pairwiseSum(squared.data(), n);
  stats.rmse = std::sqrt(stats.sse / count);
  stats.mean = pairwiseSum(errors.data(), n) / count;
  std::vector<double> deviation(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = errors[i] - stats.mean;
    deviation[i] = d * d;
  }
  stats.std = std::sqrt(pairwiseSum(deviation.data(), n) / count);
  const auto [lo, hi] = std::minmax_element(errors.begin(), errors.end());
  stats.min = *lo;
  stats.max = *hi;
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  stats.median = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  return stats;
}

}  // namespace vilog::eval
