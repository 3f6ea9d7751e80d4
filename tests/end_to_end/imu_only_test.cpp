// The I topology end to end (`configs/sim/urban_i.yaml`): no GNSS, so the estimate is in the
// IMU's own gravity-aligned frame; anchored at the first keyframe's true pose, its drift from the
// static start is what the IMU and the zero-velocity/zero-rotation updates of the static start
// give (the figures, with and without the updates: docs/benchmarks.md, I only).
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "run_util.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

class ImuOnlyStart : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("vilog_imu_only_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    const std::string config = std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_i.yaml";
    const std::string sets = " --set source.duration_s=62";
    run_status_ = runVilog("run " + config + sets + " --out " + (root_ / "run").string(), &run_log_);
    sim_status_ = runVilog("sim " + config + sets + " --out " + (root_ / "data").string(), &sim_log_);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // The drift at `t_s` after the data start, anchored at the first keyframe's true pose.
  static double driftAt(double t_s) {
    return anchoredDriftAt(readTum(root_ / "run" / "trajectory.tum"),
                           readTum(root_ / "data" / "groundtruth.tum"), t_s);
  }

  static fs::path root_;
  static std::string run_log_, sim_log_;
  static int run_status_, sim_status_;
};

fs::path ImuOnlyStart::root_;
std::string ImuOnlyStart::run_log_, ImuOnlyStart::sim_log_;
int ImuOnlyStart::run_status_ = -1, ImuOnlyStart::sim_status_ = -1;

TEST_F(ImuOnlyStart, TheStaticStartDoesNotDrift) {
  ASSERT_EQ(run_status_, 0) << run_log_;
  ASSERT_EQ(sim_status_, 0) << sim_log_;
  // Without the updates (zero_velocity.enabled: false) the 30 s at rest drift metres, mostly
  // upward (the unobserved accelerometer bias).
  const double at_rest = driftAt(29.0);
  std::cout << "[ imu only ] drift at 29 s (at rest) " << at_rest << " m, at 60 s (30 s driving) "
            << driftAt(60.0) << " m\n";
  EXPECT_LT(at_rest, 0.01);
}

TEST_F(ImuOnlyStart, ThirtySecondsOfDrivingStayWithinMetres) {
  ASSERT_EQ(run_status_, 0) << run_log_;
  EXPECT_LT(driftAt(60.0), 2.0);
}

}  // namespace
