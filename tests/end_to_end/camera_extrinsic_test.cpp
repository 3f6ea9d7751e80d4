// The camera-IMU extrinsic online from a poor guess (issue 12, "as the LiDAR issue"): `mav` VI
// (the platform turns about every axis, so every direction of T_b_c is observed), the guess 5 cm
// and 2° off the truth (δp = 5 cm · (1, −1, 1)/√3, δθ = 2° about (1, −1, 1)/√3, left, in b) with
// a prior that says so (σ 5 cm, 2°). Required: every component of the estimate within 2 cm and
// 0.2° of the truth at the end of a 60 s run (the LiDAR issue's mav bound).
#include <string>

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
  const ExtrinsicRun run = runFromGuess("mav_vi.yaml", "cam0", "T_b_c", fiveCentimetresTwoDegreesOff(truth), truth,
                                        "--set source.duration_s=60");
  expectEveryComponentFound(run, "cam0", "camera");
}

}  // namespace
