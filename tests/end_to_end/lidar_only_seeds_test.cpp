// Issue 11's required LI drift, as the issue states it: urban 1200 s without the corridor,
// `configs/sim/urban_li.yaml` as shipped (the suite's calibration guesses, T_b_l and dt
// estimated), the end-point error with the first keyframe anchored to the truth at most 1 % of
// the distance driven, for each of seeds 1-3 (label `long`: three 1200 s runs). The truth is
// simulated without the LiDAR (its sweeps would be gigabytes on disk; the route and the truth do
// not depend on the sensors). The figures are in docs/benchmarks.md ("LI 1200 s over seeds").
#include <algorithm>
#include <iostream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "run_util.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

TEST(LidarOnlySeeds, UrbanDriftWithinOnePercentOverTwentyMinutesForEachSeed) {
  constexpr double kDurationS = 1200.0;
  const std::string config = std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_li.yaml";
  double worst = 0.0;
  for (int seed = 1; seed <= 3; ++seed) {
    RunAndTruth run;
    run.root = fs::temp_directory_path() / ("vilog_li_seed" + std::to_string(seed) + "_" + std::to_string(::getpid()));
    fs::remove_all(run.root);
    fs::create_directories(run.root);
    const std::string sets = "--set source.duration_s=1200 --set source.seed=" + std::to_string(seed);
    run.run_status = runVilog("run " + config + " " + sets + " --out " + (run.root / "run").string(), &run.run_log);
    run.sim_status = runVilog("sim " + config + " " + sets + " --set sensors.lidar0=null --out " +
                                  (run.root / "data").string(), &run.sim_log);
    ASSERT_EQ(run.sim_status, 0) << run.sim_log;
    ASSERT_EQ(run.run_status, 0) << run.run_log;
    const DriftOfRun d = driftOfRun(run, kDurationS);
    ASSERT_TRUE(d.finite) << "seed " << seed << ": a written position is not finite";
    ASSERT_GT(d.distance_m, 1000.0) << "seed " << seed << ": the run drives";
    const double percent = 100.0 * d.drift_m / d.distance_m;
    std::cout << "[ li seeds ] seed " << seed << ": drift " << d.drift_m << " m over " << d.distance_m
              << " m at " << d.at_s << " s (" << percent << " %)\n";
    EXPECT_LE(percent, 1.0) << "seed " << seed;
    worst = std::max(worst, percent);
    fs::remove_all(run.root);
  }
  std::cout << "[ li seeds ] worst " << worst << " %\n";
}

}  // namespace
