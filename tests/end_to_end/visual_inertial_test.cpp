// The VI topology end to end (`configs/sim/urban_vi.yaml`, the suite's calibration guesses:
// T_b_c ~2 cm and 0.5° off, dt 0 against the true 15 ms, both estimated, the offset per
// keyframe): the camera's reprojection factors on triangulated features hold the IMU's drift.
// Urban 120 s: the 30 s static start (no parallax: no feature, topology I), then 90 s of
// driving. The bound is the required VI drift, 1 % of the distance driven (issue 12 asks
// it of the 1200 s run; the figures are in docs/benchmarks.md).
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
    root_ = fs::temp_directory_path() / ("vilog_visual_inertial_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    const std::string config = std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_vi.yaml";
    const std::string sets = " --set source.duration_s=120";
    run_status_ = runVilog("run " + config + sets + " --out " + (root_ / "run").string(), &run_log_);
    sim_status_ = runVilog("sim " + config + sets + " --out " + (root_ / "data").string(), &sim_log_);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static fs::path root_;
  static std::string run_log_, sim_log_;
  static int run_status_, sim_status_;
};

fs::path VisualInertialRun::root_;
std::string VisualInertialRun::run_log_, VisualInertialRun::sim_log_;
int VisualInertialRun::run_status_ = -1, VisualInertialRun::sim_status_ = -1;

// One test (gtest_discover_tests runs each test in a process of its own: two would simulate and
// run twice).
TEST_F(VisualInertialRun, DriftWithinOnePercentCameraActiveWhileDrivingOffsetFound) {
  ASSERT_EQ(run_status_, 0) << run_log_;
  ASSERT_EQ(sim_status_, 0) << sim_log_;
  const std::vector<TumPose> est = readTum(root_ / "run" / "trajectory.tum");
  const std::vector<TumPose> truth = readTum(root_ / "data" / "groundtruth.tum");
  ASSERT_FALSE(est.empty());
  for (const TumPose& p : est) ASSERT_TRUE(p.p_w_b.allFinite()) << p.stamp_ns;
  double at_s = 0.0;
  const double drift = anchoredDriftAt(est, truth, 120.0, &at_s);
  const double distance =
      pathLength(truth, est.front().stamp_ns, truth.front().stamp_ns + std::int64_t(at_s * 1e9));
  std::cout << "[ visual inertial ] drift " << drift << " m over " << distance << " m at " << at_s
            << " s (" << 100.0 * drift / distance << " %)\n";
  ASSERT_GT(distance, 50.0);  // the run drives
  // A feature is re-anchored or marginalised when its anchor leaves, never both (the kernel
  // would refuse the re-anchoring and say so).
  EXPECT_EQ(run_log_.find("both re-anchored and marginalised"), std::string::npos);
  EXPECT_EQ(run_log_.find("re-anchored '"), std::string::npos) << "every re-anchoring accepted";
  EXPECT_EQ(run_log_.find("for marginalisation: ignored"), std::string::npos);
  EXPECT_LT(drift, 0.01 * distance);

  // The camera is active in every window once the vehicle drives.
  const std::vector<std::string> rows = readLines(root_ / "run" / "topology.csv");
  ASSERT_GT(rows.size(), 2u);
  const std::vector<std::string> header = splitCsv(rows.front());
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t topology = column("topology");
  const std::size_t stamp = column("newest_stamp");
  ASSERT_LT(topology, header.size());
  const std::int64_t t0 = secondsTextToNs(splitCsv(rows[1])[stamp]);
  int driving = 0, vi = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string> row = splitCsv(rows[r]);
    if (nsToSeconds(secondsTextToNs(row[stamp]) - t0) < 35.0) continue;  // the static start
    ++driving;
    vi += row[topology] == "VI";
  }
  ASSERT_GT(driving, 300);
  EXPECT_EQ(vi, driving);

  // The newest keyframe's offset: 15 ms true, 0 the guess. The offset bound (0.5 ms on
  // the mean after 100 s) is for VIG over 3 seeds; here, VI over 90 s of driving, 1 ms.
  std::string summary;
  for (const std::string& line : readLines(root_ / "run" / "summary.json")) summary += line;
  const std::size_t key = summary.find("\"cam0.dt_s\": [");
  ASSERT_NE(key, std::string::npos) << summary;
  const double dt_s = std::stod(summary.substr(key + 14));
  std::cout << "[ visual inertial ] cam0.dt_s " << dt_s << " s (true 0.015)\n";
  EXPECT_NEAR(dt_s, 0.015, 0.001);
}

}  // namespace
