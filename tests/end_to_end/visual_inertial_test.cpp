// The VI topology end to end (`configs/sim/urban_vi.yaml`, the suite's calibration guesses:
// T_b_c ~2 cm and 0.5° off, dt 0 against the true 15 ms, both estimated, the offset per
// keyframe): the camera's reprojection factors on triangulated features hold the IMU's drift.
// Urban 120 s: the 30 s static start (no parallax: no feature, topology I), then 90 s of
// driving. This run checks that the camera holds the IMU's drift (the IMU alone drifts tens of
// metres here): at most 2 % of the distance driven. That is not issue 12's figure. The required
// 1 % is a property of the drift over noise draws, not of one run: this one draw moves across it
// under rounding-level changes of the estimator (Ceres' thread count, the order of a sum), so a
// 1 % bound here passes or fails by chance. visual_inertial_seeds_test.cpp (label `long`) asks
// 1 % of each seed's 1200 s run, as the issue does; docs/benchmarks.md has the figures.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "run_util.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

class VisualInertialRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_ = runAndSimulate("vilog_visual_inertial", std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_vi.yaml",
                          "--set source.duration_s=120");
  }
  static void TearDownTestSuite() { fs::remove_all(run_.root); }
  static RunAndTruth run_;
};

RunAndTruth VisualInertialRun::run_;

// One test (gtest_discover_tests runs each test in a process of its own: two would simulate and
// run twice).
TEST_F(VisualInertialRun, CameraHoldsTheDriftActiveWhileDrivingOffsetFound) {
  ASSERT_EQ(run_.run_status, 0) << run_.run_log;
  ASSERT_EQ(run_.sim_status, 0) << run_.sim_log;
  const DriftOfRun d = driftOfRun(run_, 120.0);
  ASSERT_GT(d.poses, 0u);
  ASSERT_TRUE(d.finite) << "a written position is not finite";
  const double drift = d.drift_m, distance = d.distance_m;
  std::cout << "[ visual inertial ] drift " << drift << " m over " << distance << " m at " << d.at_s << " s ("
            << 100.0 * drift / distance << " %)\n";
  ASSERT_GT(distance, 50.0);  // the run drives
  // A feature is re-anchored or marginalised when its anchor leaves, never both (the kernel
  // would refuse the re-anchoring and say so).
  EXPECT_EQ(run_.run_log.find("both re-anchored and marginalised"), std::string::npos);
  EXPECT_EQ(run_.run_log.find("re-anchored '"), std::string::npos) << "every re-anchoring accepted";
  EXPECT_EQ(run_.run_log.find("for marginalisation: ignored"), std::string::npos);
  EXPECT_LT(drift, 0.02 * distance);

  // The camera is active in every window once the vehicle drives.
  const auto rows = topologyRowsAfter(run_.root / "run" / "topology.csv", 35.0);  // after the static start
  int vi = 0;
  for (const auto& row : rows) vi += columnOf(row, "topology") == "VI";
  const int driving = static_cast<int>(rows.size());
  ASSERT_GT(driving, 300);
  EXPECT_EQ(vi, driving);

  // The offset: 15 ms true, 0 the guess. The offset bound (0.5 ms on the mean of the
  // per-window estimates after 100 s) is for VIG over 3 seeds; here, VI: the mean of the
  // per-window estimates from 60 s (30 s of driving) within 1 ms. The mean, not the last
  // window's value, which wanders by the random walk's allowance.
  const auto dt = calibrationSeries(run_.root / "run" / "calibration.csv", "cam0.dt_s");
  double sum = 0.0;
  int n = 0;
  for (const auto& [t, value] : dt) {
    if (t < 60.0) continue;
    sum += value;
    ++n;
  }
  ASSERT_GT(n, 100);
  std::cout << "[ visual inertial ] cam0.dt_s mean from 60 s " << sum / n << " s over " << n
            << " windows (true 0.015)\n";
  EXPECT_NEAR(sum / n, 0.015, 0.001);
}

}  // namespace
