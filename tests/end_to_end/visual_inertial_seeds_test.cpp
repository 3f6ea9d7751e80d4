// Issue 12's required VI drift, as the issue states it: urban 1200 s with `configs/sim/urban_vi.yaml`
// as shipped (the suite's calibration guesses, T_b_c and the per-keyframe offsets estimated), the
// end-point error with the first keyframe anchored to the truth at most 1 % of the distance
// driven, for each of seeds 1-3 (label `long`: three 1200 s runs). One draw says little: the drift
// of a run moves under rounding-level changes of the estimator, which is why the default suite's
// visual_inertial_test.cpp only checks that the camera holds the drift. The figures are in
// docs/benchmarks.md ("VI drift over seeds").
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "run_util.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

TEST(VisualInertialSeeds, UrbanDriftWithinOnePercentOverTwentyMinutesForEachSeed) {
  constexpr double kDurationS = 1200.0;
  double worst = 0.0;
  for (int seed = 1; seed <= 3; ++seed) {
    const RunAndTruth run = runAndSimulate(
        "vilog_vi_seed" + std::to_string(seed), std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_vi.yaml",
        "--set source.duration_s=1200 --set source.seed=" + std::to_string(seed));
    ASSERT_EQ(run.sim_status, 0) << run.sim_log;
    ASSERT_EQ(run.run_status, 0) << run.run_log;
    const DriftOfRun d = driftOfRun(run, kDurationS);
    ASSERT_TRUE(d.finite) << "seed " << seed << ": a written position is not finite";
    ASSERT_GT(d.distance_m, 1000.0) << "seed " << seed << ": the run drives";
    const double percent = 100.0 * d.drift_m / d.distance_m;
    std::cout << "[ vi seeds ] seed " << seed << ": drift " << d.drift_m << " m over " << d.distance_m
              << " m at " << d.at_s << " s (" << percent << " %)\n";
    EXPECT_LE(percent, 1.0) << "seed " << seed;
    worst = std::max(worst, percent);
    fs::remove_all(run.root);
  }
  std::cout << "[ vi seeds ] worst " << worst << " %\n";
}

}  // namespace
