// Backend time statistics: median and nearest-rank p99 against independent computations.
#include "output/timing_statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace vilog::kernel {
namespace {

// The nearest-rank percentile by its definition: the smallest sample x such that at least
// percent % of the samples are <= x (counted, not indexed).
double percentileByDefinition(const std::vector<double>& values, int percent) {
  double best = std::numeric_limits<double>::infinity();
  for (const double x : values) {
    const auto at_most = std::count_if(values.begin(), values.end(), [x](double v) { return v <= x; });
    if (100 * static_cast<long>(at_most) >= percent * static_cast<long>(values.size())) {
      best = std::min(best, x);
    }
  }
  return best;
}

// The median through nth_element (no full sort).
double medianByNthElement(std::vector<double> v) {
  const std::size_t n = v.size();
  std::nth_element(v.begin(), v.begin() + n / 2, v.end());
  const double upper = v[n / 2];
  if (n % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + n / 2);
  return 0.5 * (lower + upper);
}

TEST(TimingStatistics, KnownValues) {
  std::vector<double> hundred;
  for (int i = 1; i <= 100; ++i) hundred.push_back(i);
  std::shuffle(hundred.begin(), hundred.end(), std::mt19937(3));
  const auto s = computeTimingStatistics(hundred);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->p99, 99.0);
  EXPECT_DOUBLE_EQ(s->median, 50.5);
  EXPECT_DOUBLE_EQ(s->mean, 50.5);
  EXPECT_DOUBLE_EQ(s->max, 100.0);
  EXPECT_EQ(s->count, 100u);

  const auto one = computeTimingStatistics({7.25});
  ASSERT_TRUE(one);
  EXPECT_DOUBLE_EQ(one->median, 7.25);
  EXPECT_DOUBLE_EQ(one->p99, 7.25);

  // 101 samples: rank ceil(99.99) = 100, the second largest.
  std::vector<double> v101;
  for (int i = 0; i <= 100; ++i) v101.push_back(i);
  EXPECT_DOUBLE_EQ(computeTimingStatistics(v101)->p99, 99.0);
  EXPECT_DOUBLE_EQ(computeTimingStatistics(v101)->median, 50.0);
  EXPECT_DOUBLE_EQ(computeTimingStatistics({4.0, 1.0, 3.0, 2.0})->median, 2.5);
}

TEST(TimingStatistics, MatchesIndependentComputations) {
  std::mt19937 rng(11);
  std::lognormal_distribution<double> times(0.5, 0.8);
  for (int n = 1; n <= 320; n += 7) {
    std::vector<double> v(n);
    for (double& t : v) t = times(rng);
    if (n > 10) v[3] = v[5];  // ties
    const auto s = computeTimingStatistics(v);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->p99, percentileByDefinition(v, 99)) << "n = " << n;
    EXPECT_EQ(s->median, medianByNthElement(v)) << "n = " << n;
    EXPECT_EQ(s->max, *std::max_element(v.begin(), v.end()));
  }
}

TEST(TimingStatistics, EmptyAndNonFinite) {
  EXPECT_FALSE(computeTimingStatistics({}));
  EXPECT_FALSE(computeTimingStatistics({std::nan("")}));
  const auto s =
      computeTimingStatistics({1.0, std::numeric_limits<double>::infinity(), 3.0, std::nan("")});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->count, 2u);
  EXPECT_DOUBLE_EQ(s->median, 2.0);
  EXPECT_DOUBLE_EQ(s->p99, 3.0);
}

TEST(NearestRankPercentile, RanksAndArguments) {
  const std::vector<double> sorted = {10, 20, 30, 40, 50, 60, 70, 80, 90, 100};
  EXPECT_DOUBLE_EQ(nearestRankPercentile(sorted, 1), 10);
  EXPECT_DOUBLE_EQ(nearestRankPercentile(sorted, 10), 10);
  EXPECT_DOUBLE_EQ(nearestRankPercentile(sorted, 11), 20);
  EXPECT_DOUBLE_EQ(nearestRankPercentile(sorted, 50), 50);
  EXPECT_DOUBLE_EQ(nearestRankPercentile(sorted, 100), 100);
  EXPECT_THROW(nearestRankPercentile({}, 50), std::invalid_argument);
  EXPECT_THROW(nearestRankPercentile(sorted, 0), std::invalid_argument);
  EXPECT_THROW(nearestRankPercentile(sorted, 101), std::invalid_argument);
}

}  // namespace
}  // namespace vilog::kernel
