// The run's output folder: each file's exact text for a small hand-made run, the refusal of
// non-finite poses, the metrics against a known offset, and no leak of ground truth.
#include "output/run_outputs.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "config/config_writer.h"
#include "output/run_summary.h"
#include "output_test_util.h"
#include "vilog/errors.h"

namespace vilog::kernel {
namespace {

using testing::OutputFolderTest;
using testing::readFile;
using ::testing::HasSubstr;

// A large Unix stamp (EuRoC's epoch): 1403715523.912 s; a double would lose the nanoseconds.
constexpr Timestamp kT0 = 1403715523912000000;
constexpr Timestamp kT1 = 1403715524012000001;
constexpr Timestamp kTm = 1403715523812000000;

KeyframeEstimate keyframe(KeyframeId id, Timestamp stamp, Eigen::Vector3d p,
                          Eigen::Quaterniond q = Eigen::Quaterniond::Identity()) {
  KeyframeEstimate k;
  k.id = id;
  k.stamp = stamp;
  k.T_w_b = Pose(p, q);
  return k;
}

YAML::Node smallConfig() { return YAML::Load("estimator: {window: 20}\nlm: [4, 6]\n"); }

WindowRecord window0() {
  WindowRecord w;
  w.index = 0;
  w.oldest = kTm;
  w.newest_stamp = kT0;
  w.topology = "IG";
  w.factors_before = {{'I', 2}, {'G', 3}, {'P', 1}, {'W', 4}};
  w.factors_after = {{'I', 2}, {'G', 2}, {'P', 1}, {'W', 4}};
  w.degraded = {{'G', 1, "gnss0"}};
  w.culled = {CulledFactor{7, "gnss0", 'G', 1, kT0, 30.5, 3, true, {{"nav/1/pose", kT0}, {"calib/gnss0/lever_arm", std::nullopt}}}};
  w.backend_ms = 1.5;
  w.newest = keyframe(1, kT0, {1.25, -2.0, 0.125});
  w.calibration = {{"gnss0.lever_arm", {0.0, -0.07, -0.365}},
                   {"imu0.g_norm", {9.80665}},
                   {"odd,key", {1.0}}};
  w.calib_rank = -1;
  w.calib_min_eigenvalue = 0.0;
  return w;
}

WindowRecord window1() {
  WindowRecord w;
  w.index = 1;
  w.oldest = kT0;
  w.newest_stamp = kT1;
  w.topology = "I";
  w.factors_before = {{'I', 3}, {'G', 1}, {'P', 1}, {'X', 1}, {'V', 2}};
  w.factors_after = {{'I', 3}, {'G', 0}, {'P', 1}, {'X', 1}, {'V', 0}};
  w.degraded = {{'G', 2, "gnss0"}, {'V', 2, "cam0"}};
  w.culled = {CulledFactor{12, "cam0", 'V', 2, kT1, 14.25, 2, false, {{"feat/cam0/42", kT0}, {"nav/1/pose", kT0}, {"nav/2/pose", kT1}}},
              CulledFactor{13, "w0", 'W', kNoKeyframe, 0, std::numeric_limits<double>::infinity(), 1, false, {}}};
  w.degenerate = {{'L', 1, "lidar0"}, {'L', 2, "lidar0"}};
  w.failed = {'V'};
  w.backend_ms = 2.25;
  // A quaternion of norm 2: written normalised (0, 0, 0.6, 0.8).
  w.newest = keyframe(2, kT1, {3.0, -4.5, 0.25}, Eigen::Quaterniond(1.6, 0.0, 0.0, 1.2));
  w.calibration = {{"gnss0.lever_arm", {0.01, -0.07, -0.365}},
                   {"cam0.dt_s", {0.0125}},
                   {"imu0.g_norm", {9.8, 0.1}}};
  w.calib_rank = 3;
  w.calib_min_eigenvalue = 2.5e-7;
  return w;
}

std::vector<KeyframeEstimate> lastWindow() {
  const Eigen::Quaterniond q(0.8, 0.0, 0.0, 0.6);
  return {keyframe(1, kT0, {1.5, -2.25, 0.125}, q), keyframe(2, kT1, {3.0, -4.5, 0.25}, q)};
}

// The hand-made run: two windows, keyframe 0 marginalised between them, keyframes 1 and 2 in
// the last window (their smoothed poses differ from the realtime ones).
void writeSmallRun(const std::string& dir,
                   const std::optional<std::vector<GroundTruthPose>>& ground_truth) {
  RunOutputs outputs(dir, smallConfig());
  outputs.addWindow(window0());
  outputs.addMarginalized(keyframe(0, kTm, {0.0, 1.0, 0.0}));
  outputs.addWindow(window1());
  RunTotals totals;
  totals.data_duration_s = 1.5;
  totals.wall_s = 0.5;
  outputs.finish(lastWindow(), totals, ground_truth);
}

// The ground truth of the small run: its trajectory.tum poses shifted by +1 m along x.
std::vector<GroundTruthPose> shiftedGroundTruth() {
  std::vector<GroundTruthPose> gt;
  gt.push_back({kTm, Pose({1.0, 1.0, 0.0}, Eigen::Quaterniond::Identity())});
  for (const KeyframeEstimate& k : lastWindow()) {
    gt.push_back({k.stamp, Pose(k.T_w_b.p + Eigen::Vector3d(1.0, 0.0, 0.0), k.T_w_b.q)});
  }
  return gt;
}

// summary.json with its one process-dependent line (the peak RSS) masked.
std::string maskPeakRss(const std::string& summary) {
  return std::regex_replace(summary, std::regex("\"peak_rss_mb\": [^,\n]*"),
                            "\"peak_rss_mb\": RSS");
}

using RunOutputsTest = OutputFolderTest;

TEST_F(RunOutputsTest, TrajectoryFilesHaveTheExpectedText) {
  writeSmallRun(path("run"), std::nullopt);
  EXPECT_EQ(readFile(path("run/trajectory.tum")),
            "1403715523.812000000 0.000000000 1.000000000 0.000000000 0.000000000 0.000000000 "
            "0.000000000 1.000000000\n"
            "1403715523.912000000 1.500000000 -2.250000000 0.125000000 0.000000000 0.000000000 "
            "0.600000000 0.800000000\n"
            "1403715524.012000001 3.000000000 -4.500000000 0.250000000 0.000000000 0.000000000 "
            "0.600000000 0.800000000\n");
  EXPECT_EQ(readFile(path("run/trajectory_realtime.tum")),
            "1403715523.912000000 1.250000000 -2.000000000 0.125000000 0.000000000 0.000000000 "
            "0.000000000 1.000000000\n"
            "1403715524.012000001 3.000000000 -4.500000000 0.250000000 0.000000000 0.000000000 "
            "0.600000000 0.800000000\n");
}

TEST_F(RunOutputsTest, TablesHaveTheExpectedText) {
  writeSmallRun(path("run"), std::nullopt);
  EXPECT_EQ(readFile(path("run/calibration.csv")),
            "window,newest_stamp,gnss0.lever_arm[0],gnss0.lever_arm[1],gnss0.lever_arm[2],"
            "imu0.g_norm,\"odd,key\",calib_rank,calib_min_eigenvalue,extra\n"
            "0,1403715523.912000000,0,-0.07,-0.365,9.80665,1,-1,0,\n"
            "1,1403715524.012000001,0.01,-0.07,-0.365,,,3,2.5e-07,"
            "cam0.dt_s=0.0125;imu0.g_norm=9.8 0.1\n");
  EXPECT_EQ(readFile(path("run/topology.csv")),
            "window,newest_stamp,topology,L_before,L_after,V_before,V_after,I_before,I_after,"
            "G_before,G_after,P_before,P_after,W_before,W_after,other_factors,degraded,failed,"
            "degenerate\n"
            "0,1403715523.912000000,IG,0,0,0,0,2,2,3,2,1,1,4,4,,G:gnss0@1,,\n"
            "1,1403715524.012000001,I,0,0,2,0,3,3,1,0,1,1,0,0,X:1/1,G:gnss0@2;V:cam0@2,V,"
            "L:lidar0@1;L:lidar0@2\n");
  EXPECT_EQ(readFile(path("run/culling.csv")),
            "window,factor,sensor,modality,keyframe,keyframe_stamp,d2,dim,frame_degraded,blocks\n"
            "0,7,gnss0,G,1,1403715523.912000000,30.5,3,1,nav/1/pose@1403715523.912000000 calib/gnss0/lever_arm\n"
            "1,12,cam0,V,2,1403715524.012000001,14.25,2,0,feat/cam0/42@1403715523.912000000 "
            "nav/1/pose@1403715523.912000000 nav/2/pose@1403715524.012000001\n"
            "1,13,w0,W,,,inf,1,0,\n");
  EXPECT_EQ(readFile(path("run/timing.csv")),
            "window,newest_stamp,backend_ms\n"
            "0,1403715523.912000000,1.5\n"
            "1,1403715524.012000001,2.25\n");
}

TEST_F(RunOutputsTest, ConfigIsTheEffectiveConfig) {
  writeSmallRun(path("run"), std::nullopt);
  const std::string text = readFile(path("run/config.yaml"));
  // writeEffectiveConfig's comment lines, then emitConfig's text.
  ASSERT_EQ(text.rfind('#', 0), 0u);
  std::size_t body = 0;
  while (text.compare(body, 1, "#") == 0) body = text.find('\n', body) + 1;
  EXPECT_EQ(text.substr(body), emitConfig(smallConfig()));
  const YAML::Node read = YAML::LoadFile(path("run/config.yaml"));
  EXPECT_EQ(read["estimator"]["window"].as<int>(), 20);
  EXPECT_EQ(read["lm"][1].as<int>(), 6);
}

TEST_F(RunOutputsTest, SummaryHasTheExpectedText) {
  writeSmallRun(path("run"), std::nullopt);
  EXPECT_EQ(maskPeakRss(readFile(path("run/summary.json"))),
            "{\n"
            "  \"windows\": 2,\n"
            "  \"keyframes\": 3,\n"
            "  \"backend_ms_median\": 1.875,\n"
            "  \"backend_ms_p99\": 2.25,\n"
            "  \"backend_ms_mean\": 1.875,\n"
            "  \"backend_ms_max\": 2.25,\n"
            "  \"data_duration_s\": 1.5,\n"
            "  \"wall_s\": 0.5,\n"
            "  \"realtime_factor\": 3,\n"
            "  \"peak_rss_mb\": RSS,\n"
            "  \"calib_rank\": 3,\n"
            "  \"calib_min_eigenvalue\": 2.5e-07,\n"
            "  \"calibration\": {\n"
            "    \"gnss0.lever_arm\": [0.01, -0.07, -0.365],\n"
            "    \"cam0.dt_s\": [0.0125],\n"
            "    \"imu0.g_norm\": [9.8, 0.1]\n"
            "  },\n"
            "  \"topology_counts\": {\n"
            "    \"I\": 1,\n"
            "    \"IG\": 1\n"
            "  }\n"
            "}\n");
  // The peak RSS is this process's high-water mark: a positive number of MiB.
  const YAML::Node summary = YAML::LoadFile(path("run/summary.json"));
  EXPECT_GT(summary["peak_rss_mb"].as<double>(), 1.0);
}

TEST_F(RunOutputsTest, SummaryIsParseableJsonWithMetricsAgainstAShiftedTruth) {
  writeSmallRun(path("run"), shiftedGroundTruth());
  // yaml-cpp reads JSON (a YAML 1.2 subset).
  const YAML::Node summary = YAML::LoadFile(path("run/summary.json"));
  ASSERT_TRUE(summary.IsMap());
  EXPECT_NEAR(summary["ate_m_noalign"].as<double>(), 1.0, 1e-9);
  EXPECT_NEAR(summary["ate_m"].as<double>(), 0.0, 1e-6);
  EXPECT_NEAR(summary["are_deg"].as<double>(), 0.0, 1e-6);
  EXPECT_EQ(summary["matched_poses"].as<int>(), 3);
  EXPECT_EQ(summary["windows"].as<int>(), 2);
  EXPECT_DOUBLE_EQ(summary["realtime_factor"].as<double>(), 3.0);
  ASSERT_TRUE(summary["calibration"]["gnss0.lever_arm"].IsSequence());
  EXPECT_DOUBLE_EQ(summary["calibration"]["gnss0.lever_arm"][2].as<double>(), -0.365);
  EXPECT_EQ(summary["topology_counts"]["IG"].as<int>(), 1);
  EXPECT_FALSE(summary["accuracy_error"]);
}

TEST_F(RunOutputsTest, MetricsOnALongerTrajectoryOffsetByOneMetre) {
  const int n = 200;
  std::vector<KeyframeEstimate> estimate;
  std::vector<GroundTruthPose> gt;
  for (int i = 0; i < n; ++i) {
    const double a = 0.05 * i;
    const Eigen::Vector3d p(10.0 * std::cos(a), 10.0 * std::sin(a), 0.01 * i);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(a + 0.3, Eigen::Vector3d::UnitZ()));
    const Timestamp t = kT0 + static_cast<Timestamp>(i) * 100000000;
    estimate.push_back(keyframe(i, t, p, q));
    gt.push_back({t, Pose(p + Eigen::Vector3d(0.0, 0.0, 1.0), q)});
  }
  {
    RunOutputs outputs(path("run"), smallConfig());
    for (int i = 0; i < n - 20; ++i) outputs.addMarginalized(estimate[i]);
    outputs.finish(std::vector<KeyframeEstimate>(estimate.end() - 20, estimate.end()), RunTotals{},
                   gt);
  }
  const YAML::Node summary = YAML::LoadFile(path("run/summary.json"));
  EXPECT_NEAR(summary["ate_m_noalign"].as<double>(), 1.0, 1e-8);
  EXPECT_NEAR(summary["ate_m"].as<double>(), 0.0, 1e-6);
  EXPECT_NEAR(summary["are_deg"].as<double>(), 0.0, 1e-5);
  EXPECT_EQ(summary["matched_poses"].as<int>(), n);
  EXPECT_EQ(summary["keyframes"].as<int>(), n);
  // No window: no backend statistics, no realtime factor (wall time 0).
  EXPECT_TRUE(summary["backend_ms_median"].IsNull());
  EXPECT_TRUE(summary["backend_ms_p99"].IsNull());
  EXPECT_TRUE(summary["realtime_factor"].IsNull());
  EXPECT_EQ(summary["windows"].as<int>(), 0);
}

TEST_F(RunOutputsTest, DegenerateTruthGivesNullMetricsAndTheReason) {
  // Three collinear matched positions: the SE(3) alignment is degenerate.
  std::vector<GroundTruthPose> gt;
  for (int i = 0; i < 3; ++i) {
    gt.push_back({kT0 + i * 100000000LL, Pose({1.0 * i, 0.0, 0.0}, Eigen::Quaterniond::Identity())});
  }
  {
    RunOutputs outputs(path("run"), smallConfig());
    std::vector<KeyframeEstimate> last;
    for (int i = 0; i < 3; ++i) last.push_back(keyframe(i, gt[i].stamp, gt[i].T_w_b.p));
    outputs.finish(last, RunTotals{}, gt);
  }
  const YAML::Node summary = YAML::LoadFile(path("run/summary.json"));
  EXPECT_TRUE(summary["ate_m"].IsNull());
  EXPECT_TRUE(summary["ate_m_noalign"].IsNull());
  EXPECT_FALSE(summary["accuracy_error"].as<std::string>().empty());
}

TEST_F(RunOutputsTest, NoLeakOfTruth) {
  writeSmallRun(path("without"), std::nullopt);
  writeSmallRun(path("with"), shiftedGroundTruth());
  for (const char* name : {"trajectory.tum", "trajectory_realtime.tum", "calibration.csv",
                           "topology.csv", "culling.csv", "timing.csv", "config.yaml"}) {
    const std::string a = readFile(path(std::string("without/") + name));
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, readFile(path(std::string("with/") + name))) << name;
  }
  // summary.json: the same text once the metric lines are taken out (and the process's peak
  // RSS, which may grow between the two runs of this test, masked).
  std::istringstream with(maskPeakRss(readFile(path("with/summary.json"))));
  std::string without_metrics;
  std::vector<std::string> removed;
  for (std::string line; std::getline(with, line);) {
    bool metric = false;
    for (const std::string& key : summaryMetricKeys()) {
      metric = metric || line.rfind("  \"" + key + "\":", 0) == 0;
    }
    if (metric) {
      removed.push_back(line);
    } else {
      without_metrics += line + '\n';
    }
  }
  EXPECT_EQ(removed.size(), 4u);
  EXPECT_EQ(without_metrics, maskPeakRss(readFile(path("without/summary.json"))));
}

TEST_F(RunOutputsTest, NonFinitePoseIsRefusedNamingTheStamp) {
  RunOutputs outputs(path("run"), smallConfig());
  outputs.addWindow(window0());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  try {
    outputs.addMarginalized(keyframe(0, kTm, {0.0, nan, 0.0}));
    FAIL() << "a NaN position was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("1403715523.812000000"));
    EXPECT_THAT(e.what(), HasSubstr("non-finite"));
    EXPECT_EQ(dynamic_cast<const InputError*>(&e), nullptr) << "an internal failure, not input";
  }
  WindowRecord bad = window1();
  bad.newest.T_w_b.q.coeffs()[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(outputs.addWindow(bad), std::runtime_error);
  outputs.finish({}, RunTotals{}, std::nullopt);
  // Nothing of the refused pose or window was written.
  EXPECT_EQ(readFile(path("run/trajectory.tum")), "");
  const std::string timing = readFile(path("run/timing.csv"));
  EXPECT_EQ(timing, "window,newest_stamp,backend_ms\n0,1403715523.912000000,1.5\n");
  for (const char* name : {"trajectory_realtime.tum", "calibration.csv", "topology.csv"}) {
    const std::string text = readFile(path(std::string("run/") + name));
    EXPECT_EQ(text.find("nan"), std::string::npos) << name;
    EXPECT_EQ(text.find("inf"), std::string::npos) << name;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'),
              std::string(name) == "trajectory_realtime.tum" ? 1 : 2)
        << name;
  }
}

TEST_F(RunOutputsTest, PosesOutOfTimeOrderAreRefused) {
  RunOutputs outputs(path("run"), smallConfig());
  outputs.addMarginalized(keyframe(1, kT0, {0.0, 0.0, 0.0}));
  EXPECT_THROW(outputs.addMarginalized(keyframe(0, kTm, {0.0, 0.0, 0.0})), std::runtime_error);
  EXPECT_THROW(outputs.finish({keyframe(0, kTm, {0.0, 0.0, 0.0})}, RunTotals{}, std::nullopt),
               std::runtime_error);
}

TEST_F(RunOutputsTest, FilesAreOnDiskAfterEachWindow) {
  RunOutputs outputs(path("run"), smallConfig());
  outputs.addWindow(window0());
  // Streamed: a run stopped here leaves complete files.
  EXPECT_EQ(readFile(path("run/culling.csv")),
            "window,factor,sensor,modality,keyframe,keyframe_stamp,d2,dim,frame_degraded,blocks\n"
            "0,7,gnss0,G,1,1403715523.912000000,30.5,3,1,nav/1/pose@1403715523.912000000 calib/gnss0/lever_arm\n");
  EXPECT_EQ(readFile(path("run/timing.csv")),
            "window,newest_stamp,backend_ms\n0,1403715523.912000000,1.5\n");
  const std::string topology = readFile(path("run/topology.csv"));
  EXPECT_EQ(std::count(topology.begin(), topology.end(), '\n'), 2);
  EXPECT_FALSE(std::filesystem::exists(path("run/summary.json")));
}

TEST_F(RunOutputsTest, StaleSummaryOfAnEarlierRunIsRemoved) {
  std::filesystem::create_directories(path("run"));
  std::ofstream(path("run/summary.json")) << "{\"ate_m\": 0.01}\n";
  RunOutputs outputs(path("run"), smallConfig());
  EXPECT_FALSE(std::filesystem::exists(path("run/summary.json")));
}

TEST_F(RunOutputsTest, UnwritableFolderIsAnInputError) {
  // A file where the folder should be (root ignores permission bits, so no chmod here).
  std::ofstream(path("file")) << "x";
  try {
    RunOutputs outputs(path("file/run"), smallConfig());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path("file/run")));
  }
  // A folder in place of one of the files.
  std::filesystem::create_directories(path("run/topology.csv"));
  try {
    RunOutputs outputs(path("run"), smallConfig());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("topology.csv"));
  }
}

TEST_F(RunOutputsTest, CallsAfterFinishAreRefused) {
  RunOutputs outputs(path("run"), smallConfig());
  outputs.finish({}, RunTotals{}, std::nullopt);
  EXPECT_THROW(outputs.addWindow(window0()), std::logic_error);
  EXPECT_THROW(outputs.finish({}, RunTotals{}, std::nullopt), std::logic_error);
  // No window: every table still has its header.
  EXPECT_EQ(readFile(path("run/calibration.csv")),
            "window,newest_stamp,calib_rank,calib_min_eigenvalue,extra\n");
  EXPECT_EQ(readFile(path("run/trajectory.tum")), "");
}

}  // namespace
}  // namespace vilog::kernel

namespace vilog::kernel {
namespace {

// The GNSS heading alignment changes the world frame mid-run: keyframes that left the window
// before it are re-expressed, so trajectory.tum is in one frame; those after are taken as given.
TEST_F(RunOutputsTest, WorldTransformReExpressesKeyframesThatAlreadyLeft) {
  RunOutputs outputs(path("run"), smallConfig());
  outputs.addMarginalized(keyframe(0, kT0, {1.0, 0.0, 2.0}));
  const Pose T_new_old(Eigen::Vector3d(10.0, 20.0, 0.0),
                       Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())));
  outputs.transformWorld(T_new_old);
  outputs.addMarginalized(keyframe(1, kT0 + 1000000000, {5.0, 6.0, 7.0}));
  outputs.finish({}, RunTotals{}, std::nullopt);
  const std::string text = readFile(path("run/trajectory.tum"));
  // (1, 0, 2) rotated 90° about z is (0, 1, 2), plus (10, 20, 0); its orientation turns too.
  EXPECT_NE(text.find(" 10.000000000 21.000000000 2.000000000 0.000000000 0.000000000 0.707106781 "
                      "0.707106781\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(" 5.000000000 6.000000000 7.000000000 0.000000000 0.000000000 0.000000000 "
                      "1.000000000\n"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace vilog::kernel
