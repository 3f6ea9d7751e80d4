// The LiDAR's faults against the estimate (issue 11, "Spurious returns and moving objects"; label
// `long`): `urban_lig` 120 s with ten times the default spurious returns (1 %) and two objects
// crossing the road, against the same run without spurious returns: ATE ≤ 1.2× the clean run's.
// (Counting the culled factors against lidar0_faults.csv is not done: culling.csv does not
// carry a factor's point indices. Figures: docs/benchmarks.md.)
#include <filesystem>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include "run_figures.h"

namespace {

namespace fs = std::filesystem;
using namespace vilog::e2e;  // NOLINT: test-local helpers

TEST(LidarFaults, SpuriousReturnsAndMovingObjectsKeepTheCleanRunsAccuracy) {
  const fs::path root = fs::path(VILOG_BINARY_DIR) / "e2e_lidar_faults";
  fs::remove_all(root);
  const RunFigures clean_run = runConfig(
      "urban_lig.yaml", "--set source.duration_s=120 --set source.faults.lidar.spurious_rate=0", root / "clean");
  ASSERT_EQ(clean_run.status, 0) << clean_run.log;
  const RunFigures faulty_run = runConfig("urban_lig.yaml",
                                          "--set source.duration_s=120 --set source.faults.lidar.spurious_rate=0.01 "
                                          "--set 'source.faults.lidar.moving_objects=[{t_s: 50, speed_mps: 2.0}, "
                                          "{t_s: 90, speed_mps: 3.0}]'",
                                          root / "faults");
  ASSERT_EQ(faulty_run.status, 0) << faulty_run.log;
  const double clean = clean_run.ate_m, faulty = faulty_run.ate_m;
  EXPECT_LE(faulty, 1.2 * clean);
  std::cout << "[ lidar faults ] ATE " << faulty << " m with the faults, " << clean << " m clean\n";
}

}  // namespace
