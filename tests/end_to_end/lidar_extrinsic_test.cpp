// The LiDAR-IMU extrinsic online from a poor guess (issue 11, "Extrinsic from 5 cm / 2° off"):
// `mav` LI with the roll and pitch sweeps (`source.mav.attitude_sweep_deg: 20`, so that every
// direction of T_b_l is excited), the guess 5 cm and 2° off the truth with a prior that says so
// (σ 5 cm, 2°). Required: every component within 2 cm and 0.2° of the truth at the end of the
// run (60 s; the figures are in docs/benchmarks.md, "LiDAR extrinsic").
#include <iostream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "extrinsic_run.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

// The truth of configs/sim/mav.yaml (`source.truth.lidar0.T_b_l`).
Eigen::Isometry3d trueTbl() {
  Eigen::Matrix4d m;
  m << 0.99993817, -0.00770257, -0.00802099, 0.042, -0.0077132, -0.99996941, -0.00129509, -0.018, -0.00801077,
      0.00135687, -0.99996699, -0.063, 0, 0, 0, 1;
  return isometryFromRows(m);
}

TEST(LidarExtrinsic, MavWithSweepsFindsEveryComponentFromFiveCentimetresAndTwoDegreesOff) {
  const Eigen::Isometry3d truth = trueTbl();
  const Eigen::Isometry3d guess = fiveCentimetresTwoDegreesOff(truth);
  const fs::path root = fs::temp_directory_path() / ("vilog_lidar_extrinsic_" + std::to_string(::getpid()));
  fs::remove_all(root);
  std::string log;
  const int status = runVilog("run " + std::string(VILOG_SOURCE_DIR) +
                                  "/configs/sim/mav_li.yaml --set source.duration_s=60 --set "
                                  "source.mav.attitude_sweep_deg=20 --set 'sensors.lidar0.T_b_l.matrix=" +
                                  matrixText(guess) +
                                  "' --set sensors.lidar0.extrinsic_sigma_m=0.05 --set "
                                  "sensors.lidar0.extrinsic_sigma_deg=2.0 --out " + root.string(),
                              &log);
  ASSERT_EQ(status, 0) << log;
  const ExtrinsicError e = extrinsicError(root / "summary.json", "lidar0", truth);
  fs::remove_all(root);
  ASSERT_TRUE(e.found) << "lidar0.extrinsic missing or not finite in summary.json";
  std::cout << "[ lidar extrinsic ] from 5 cm / 2 deg off: dp " << e.dp_m.transpose() * 100.0 << " cm, dtheta "
            << e.dtheta_deg.transpose() << " deg\n";
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(e.dp_m[i]), 0.02) << "translation axis " << i;
    EXPECT_LT(std::abs(e.dtheta_deg[i]), 0.2) << "rotation axis " << i;
  }
}

}  // namespace
