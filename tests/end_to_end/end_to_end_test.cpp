// `vilog run` end to end through the plugin host: simulated urban IG data, live and replayed
// from a data-set folder, with and without ground truth.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "run_util.h"

namespace {

namespace fs = std::filesystem;

using vilog::e2e::runVilog;

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One shared scratch folder: the runs take a few seconds, so they are made once.
class UrbanIgEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("vilog_e2e_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    config_ = std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_ig.yaml";
    // 150 s: the 30 s static start, the heading alignment after ~20 m, then GNSS-aided driving.
    sets_ = " --set source.duration_s=150";
    std::string out;
    live_status_ = runVilog("run " + config_ + sets_ + " --out " + (root_ / "live").string(), &out);
    live_output_ = out;
    sim_status_ = runVilog("sim " + config_ + sets_ + " --out " + (root_ / "data").string(), &out);
    sim_output_ = out;
    // The same data without ground truth: drop the file and its entry in the index, and the
    // simulator's lists beside the data (truth, faults, outliers), which the estimator never reads.
    fs::copy(root_ / "data", root_ / "data_no_gt", fs::copy_options::recursive);
    fs::remove(root_ / "data_no_gt" / "groundtruth.tum");
    for (const char* extra : {"truth.yaml", "imu0_faults.csv", "gnss0_faults.csv", "gnss_outliers.csv"}) {
      extras_found_ += fs::remove(root_ / "data_no_gt" / extra) ? 1 : 0;
    }
    YAML::Node index = YAML::LoadFile((root_ / "data_no_gt" / "dataset.yaml").string());
    index.remove("ground_truth");
    std::ofstream(root_ / "data_no_gt" / "dataset.yaml") << "# vilog data set\n" << index << "\n";
    // The same suite with the simulator replaced by the folder source: one file removes the
    // suite's `source` (null), the next puts the folder in its place.
    std::ofstream(root_ / "no_source.yaml") << "include: " << config_ << "\nsource: null\n";
    for (const char* name : {"data", "data_no_gt"}) {
      const fs::path cfg = root_ / (std::string(name) + ".yaml");
      std::ofstream(cfg) << "include: no_source.yaml\nsource: {plugin: folder, path: " << name
                         << "}\n";
    }
    replay_status_ = runVilog("run " + (root_ / "data.yaml").string() + " --out " +
                              (root_ / "replay").string(), &out);
    replay_output_ = out;
    no_gt_status_ = runVilog("run " + (root_ / "data_no_gt.yaml").string() + " --out " +
                             (root_ / "no_gt").string(), &out);
    no_gt_output_ = out;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static fs::path root_;
  static std::string config_, sets_, live_output_, sim_output_, replay_output_, no_gt_output_;
  static int live_status_, sim_status_, replay_status_, no_gt_status_;
  static int extras_found_;
};

fs::path UrbanIgEndToEnd::root_;
std::string UrbanIgEndToEnd::config_, UrbanIgEndToEnd::sets_, UrbanIgEndToEnd::live_output_,
    UrbanIgEndToEnd::sim_output_, UrbanIgEndToEnd::replay_output_, UrbanIgEndToEnd::no_gt_output_;
int UrbanIgEndToEnd::live_status_ = -1, UrbanIgEndToEnd::sim_status_ = -1,
    UrbanIgEndToEnd::replay_status_ = -1, UrbanIgEndToEnd::no_gt_status_ = -1, UrbanIgEndToEnd::extras_found_ = 0;

// `vilog eval --series`: the per-pose errors of the run against the data set's ground truth;
// their RMS are the ATE and the ARE that summary.json reports (same association, same alignment).
TEST_F(UrbanIgEndToEnd, EvalSeriesRmsIsTheSummarysAteAndAre) {
  ASSERT_EQ(live_status_, 0) << live_output_;
  ASSERT_EQ(sim_status_, 0) << sim_output_;
  const fs::path series = root_ / "series.csv";
  std::string out;
  const std::string args = "eval " + (root_ / "live" / "trajectory.tum").string() + " " +
                           (root_ / "data" / "groundtruth.tum").string() + " --series " +
                           series.string();
  ASSERT_EQ(runVilog(args, &out), 0) << out;
  const std::vector<std::string> lines = vilog::e2e::readLines(series);
  ASSERT_GT(lines.size(), 100u);
  EXPECT_EQ(lines[0], "stamp_s,translation_error_m,rotation_error_deg");
  double sst = 0.0, ssr = 0.0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = vilog::e2e::splitCsv(lines[i]);
    ASSERT_EQ(f.size(), 3u) << lines[i];
    sst += std::stod(f[1]) * std::stod(f[1]);
    ssr += std::stod(f[2]) * std::stod(f[2]);
  }
  const double n = static_cast<double>(lines.size() - 1);
  const YAML::Node summary = YAML::LoadFile((root_ / "live" / "summary.json").string());
  EXPECT_EQ(static_cast<std::size_t>(n), summary["matched_poses"].as<std::size_t>());
  EXPECT_NEAR(std::sqrt(sst / n), summary["ate_m"].as<double>(), 1e-8);
  EXPECT_NEAR(std::sqrt(ssr / n), summary["are_deg"].as<double>(), 1e-7);
}

TEST_F(UrbanIgEndToEnd, RunsAndWritesEveryOutput) {
  ASSERT_EQ(live_status_, 0) << live_output_;
  for (const char* file : {"trajectory.tum", "trajectory_realtime.tum", "calibration.csv",
                           "topology.csv", "timing.csv", "config.yaml", "summary.json"}) {
    EXPECT_TRUE(fs::exists(root_ / "live" / file)) << file;
  }
  const std::string trajectory = readFile(root_ / "live" / "trajectory.tum");
  EXPECT_EQ(trajectory.find("nan"), std::string::npos);
  EXPECT_EQ(trajectory.find("e+"), std::string::npos) << "stamps in exponent notation";
}

// The accuracy goal (ATE <= 0.10 m, ARE <= 0.3 deg on 1200 s: the `long` test) already
// on the shortened 150 s run (the figures: docs/benchmarks.md).
// GNSS must be aligned and in use.
TEST_F(UrbanIgEndToEnd, GnssAidedAccuracyIsBounded) {
  ASSERT_EQ(live_status_, 0) << live_output_;
  const YAML::Node summary = YAML::LoadFile((root_ / "live" / "summary.json").string());
  ASSERT_TRUE(summary["ate_m"].IsScalar()) << readFile(root_ / "live" / "summary.json");
  const double ate = summary["ate_m"].as<double>();
  const double ate_noalign = summary["ate_m_noalign"].as<double>();
  EXPECT_LT(ate, 0.10);
  EXPECT_LT(summary["are_deg"].as<double>(), 0.3);
  // The estimate is in the ENU frame of the origin: unaligned it is nearly as good (without
  // GNSS, dead reckoning over 150 s is off by hundreds of metres).
  EXPECT_LT(ate_noalign, 0.10);
  EXPECT_TRUE(summary["topology_counts"]["IG"].IsDefined()) << "GNSS never active";
}

TEST_F(UrbanIgEndToEnd, FolderReplayGivesTheSameOutputBytes) {
  ASSERT_EQ(sim_status_, 0) << sim_output_;
  ASSERT_EQ(replay_status_, 0) << replay_output_;
  for (const char* file : {"trajectory.tum", "trajectory_realtime.tum", "calibration.csv",
                           "topology.csv"}) {
    EXPECT_EQ(readFile(root_ / "live" / file), readFile(root_ / "replay" / file)) << file;
  }
}

// Ground truth, the simulator's truth.yaml and its fault lists removed: the same outputs.
TEST_F(UrbanIgEndToEnd, GroundTruthDoesNotLeakIntoTheEstimate) {
  ASSERT_EQ(no_gt_status_, 0) << no_gt_output_;
  EXPECT_EQ(extras_found_, 4) << "the simulator wrote truth.yaml and every stream's fault list";
  for (const char* file : {"trajectory.tum", "trajectory_realtime.tum", "calibration.csv",
                           "topology.csv"}) {
    EXPECT_EQ(readFile(root_ / "replay" / file), readFile(root_ / "no_gt" / file)) << file;
  }
  const YAML::Node summary = YAML::LoadFile((root_ / "no_gt" / "summary.json").string());
  EXPECT_FALSE(summary["ate_m"].IsDefined()) << "metrics without ground truth";
}

}  // namespace
