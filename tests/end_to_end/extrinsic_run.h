// The extrinsic-from-a-poor-guess runs (issues 11 and 12): the guess 5 cm and 2° off the truth
// (δp = 5 cm · (1, −1, 1)/√3, δθ = 2° about (1, −1, 1)/√3, left, in b), given as a `--set`
// matrix, and the estimate read back from summary.json's `<sensor>.extrinsic` as the left error
// about b's axes, the way the guess was made.
#pragma once
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "run_util.h"

namespace vilog::e2e {

// A 4×4 matrix (row-major, as in the configs) as a rigid transform, its rotation re-orthonormalised.
inline Eigen::Isometry3d isometryFromRows(const Eigen::Matrix4d& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(Eigen::Matrix3d(m.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
  T.translation() = m.topRightCorner<3, 1>();
  return T;
}

// The truth moved 5 cm along (1, −1, 1)/√3 and turned 2° about it (left).
inline Eigen::Isometry3d fiveCentimetresTwoDegreesOff(const Eigen::Isometry3d& truth) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -1, 1).normalized();
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.linear() = Eigen::AngleAxisd(2.0 * M_PI / 180.0, axis).toRotationMatrix() * truth.linear();
  guess.translation() = truth.translation() + 0.05 * axis;
  return guess;
}

// The YAML flow text of a transform's 4×4 matrix, for `--set '<key>.matrix=...'`.
inline std::string matrixText(const Eigen::Isometry3d& T) {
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

struct ExtrinsicError {
  bool found = false;
  Eigen::Vector3d dp_m = Eigen::Vector3d::Zero();         // estimate − truth
  Eigen::Vector3d dtheta_deg = Eigen::Vector3d::Zero();   // left error about b's axes
};

// summary.json's `<sensor>.extrinsic` ([x, y, z, qx, qy, qz, qw]) against the truth.
inline ExtrinsicError extrinsicError(const fs::path& summary_json, const std::string& sensor,
                                     const Eigen::Isometry3d& truth) {
  ExtrinsicError e;
  std::string summary;
  for (const std::string& line : readLines(summary_json)) summary += line;
  const std::string key = "\"" + sensor + ".extrinsic\": [";
  const std::size_t found = summary.find(key);
  if (found == std::string::npos) return e;
  std::vector<double> x;
  std::size_t at = found + key.size();
  for (int i = 0; i < 7; ++i) {
    std::size_t used = 0;
    x.push_back(std::stod(summary.substr(at), &used));
    at = summary.find_first_not_of(", ", at + used);
  }
  const Eigen::Vector3d p(x[0], x[1], x[2]);
  const Eigen::Quaterniond q(x[6], x[3], x[4], x[5]);
  if (!p.allFinite() || !q.coeffs().allFinite()) return e;
  e.found = true;
  e.dp_m = p - truth.translation();
  const Eigen::AngleAxisd dR(q.normalized().toRotationMatrix() * truth.linear().transpose());
  e.dtheta_deg = dR.angle() * dR.axis() * 180.0 / M_PI;
  return e;
}

// One run of `config` (configs/sim/) with the sensor's extrinsic told `guess` (through
// `sensors.<sensor>.<matrix_key>.matrix`) and a prior of 5 cm / 2° (`extrinsic_sigma_m`,
// `extrinsic_sigma_deg`), `sets` added; the estimate's error against `truth` at the end.
// `status` and `log` say how the run went.
struct ExtrinsicRun {
  int status = -1;
  std::string log;
  ExtrinsicError error;
};
inline ExtrinsicRun runFromGuess(const std::string& config, const std::string& sensor, const std::string& matrix_key,
                                 const Eigen::Isometry3d& guess, const Eigen::Isometry3d& truth,
                                 const std::string& sets) {
  ExtrinsicRun r;
  const fs::path root = fs::temp_directory_path() / ("vilog_" + sensor + "_extrinsic_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const std::string key = "sensors." + sensor + ".";
  r.status = runVilog("run " + std::string(VILOG_SOURCE_DIR) + "/configs/sim/" + config + " " + sets + " --set '" +
                          key + matrix_key + ".matrix=" + matrixText(guess) + "' --set " + key +
                          "extrinsic_sigma_m=0.05 --set " + key + "extrinsic_sigma_deg=2.0 --out " + root.string(),
                      &r.log);
  if (r.status == 0) r.error = extrinsicError(root / "summary.json", sensor, truth);
  fs::remove_all(root);
  return r;
}

// The bound on a run from the 5 cm / 2° guess: every component within 2 cm and 0.2° of
// the truth at the end (printed with `tag`).
inline void expectEveryComponentFound(const ExtrinsicRun& run, const std::string& sensor, const std::string& tag) {
  ASSERT_EQ(run.status, 0) << run.log;
  const ExtrinsicError& e = run.error;
  ASSERT_TRUE(e.found) << sensor << ".extrinsic missing or not finite in summary.json";
  std::cout << "[ " << tag << " extrinsic ] from 5 cm / 2 deg off: dp " << e.dp_m.transpose() * 100.0
            << " cm, dtheta " << e.dtheta_deg.transpose() << " deg\n";
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(e.dp_m[i]), 0.02) << "translation axis " << i;
    EXPECT_LT(std::abs(e.dtheta_deg[i]), 0.2) << "rotation axis " << i;
  }
}

}  // namespace vilog::e2e
