// The LiDAR's faults against the estimate (issue 11, "Spurious returns and moving objects"; label
// `long`): `urban_lig` 120 s with ten times the default spurious returns (1 %) and two objects
// crossing the road, against the same run without spurious returns: ATE ≤ 1.2× the clean run's.
// (Counting the culled factors against lidar0_faults.csv is not done: culling.csv does not
// carry a factor's point indices. Figures: docs/benchmarks.md.)
#include <filesystem>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "run_util.h"

namespace {

namespace fs = std::filesystem;
using namespace vilog::e2e;  // NOLINT: test-local helpers

double ateOf(const std::string& sets, const fs::path& out) {
  std::string log;
  const int status = runVilog("run " + std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_lig.yaml" +
                                  " --set source.duration_s=120" + sets + " --out " + out.string(),
                              &log);
  EXPECT_EQ(status, 0) << log;
  if (status != 0) return -1.0;
  return YAML::LoadFile((out / "summary.json").string())["ate_m"].as<double>();
}

TEST(LidarFaults, SpuriousReturnsAndMovingObjectsKeepTheCleanRunsAccuracy) {
  const fs::path root = fs::path(VILOG_BINARY_DIR) / "e2e_lidar_faults";
  fs::remove_all(root);
  const double clean = ateOf(" --set source.faults.lidar.spurious_rate=0", root / "clean");
  const double faulty = ateOf(" --set source.faults.lidar.spurious_rate=0.01 --set "
                              "'source.faults.lidar.moving_objects=[{t_s: 50, speed_mps: 2.0}, "
                              "{t_s: 90, speed_mps: 3.0}]'",
                              root / "faults");
  ASSERT_GT(clean, 0.0);
  ASSERT_GT(faulty, 0.0);
  EXPECT_LE(faulty, 1.2 * clean);
  std::cout << "[ lidar faults ] ATE " << faulty << " m with the faults, " << clean << " m clean\n";
}

}  // namespace
