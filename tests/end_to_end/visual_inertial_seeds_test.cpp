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

#include "seed_drift.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

TEST(VisualInertialSeeds, UrbanDriftWithinOnePercentOverTwentyMinutesForEachSeed) {
  double worst = 0.0;
  for (int seed = 1; seed <= 3; ++seed) {
    worst = std::max(worst, expectSeedDriftWithin("vi", std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_vi.yaml",
                                                  seed, 1200.0, 1.0));
  }
  std::cout << "[ vi seeds ] worst " << worst << " %\n";
}

}  // namespace
