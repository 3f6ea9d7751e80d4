// The camera-IMU extrinsic online from a poor guess (issue 12, "as the LiDAR issue"): `mav` VI
// (the platform turns about every axis, so every direction of T_b_c is observed), the guess 5 cm
// and 2° off the truth (δp = 5 cm · (1, −1, 1)/√3, δθ = 2° about (1, −1, 1)/√3, left, in b) with
// a prior that says so (σ 5 cm, 2°). Required: every component of the estimate within 2 cm and
// 0.2° of the truth at the end of a 60 s run (the LiDAR issue's mav bound).
#include <iostream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "extrinsic_run.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

// The truth of configs/sim/mav.yaml (`source.truth.cam0.T_b_c`).
Eigen::Isometry3d trueTbc() {
  Eigen::Matrix4d m;
  m << 0.00549192, -0.00206914, 0.99998278, 0.09, 0.99998051, -0.00295932, -0.00549803, -0.2, 0.00297065,
      0.99999348, 0.00205284, -0.054, 0, 0, 0, 1;
  return isometryFromRows(m);
}

TEST(CameraExtrinsic, MavFindsEveryComponentFromFiveCentimetresAndTwoDegreesOff) {
  const Eigen::Isometry3d truth = trueTbc();
  const Eigen::Isometry3d guess = fiveCentimetresTwoDegreesOff(truth);
  const fs::path root = fs::temp_directory_path() / ("vilog_camera_extrinsic_" + std::to_string(::getpid()));
  fs::remove_all(root);
  std::string log;
  const int status = runVilog("run " + std::string(VILOG_SOURCE_DIR) +
                                  "/configs/sim/mav_vi.yaml --set source.duration_s=60 --set "
                                  "'sensors.cam0.T_b_c.matrix=" +
                                  matrixText(guess) +
                                  "' --set sensors.cam0.extrinsic_sigma_m=0.05 --set "
                                  "sensors.cam0.extrinsic_sigma_deg=2.0 --out " + root.string(),
                              &log);
  ASSERT_EQ(status, 0) << log;
  const ExtrinsicError e = extrinsicError(root / "summary.json", "cam0", truth);
  fs::remove_all(root);
  ASSERT_TRUE(e.found) << "cam0.extrinsic missing or not finite in summary.json";
  std::cout << "[ camera extrinsic ] from 5 cm / 2 deg off: dp " << e.dp_m.transpose() * 100.0 << " cm, dtheta "
            << e.dtheta_deg.transpose() << " deg\n";
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(e.dp_m[i]), 0.02) << "translation axis " << i;
    EXPECT_LT(std::abs(e.dtheta_deg[i]), 0.2) << "rotation axis " << i;
  }
}

}  // namespace
