// The camera's outages end to end (issue 12, "Tests": darkness and camera.loss), VI on urban
// (`configs/sim/urban_vi.yaml`), 60 s: the static start, then driving with 5 s of darkness
// (frames without features) from 40 s and 4 s of loss (no frames) from 50 s (true time).
//   - V inactive for the interval: the windows whose newest keyframe is inside it, from one
//     camera expected gap (1.5 camera keyframe spacings, 0.3 s) after its start, read I; the
//     last window before it reads VI, and VI is back within 0.5 s after its end.
//   - The estimate continues: the windows go on through the interval (the kernel's own
//     keyframes, one per estimator.keyframe.max_interval_s = 1 s), every pose finite, and the
//     drift at the end (anchored at the first keyframe, as visual_inertial_test's) is at most
//     the same run's without the outages plus what the IMU alone drifted in them (the sum of
//     their d_out below): VI cannot take back a drift of position or yaw (unobservable), but
//     once V is back the error must not grow faster than without the outages.
//   - V returns without a jump. The step at the return is the error of the realtime estimate's
//     motion between the last I window and the first VI one, ‖Δp̂ − Δp‖ (positions anchored at
//     the first keyframe's true pose, as the drift is). V may correct what the IMU alone
//     drifted during the interval — the change of the realtime error over it, d_out — but no
//     more: step ≤ d_out + 3 σ_step, σ_step the RMS of the same step error over the VI windows
//     of the 5 s before the interval (what a normal keyframe-to-keyframe step is off by). The
//     figures also give the step against the normal keyframe-to-keyframe motion.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "run_util.h"

namespace {

using namespace vilog::e2e;  // NOLINT: test-local helpers

struct Outage {
  const char* name;
  double from_s, to_s;
};
constexpr Outage kOutages[] = {{"darkness", 40.0, 45.0}, {"loss", 50.0, 54.0}};
// The camera's expected gap: 1.5 camera keyframe spacings (keyframe_every 2 at 10 Hz).
constexpr double kCameraGapS = 0.3;

class CameraOutageRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    run_ = runAndSimulate("vilog_camera_outage", std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_vi.yaml",
                          "--set source.duration_s=60 --set 'source.camera.darkness=[[40.0, 45.0]]'"
                          " --set 'source.camera.loss=[[50.0, 54.0]]'");
    reference_ = runAndSimulate("vilog_camera_outage_reference",
                                std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_vi.yaml", "--set source.duration_s=60");
  }
  static void TearDownTestSuite() {
    fs::remove_all(run_.root);
    fs::remove_all(reference_.root);
  }
  static RunAndTruth run_, reference_;
};

RunAndTruth CameraOutageRun::run_;
RunAndTruth CameraOutageRun::reference_;

// One window: its newest keyframe's time after the start, topology, and the realtime position
// (anchored) with the true one.
struct WindowPose {
  double t_s = 0.0;
  std::string topology;
  Eigen::Vector3d p_est = Eigen::Vector3d::Zero(), p_true = Eigen::Vector3d::Zero();
};

// One test (gtest_discover_tests runs each test in a process of its own: two would simulate and
// run twice).
TEST_F(CameraOutageRun, CameraInactiveInTheIntervalEstimateContinuesReturnsWithoutAJump) {
  ASSERT_EQ(run_.run_status, 0) << run_.run_log;
  ASSERT_EQ(run_.sim_status, 0) << run_.sim_log;
  const std::vector<TumPose> truth = readTum(run_.root / "data" / "groundtruth.tum");
  const std::vector<TumPose> smoothed = readTum(run_.root / "run" / "trajectory.tum");
  const std::vector<TumPose> realtime = readTum(run_.root / "run" / "trajectory_realtime.tum");
  ASSERT_FALSE(truth.empty());
  ASSERT_FALSE(smoothed.empty());
  const std::int64_t t0 = truth.front().stamp_ns;
  // The anchoring of anchoredDriftAt: the first keyframe at its true pose.
  const TumPose* g0 = nullptr;
  for (const TumPose& g : truth) {
    if (g.stamp_ns == smoothed.front().stamp_ns) g0 = &g;
  }
  ASSERT_NE(g0, nullptr);
  const Eigen::Isometry3d T_anchor = isometryOf(*g0) * isometryOf(smoothed.front()).inverse();

  // topology.csv and trajectory_realtime.tum have one line per window, in the same order.
  const std::vector<std::string> lines = readLines(run_.root / "run" / "topology.csv");
  ASSERT_EQ(lines.size(), realtime.size() + 1);
  const std::vector<std::string> header = splitCsv(lines[0]);
  const auto topo_col = static_cast<std::size_t>(std::find(header.begin(), header.end(), "topology") - header.begin());
  ASSERT_LT(topo_col, header.size());
  std::vector<WindowPose> windows;
  for (std::size_t i = 0; i < realtime.size(); ++i) {
    ASSERT_TRUE(realtime[i].p_w_b.allFinite()) << "window " << i;
    const auto p_true = truthAt(truth, realtime[i].stamp_ns);
    ASSERT_TRUE(p_true.has_value());
    windows.push_back({nsToSeconds(realtime[i].stamp_ns - t0), splitCsv(lines[i + 1]).at(topo_col),
                       T_anchor * realtime[i].p_w_b, *p_true});
  }
  auto stepError = [&](std::size_t i) {
    return ((windows[i].p_est - windows[i - 1].p_est) - (windows[i].p_true - windows[i - 1].p_true)).norm();
  };
  auto error = [&](std::size_t i) { return windows[i].p_est - windows[i].p_true; };

  double imu_drift = 0.0;  // the sum of the intervals' d_out
  for (const Outage& o : kOutages) {
    SCOPED_TRACE(o.name);
    // The last window before, those inside, the first one after.
    std::size_t before = 0, first_inside = windows.size(), last_inside = 0;
    int inside = 0;
    for (std::size_t i = 0; i < windows.size(); ++i) {
      if (windows[i].t_s < o.from_s) before = i;
      if (windows[i].t_s > o.from_s + kCameraGapS && windows[i].t_s < o.to_s) {
        ++inside;
        first_inside = std::min(first_inside, i);
        last_inside = i;
        EXPECT_EQ(windows[i].topology, "I") << "window at " << windows[i].t_s << " s";
      }
    }
    EXPECT_EQ(windows[before].topology, "VI");
    // The windows go on: one a second at least (the kernel's max_interval_s).
    EXPECT_GE(inside, static_cast<int>(o.to_s - o.from_s - kCameraGapS) - 1);
    ASSERT_LT(first_inside, windows.size());
    std::size_t back = last_inside + 1;
    while (back < windows.size() && windows[back].topology != "VI") ++back;
    ASSERT_LT(back, windows.size()) << "V does not return";
    EXPECT_LE(windows[back].t_s, o.to_s + 0.5) << "V returns at " << windows[back].t_s << " s";

    // The step at the return against what the IMU drifted in the interval and the normal step.
    double sum2 = 0.0, motion = 0.0;
    int normal = 0;
    for (std::size_t i = 1; i <= before; ++i) {
      if (windows[i].t_s < o.from_s - 5.0 || windows[i].topology != "VI" || windows[i - 1].topology != "VI") continue;
      sum2 += stepError(i) * stepError(i);
      motion += (windows[i].p_true - windows[i - 1].p_true).norm();
      ++normal;
    }
    ASSERT_GT(normal, 10);
    const double sigma_step = std::sqrt(sum2 / normal), normal_motion = motion / normal;
    const double d_out = (error(back - 1) - error(before)).norm();
    const double step = stepError(back);
    std::cout << "[ camera outage ] " << o.name << " " << o.from_s << "-" << o.to_s << " s: " << inside
              << " I windows; VI again at " << windows[back].t_s << " s; error " << error(before).norm()
              << " m before, " << error(back - 1).norm() << " m at the end (change d_out " << d_out
              << " m), " << error(back).norm() << " m after the return, " << error(std::min(back + 15, windows.size() - 1)).norm()
              << " m 3 s later; step at the return " << step << " m (normal step error RMS " << sigma_step
              << " m, normal keyframe motion " << normal_motion << " m)\n";
    EXPECT_LE(step, d_out + 3.0 * sigma_step);
    imu_drift += d_out;
  }

  ASSERT_EQ(reference_.run_status, 0) << reference_.run_log;
  ASSERT_EQ(reference_.sim_status, 0) << reference_.sim_log;
  const DriftOfRun d = driftOfRun(run_, 60.0), ref = driftOfRun(reference_, 60.0);
  ASSERT_TRUE(d.finite);
  ASSERT_TRUE(ref.finite);
  std::cout << "[ camera outage ] drift " << d.drift_m << " m over " << d.distance_m << " m at " << d.at_s << " s ("
            << 100.0 * d.drift_m / d.distance_m << " %); without the outages " << ref.drift_m << " m ("
            << 100.0 * ref.drift_m / ref.distance_m << " %); IMU alone in them " << imu_drift << " m\n";
  EXPECT_LE(d.drift_m, ref.drift_m + imu_drift);
}

}  // namespace
