// The camera-IMU extrinsic online from a poor guess (issue 12, "as the LiDAR issue"): `mav` VI
// (the platform turns about every axis, so every direction of T_b_c is observed), the guess 5 cm
// and 2° off the truth (δp = 5 cm · (1, −1, 1)/√3, δθ = 2° about (1, −1, 1)/√3, left, in b) with
// a prior that says so (σ 5 cm, 2°). Required: every component of the estimate within 2 cm and
// 0.2° of the truth at the end of a 60 s run (the LiDAR issue's mav bound).
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "run_util.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

// The truth of configs/sim/mav.yaml (`source.truth.cam0.T_b_c`).
Eigen::Isometry3d trueTbc() {
  Eigen::Matrix4d m;
  m << 0.00549192, -0.00206914, 0.99998278, 0.09, 0.99998051, -0.00295932, -0.00549803, -0.2, 0.00297065,
      0.99999348, 0.00205284, -0.054, 0, 0, 0, 1;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(Eigen::Matrix3d(m.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

std::string matrixText(const Eigen::Isometry3d& T) {
  std::ostringstream s;
  s.precision(12);
  s << "[";
  for (int r = 0; r < 4; ++r) {
    s << (r == 0 ? "[" : ", [");
    for (int c = 0; c < 4; ++c) s << (c == 0 ? "" : ", ") << T.matrix()(r, c);
    s << "]";
  }
  s << "]";
  return s.str();
}

TEST(CameraExtrinsic, MavFindsEveryComponentFromFiveCentimetresAndTwoDegreesOff) {
  const Eigen::Isometry3d truth = trueTbc();
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -1, 1).normalized();
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.linear() = Eigen::AngleAxisd(2.0 * M_PI / 180.0, axis).toRotationMatrix() * truth.linear();
  guess.translation() = truth.translation() + 0.05 * axis;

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
  std::string summary;
  for (const std::string& line : readLines(root / "summary.json")) summary += line;
  fs::remove_all(root);
  const std::size_t key = summary.find("\"cam0.extrinsic\": [");
  ASSERT_NE(key, std::string::npos) << summary;
  std::vector<double> x;
  std::size_t at = key + 19;
  for (int i = 0; i < 7; ++i) {
    std::size_t used = 0;
    x.push_back(std::stod(summary.substr(at), &used));
    at += used;
    at = summary.find_first_not_of(", ", at);
  }
  const Eigen::Vector3d p(x[0], x[1], x[2]);
  const Eigen::Quaterniond q(x[6], x[3], x[4], x[5]);
  ASSERT_TRUE(p.allFinite() && q.coeffs().allFinite());
  const Eigen::Vector3d dp = p - truth.translation();
  // Left error, about b's axes, as the guess was made.
  const Eigen::AngleAxisd dR(q.normalized().toRotationMatrix() * truth.linear().transpose());
  const Eigen::Vector3d dtheta_deg = dR.angle() * dR.axis() * 180.0 / M_PI;
  std::cout << "[ camera extrinsic ] from 5 cm / 2 deg off: dp " << dp.transpose() * 100.0 << " cm, dtheta "
            << dtheta_deg.transpose() << " deg\n";
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(dp[i]), 0.02) << "translation axis " << i;
    EXPECT_LT(std::abs(dtheta_deg[i]), 0.2) << "rotation axis " << i;
  }
}

}  // namespace
