// The camera's time offset accuracy (issue 12; label `long`): VIG on `urban`, the trigger jitter
// off, 3 seeds × true offsets 20, 25, 30, 35 ms (the suite's 15 ms shifted by −5 … −20 ms; the
// guess 0), per-keyframe offsets with the random walk of offset_run.h (the step test's): the mean of the
// per-window estimates after 100 s within 0.5 ms of the truth and their RMSE ≤ 1 ms (the issue's
// required figures; its goals, 0.2 ms and 0.24 ms, and the measured ones: docs/benchmarks.md).
#include <cmath>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "offset_run.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

// The accuracy sweep (label `long`): one run per seed and shift.
class CameraTimeOffsetSweep : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(CameraTimeOffsetSweep, MeanWithinHalfAMillisecondRmseWithinOne) {
  const auto [seed, shift_ms] = GetParam();
  const double truth = 0.015 - shift_ms * 1e-3;
  const OffsetRun run = runOffset("vilog_offset_sweep", "urban_vig.yaml",
                                  "--set source.duration_s=130 --set source.seed=" + std::to_string(seed) +
                                      " --set source.truth.cam0.dt_s=" + std::to_string(truth));
  ASSERT_EQ(run.status, 0) << run.log;
  const SeriesAgainstTruth e = seriesAgainstTruth(run.dt, truth, 100.0);
  ASSERT_FALSE(e.nonfinite_at) << "at " << *e.nonfinite_at << " s";
  ASSERT_GT(e.n, 100);
  std::cout << "[ offset sweep ] seed " << seed << ", truth " << truth * 1e3 << " ms: mean " << e.mean * 1e3
            << " ms, RMSE " << e.rmse * 1e3 << " ms over " << e.n << " windows\n";
  EXPECT_LT(std::abs(e.mean - truth), 0.0005);
  EXPECT_LT(e.rmse, 0.001);
}

INSTANTIATE_TEST_SUITE_P(SeedsAndShifts, CameraTimeOffsetSweep,
                         ::testing::Values(std::pair{1, -5}, std::pair{1, -10}, std::pair{1, -15},
                                           std::pair{1, -20}, std::pair{2, -5}, std::pair{2, -10},
                                           std::pair{2, -15}, std::pair{2, -20}, std::pair{3, -5},
                                           std::pair{3, -10}, std::pair{3, -15}, std::pair{3, -20}));

}  // namespace
