// The LiDAR's time offset accuracy (issue 11; label `long`), the paper's Table 2 protocol: LIG on
// `urban`, 3 seeds × the LiDAR's stamps shifted by +5, +10, +15, +20 ms
// (`sensors.lidar0.stamp_shift_s`, applied by the kernel), so that with the true −8 ms the
// offsets to find are −13 … −28 ms from the guess 0. Required: the mean of the per-window
// estimates after 100 s within 0.5 ms of the truth, their RMSE ≤ 1 ms (the goals, 0.3 and
// 0.5 ms, and the measured figures: docs/benchmarks.md, "LiDAR time offset").
// The seeds are routes that turn before 100 s (1, 2 and 4 turn at 60-80 s): at the robot's
// steady 1.4 m/s a frame-to-frame residual sees a time offset only through a change of motion,
// and a turn is what observes it. Seed 3 drives straight until 130 s: its offset stays ~2 ms off
// until that turn, then settles within 0.25 ms (docs/benchmarks.md).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "run_util.h"

namespace {

namespace fs = std::filesystem;
using namespace vilog::e2e;  // NOLINT: test-local helpers

class LidarTimeOffsetSweep : public ::testing::TestWithParam<std::pair<int, int>> {};

TEST_P(LidarTimeOffsetSweep, MeanWithinHalfAMillisecondRmseWithinOne) {
  const auto [seed, shift_ms] = GetParam();
  const double truth = -0.008 - shift_ms * 1e-3;  // t_true = t_stamp + dt; the stamps moved by +shift
  const fs::path out = fs::path(VILOG_BINARY_DIR) /
                       ("e2e_lidar_offset_sweep_" + std::to_string(seed) + "_" + std::to_string(shift_ms));
  fs::remove_all(out);
  std::string log;
  const int status = runVilog("run " + std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_lig.yaml" +
                                  " --set source.duration_s=130 --set source.seed=" + std::to_string(seed) +
                                  " --set sensors.lidar0.stamp_shift_s=" + std::to_string(shift_ms * 1e-3) +
                                  " --out " + out.string(),
                              &log);
  ASSERT_EQ(status, 0) << log;
  const SeriesAgainstTruth e =
      seriesAgainstTruth(calibrationSeries(out / "calibration.csv", "lidar0.dt_s"), truth, 100.0);
  ASSERT_FALSE(e.nonfinite_at) << "at " << *e.nonfinite_at << " s";
  ASSERT_GT(e.n, 100);
  std::cout << "[ lidar offset sweep ] seed " << seed << ", shift +" << shift_ms << " ms, truth "
            << truth * 1e3 << " ms: mean " << e.mean * 1e3 << " ms, RMSE " << e.rmse * 1e3 << " ms over " << e.n
            << " windows\n";
  EXPECT_LT(std::abs(e.mean - truth), 0.0005);
  EXPECT_LT(e.rmse, 0.001);
}

INSTANTIATE_TEST_SUITE_P(SeedsAndShifts, LidarTimeOffsetSweep,
                         ::testing::Values(std::pair{1, 5}, std::pair{1, 10}, std::pair{1, 15}, std::pair{1, 20},
                                           std::pair{2, 5}, std::pair{2, 10}, std::pair{2, 15}, std::pair{2, 20},
                                           std::pair{4, 5}, std::pair{4, 10}, std::pair{4, 15}, std::pair{4, 20}));

}  // namespace
