// Issue 11's required LI drift, as the issue states it: urban 1200 s without the corridor,
// `configs/sim/urban_li.yaml` as shipped (the suite's calibration guesses, T_b_l and dt
// estimated), the end-point error with the first keyframe anchored to the truth at most 1 % of
// the distance driven, for each of seeds 1-3 (label `long`: three 1200 s runs). The truth is
// simulated without the LiDAR (its sweeps would be gigabytes on disk; the route and the truth do
// not depend on the sensors). The figures are in docs/benchmarks.md ("LI 1200 s over seeds").
#include <algorithm>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "seed_drift.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

TEST(LidarOnlySeeds, UrbanDriftWithinOnePercentOverTwentyMinutesForEachSeed) {
  double worst = 0.0;
  for (int seed = 1; seed <= 3; ++seed) {
    worst = std::max(worst, expectSeedDriftWithin("li", std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_li.yaml",
                                                  seed, 1200.0, 1.0, "--set sensors.lidar0=null"));
  }
  std::cout << "[ li seeds ] worst " << worst << " %\n";
}

}  // namespace
