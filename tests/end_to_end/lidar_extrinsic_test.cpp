// The LiDAR-IMU extrinsic online from a poor guess (issue 11, "Extrinsic from 5 cm / 2° off"):
// `mav` LI with the roll and pitch sweeps (`source.mav.attitude_sweep_deg: 20`, so that every
// direction of T_b_l is excited), the guess 5 cm and 2° off the truth with a prior that says so
// (σ 5 cm, 2°). Required: every component within 2 cm and 0.2° of the truth at the end of the
// run (60 s; the figures are in docs/benchmarks.md, "LiDAR extrinsic").
#include <string>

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
  const ExtrinsicRun run = runFromGuess("mav_li.yaml", "lidar0", "T_b_l", fiveCentimetresTwoDegreesOff(truth), truth,
                                        "--set source.duration_s=60 --set source.mav.attitude_sweep_deg=20");
  expectEveryComponentFound(run, "lidar0", "lidar");
}

}  // namespace
