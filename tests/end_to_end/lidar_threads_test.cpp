// The LiDAR plugin finds plane points, checks flat patches and associates frame pairs on several
// threads (`threads`, default one a core); the factors, and so the whole run, must be those of
// one thread. Urban LI 40 s (the static start, then 10 s of driving), threads 1 against 2:
// the trajectory and the calibration written, byte for byte.
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "run_util.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

TEST(LidarThreads, OneThreadAndTwoWriteTheSameRun) {
  const fs::path root = fs::temp_directory_path() / ("vilog_lidar_threads_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const std::string config = std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_li.yaml";
  std::string log_1, log_2;
  ASSERT_EQ(runVilog("run " + config + " --set source.duration_s=40 --set sensors.lidar0.threads=1 --out " +
                         (root / "one").string(), &log_1), 0) << log_1;
  ASSERT_EQ(runVilog("run " + config + " --set source.duration_s=40 --set sensors.lidar0.threads=2 --out " +
                         (root / "two").string(), &log_2), 0) << log_2;
  for (const char* file : {"trajectory.tum", "calibration.csv", "topology.csv"}) {
    const std::vector<std::string> one = readLines(root / "one" / file);
    const std::vector<std::string> two = readLines(root / "two" / file);
    ASSERT_GT(one.size(), 100u) << file;
    EXPECT_EQ(one, two) << file;
  }
  fs::remove_all(root);
}

}  // namespace
