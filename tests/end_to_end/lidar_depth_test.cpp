// LVI with the LiDAR's depth as a prior on the camera's features (configs/sim/urban_lvi.yaml,
// issue 12) against the same run with `depth_prior: false` (triangulation only): urban 60 s,
// seed 7 (the 30 s static start, then 30 s of driving), the suite's calibration guesses. Both
// runs write the camera's feature_log; a feature's true depth is its landmark (the simulator's
// cam0_tracks.csv) in the anchor's true camera frame (groundtruth.tum at the anchor keyframe's
// stamp, interpolated; urban.yaml's true T_b_c). Bounds with margin on what was measured
// (docs/benchmarks.md, the camera's LiDAR depth): priors on >= 15 % of the features (23 %), the
// priors within 1 % of the true depth (median; 0.3 %) and >= 90 % of them within 3 sigma (99 %), the
// prior's features estimated within 1.5 % of their depth (median, while driving: 0.8 %) and
// better than the triangulated ones (2.2 %), ATE and drift with the priors no worse than without
// (0.047 against 0.064 m, 0.27 against 0.34 m), the camera active in every window.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <gtest/gtest.h>

#include "run_util.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

constexpr double kDrivingS = 32.0;  // the static start ends at 30 s

struct DepthErrors {
  // |1/λ − Z_true| / Z_true at each anchor's leaving while driving: the features that got a
  // depth prior (at their first anchor; later anchors too, the prior dropped) and the others.
  std::vector<double> prior, triangulated;
  // The priors themselves (the whole run): |Z_prior − Z_true| / Z_true, and whether within 3σ.
  std::vector<double> prior_error;
  int prior_within_3_sigma = 0;
};

// The true pose at `stamp_ns` (linear in position, normalised lerp in rotation: 10 ms samples).
Eigen::Isometry3d truePoseAt(const std::vector<TumPose>& truth, std::int64_t stamp_ns) {
  auto it = std::lower_bound(truth.begin(), truth.end(), stamp_ns,
                             [](const TumPose& a, std::int64_t t) { return a.stamp_ns < t; });
  if (it == truth.end()) --it;
  if (it == truth.begin()) ++it;
  const TumPose& a = *(it - 1);
  const TumPose& b = *it;
  const double s = static_cast<double>(stamp_ns - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  const Eigen::Quaterniond qa = Eigen::Quaterniond(isometryOf(a).linear());
  const Eigen::Quaterniond qb = Eigen::Quaterniond(isometryOf(b).linear());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = qa.slerp(s, qb).toRotationMatrix();
  T.translation() = a.p_w_b + s * (b.p_w_b - a.p_w_b);
  return T;
}

DepthErrors depthErrors(const fs::path& log, const fs::path& data, const Eigen::Isometry3d& T_b_c) {
  std::map<std::uint64_t, Eigen::Vector3d> landmarks;
  for (const std::string& line : readLines(data / "cam0_tracks.csv")) {
    if (line.empty() || line[0] == '#' || line.rfind("track_id", 0) == 0) continue;
    const std::vector<std::string> f = splitCsv(line);
    landmarks[std::stoull(f[0])] = Eigen::Vector3d(std::stod(f[2]), std::stod(f[3]), std::stod(f[4]));
  }
  const std::vector<TumPose> truth = readTum(data / "groundtruth.tum");
  DepthErrors out;
  const std::vector<std::string> rows = readLines(log);
  std::set<std::uint64_t> with_prior;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    // id,anchor_stamp_ns,x,y,lambda,lambda_made,prior_z_m,prior_sigma_m,prior_gap_s
    const std::vector<std::string> f = splitCsv(rows[i]);
    if (f.size() != 9) continue;
    const std::uint64_t id = std::stoull(f[0]);
    const auto lm = landmarks.find(id);
    if (lm == landmarks.end()) continue;
    const std::int64_t stamp = std::stoll(f[1]);
    const double z_true = ((truePoseAt(truth, stamp) * T_b_c).inverse() * lm->second).z();
    const double prior_z = std::stod(f[6]), prior_sigma = std::stod(f[7]);
    if (prior_z > 0.0) {  // the anchor the prior was cast from
      with_prior.insert(id);
      out.prior_error.push_back(std::abs(prior_z - z_true) / z_true);
      out.prior_within_3_sigma += std::abs(prior_z - z_true) <= 3.0 * prior_sigma;
    }
    if (nsToSeconds(stamp - truth.front().stamp_ns) < kDrivingS) continue;
    const double lambda = std::stod(f[4]);
    const double error = lambda > 0.0 ? std::abs(1.0 / lambda - z_true) / z_true : 1e9;
    (with_prior.count(id) != 0 ? out.prior : out.triangulated).push_back(error);
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double calibrationValue(const YAML::Node& summary, const std::string& key) {
  const YAML::Node v = summary["calibration"][key];
  return v.IsDefined() ? v[0].as<double>() : std::nan("");
}

// One test (gtest_discover_tests runs each test in a process of its own).
TEST(LidarDepthRun, PriorsOnAShareOfTheFeaturesBetterDepthsNoWorseTrajectory) {
  const fs::path root = fs::temp_directory_path() / ("vilog_lidar_depth_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string config = std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_lvi.yaml";
  const std::string sets = " --set source.duration_s=60 --set source.seed=7";
  std::string log;
  ASSERT_EQ(runVilog("sim " + config + sets + " --out " + (root / "data").string(), &log), 0) << log;
  std::string log_on, log_off;
  ASSERT_EQ(runVilog("run " + config + sets + " --set sensors.cam0.feature_log=" + (root / "on.csv").string() +
                         " --out " + (root / "on").string(),
                     &log_on),
            0)
      << log_on;
  ASSERT_EQ(runVilog("run " + config + sets + " --set sensors.cam0.depth_prior=false --set sensors.cam0.feature_log=" +
                         (root / "off.csv").string() + " --out " + (root / "off").string(),
                     &log_off),
            0)
      << log_off;

  const YAML::Node suite = YAML::LoadFile(std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban.yaml");
  const YAML::Node m = suite["source"]["truth"]["cam0"]["T_b_c"]["matrix"];
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) M(r, c) = m[r][c].as<double>();
  }
  Eigen::Isometry3d T_b_c = Eigen::Isometry3d::Identity();
  T_b_c.linear() = Eigen::Quaterniond(Eigen::Matrix3d(M.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
  T_b_c.translation() = M.topRightCorner<3, 1>();

  const YAML::Node on = YAML::LoadFile((root / "on" / "summary.json").string());
  const YAML::Node off = YAML::LoadFile((root / "off" / "summary.json").string());
  const double made = calibrationValue(on, "cam0.features_made");
  const double priors = calibrationValue(on, "cam0.depth_priors_made");
  EXPECT_EQ(calibrationValue(off, "cam0.depth_priors_made"), 0.0);
  const DepthErrors e_on = depthErrors(root / "on.csv", root / "data", T_b_c);
  const DepthErrors e_off = depthErrors(root / "off.csv", root / "data", T_b_c);
  const std::vector<TumPose> truth = readTum(root / "data" / "groundtruth.tum");
  const auto driftOf = [&](const char* dir) {
    const std::vector<TumPose> est = readTum(root / dir / "trajectory.tum");
    return anchoredDriftAt(est, truth, 60.0);
  };
  const double drift_on = driftOf("on"), drift_off = driftOf("off");
  const double ate_on = on["ate_m"].as<double>(), ate_off = off["ate_m"].as<double>();
  std::cout << "[ lidar depth ] features " << made << ", with a depth prior " << priors << " ("
            << 100.0 * priors / made << " %); relative depth error while driving, median: prior features "
            << 100.0 * median(e_on.prior) << " % (" << e_on.prior.size() << "), triangulated "
            << 100.0 * median(e_on.triangulated) << " % (" << e_on.triangulated.size()
            << "); without priors, triangulated " << 100.0 * median(e_off.triangulated) << " % ("
            << e_off.triangulated.size() << "); ATE " << ate_on << " m against " << ate_off << " m, drift at 60 s "
            << drift_on << " m against " << drift_off << " m\n";
  const double within = e_on.prior_error.empty() ? 0.0
                                                 : static_cast<double>(e_on.prior_within_3_sigma) / e_on.prior_error.size();
  std::cout << "[ lidar depth ] the priors against the truth: median |error| " << 100.0 * median(e_on.prior_error)
            << " % of the depth, " << 100.0 * within << " % within 3 sigma (" << e_on.prior_error.size() << ")\n";
  EXPECT_GE(priors, 0.15 * made);
  ASSERT_GT(e_on.prior_error.size(), 50u);
  EXPECT_LT(median(e_on.prior_error), 0.01);
  EXPECT_GE(within, 0.9);
  ASSERT_GT(e_on.prior.size(), 30u);
  EXPECT_LT(median(e_on.prior), 0.015);
  EXPECT_LT(median(e_on.prior), median(e_on.triangulated));
  EXPECT_LE(ate_on, ate_off + 0.01);
  EXPECT_LE(drift_on, drift_off + 0.05);
  // The camera is active in every window with the priors (features from the static start on).
  int lvi = 0, rows = 0;
  for (const auto& row : topologyRowsAfter(root / "on" / "topology.csv", 2.0)) {
    ++rows;
    lvi += columnOf(row, "topology") == "LVI";
  }
  ASSERT_GT(rows, 250);
  EXPECT_EQ(lvi, rows);
  fs::remove_all(root);
}

}  // namespace
