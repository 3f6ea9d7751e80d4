// The elastic behaviour of `vilog run` end to end on the simulated urban IG scenario: the chi2
// policy culls the simulator's multipath GNSS fixes (judged against its own outlier list), the
// keep_all policy keeps them and pays in accuracy, and the IMU bridges a 60 s GNSS outage with
// no jump larger than the error when GNSS returns.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "run_util.h"

namespace {

namespace fs = std::filesystem;

using namespace vilog::e2e;  // NOLINT: test-local helpers

// Stamps of the simulator's multipath outliers of `sensor` (gnss_outliers.csv:
// `# sensor,stamp_ns,stamp_s,offset_e_m,offset_n_m,offset_u_m`).
std::set<std::int64_t> readOutlierStamps(const fs::path& p, const std::string& sensor) {
  std::set<std::int64_t> stamps;
  for (const std::string& line : readLines(p)) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = splitCsv(line);
    if (f.size() >= 2 && f[0] == sensor) stamps.insert(std::stoll(f[1]));
  }
  return stamps;
}

std::size_t countCulledLines(const std::string& log) {
  std::size_t n = 0;
  for (std::size_t at = log.find("culled factor"); at != std::string::npos;
       at = log.find("culled factor", at + 1)) {
    ++n;
  }
  return n;
}

// Stamps of the fixes the GNSS plugin dropped with a warning (`GNSS fix at S dropped: ...`):
// never factors, so never judged by the policy.
std::set<std::int64_t> droppedFixStamps(const std::string& log) {
  static const std::regex kDropped(R"(GNSS fix at ([0-9.]+) dropped)");
  std::set<std::int64_t> stamps;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), kDropped);
       it != std::sregex_iterator(); ++it) {
    stamps.insert(secondsTextToNs((*it)[1]));
  }
  return stamps;
}

// topology.csv as rows of named columns.
std::vector<std::map<std::string, std::string>> readTopology(const fs::path& p) {
  const std::vector<std::string> lines = readLines(p);
  std::vector<std::map<std::string, std::string>> rows;
  if (lines.empty()) return rows;
  const std::vector<std::string> header = splitCsv(lines[0]);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = splitCsv(lines[i]);
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header.size() && c < f.size(); ++c) row[header[c]] = f[c];
    rows.push_back(row);
  }
  return rows;
}

double summaryValue(const fs::path& run, const std::string& key) {
  const YAML::Node summary = YAML::LoadFile((run / "summary.json").string());
  return summary[key].IsScalar() ? summary[key].as<double>() : std::nan("");
}

fs::path scratchRoot(const std::string& name) {
  const fs::path root =
      fs::temp_directory_path() / ("vilog_elastic_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  return root;
}

const std::string kConfig = std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_ig.yaml";
const std::string kGnss = "gnss0";
constexpr int kWindowKeyframes = 20;  // estimator.window of configs/sim/urban.yaml

// ---------------------------------------------------------------------------------------------
// Multipath outliers: chi2 against keep_all on the same 400 s of data.
//
// The outlier rate is raised from the suite's 1 % to 5 % to get enough outliers in a short run:
// at 1 % even 600 s have only 4 judged outliers; at 5 % these 400 s have 17 (the simulator draws
// its random numbers for every fix whatever the rate, so the 1 % outliers are among the 5 %
// ones). Offsets are 2–20 m in a random direction (sim defaults), the fixes' σ 5 cm horizontal,
// 10 cm vertical. (At 5 % the outliers of the first 48 s also reach the heading alignment, which
// drops them against the median residual.)
class MultipathOutliers : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = scratchRoot("multipath");
    const std::string sets =
        " --set source.duration_s=400 --set source.gnss.outlier_rate=0.05";
    chi2_status_ =
        runVilog("-v run " + kConfig + sets + " --out " + (root_ / "chi2").string(), &chi2_log_);
    // keep_all takes no parameters: the whole policy map is replaced (the suite's chi2 keys
    // would be refused as unknown).
    keep_all_status_ = runVilog("-v run " + kConfig + sets + " --set 'policy={plugin: keep_all}'" +
                                    " --out " + (root_ / "keep_all").string(),
                                &keep_all_log_);
    sim_status_ = runVilog("sim " + kConfig + sets + " --out " + (root_ / "data").string(),
                           &sim_log_);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static fs::path root_;
  static std::string chi2_log_, keep_all_log_, sim_log_;
  static int chi2_status_, keep_all_status_, sim_status_;
};

fs::path MultipathOutliers::root_;
std::string MultipathOutliers::chi2_log_, MultipathOutliers::keep_all_log_,
    MultipathOutliers::sim_log_;
int MultipathOutliers::chi2_status_ = -1, MultipathOutliers::keep_all_status_ = -1,
    MultipathOutliers::sim_status_ = -1;

TEST_F(MultipathOutliers, ChiSquareCullsTheMultipathFixesAndKeepsTheCleanOnes) {
  ASSERT_EQ(chi2_status_, 0) << chi2_log_;
  ASSERT_EQ(sim_status_, 0) << sim_log_;
  const fs::path run = root_ / "chi2";
  const fs::path data = root_ / "data";

  // The judged span of fixes. Excluded from the counts:
  // - every fix up to the first window that holds a GNSS factor (topology.csv G_after > 0):
  //   the first fix precedes the first keyframe (dropped with a warning), and the fixes before
  //   the heading alignment (~48 s) are used by the alignment, not given to the policy;
  // - the fixes on the last `window` keyframes: the run ends before the policy has seen them
  //   through their keyframe's life in the window (a fix can be culled several windows after
  //   its factor was added);
  // - any fix the GNSS plugin dropped with a warning (never a factor).
  std::optional<std::int64_t> first_gnss_window;
  for (const auto& row : readTopology(run / "topology.csv")) {
    if (std::stoi(row.at("G_after")) > 0) {
      first_gnss_window = secondsTextToNs(row.at("newest_stamp"));
      break;
    }
  }
  ASSERT_TRUE(first_gnss_window) << "no window ever held a GNSS factor";
  const std::vector<TumPose> keyframes = readTum(run / "trajectory.tum");
  ASSERT_GT(keyframes.size(), static_cast<std::size_t>(kWindowKeyframes));
  const std::int64_t judged_until = keyframes[keyframes.size() - kWindowKeyframes].stamp_ns;

  const std::vector<std::int64_t> fixes = readFixStamps(data / (kGnss + ".csv"));
  const std::set<std::int64_t> outliers = readOutlierStamps(data / "gnss_outliers.csv", kGnss);
  const std::set<std::int64_t> culled = culledGnssStamps(chi2_log_, kGnss);
  const std::set<std::int64_t> dropped = droppedFixStamps(chi2_log_);
  ASSERT_FALSE(fixes.empty());
  const std::set<std::int64_t> fix_set(fixes.begin(), fixes.end());
  for (std::int64_t t : outliers) EXPECT_TRUE(fix_set.count(t)) << "outlier not a fix: " << t;
  for (std::int64_t t : culled) EXPECT_TRUE(fix_set.count(t)) << "culled stamp not a fix: " << t;

  int judged_outliers = 0, rejected_outliers = 0, judged_clean = 0, culled_clean = 0;
  std::vector<std::int64_t> missed;
  for (std::int64_t t : fixes) {
    if (t <= *first_gnss_window || t >= judged_until || dropped.count(t)) continue;
    const bool is_outlier = outliers.count(t) > 0;
    const bool is_culled = culled.count(t) > 0;
    if (is_outlier) {
      ++judged_outliers;
      if (is_culled) {
        ++rejected_outliers;
      } else {
        missed.push_back(t);
      }
    } else {
      ++judged_clean;
      if (is_culled) ++culled_clean;
    }
  }
  std::cout << "[ elastic  ] chi2, 400 s at 5 % outliers: judged fixes in (" << std::fixed
            << nsToSeconds(*first_gnss_window) << ", " << nsToSeconds(judged_until)
            << ") s: multipath " << rejected_outliers << " of " << judged_outliers
            << " culled; clean " << culled_clean << " of " << judged_clean
            << " culled (outlier list " << outliers.size() << ", culled lines " << culled.size()
            << ", dropped " << dropped.size() << ")\n";
  for (std::int64_t t : missed) {
    std::cout << "[ elastic  ] missed outlier at " << nsToSeconds(t) << " s\n";
  }

  // Enough outliers for 95 % to mean something (the counts: docs/benchmarks.md, elastic).
  ASSERT_GE(judged_outliers, 10);
  ASSERT_GT(judged_clean, 200);
  EXPECT_GE(rejected_outliers, 0.95 * judged_outliers);
  EXPECT_LE(culled_clean, 0.02 * judged_clean);
}

// keep_all against chi2 on the same data (the figures: docs/benchmarks.md, elastic).
TEST_F(MultipathOutliers, KeepAllKeepsEveryFixAndIsClearlyLessAccurate) {
  ASSERT_EQ(chi2_status_, 0) << chi2_log_;
  ASSERT_EQ(keep_all_status_, 0) << keep_all_log_;
  EXPECT_EQ(countCulledLines(keep_all_log_), 0U) << keep_all_log_;
  // Nor does the graph lose a GNSS factor in any window's policy step.
  for (const auto& row : readTopology(root_ / "keep_all" / "topology.csv")) {
    EXPECT_EQ(row.at("G_before"), row.at("G_after")) << "window " << row.at("window");
  }
  // The same data saw culling under chi2 (else the comparison says nothing).
  EXPECT_GT(culledGnssStamps(chi2_log_, kGnss).size(), 10U);

  const double ate_chi2 = summaryValue(root_ / "chi2", "ate_m");
  const double ate_keep_all = summaryValue(root_ / "keep_all", "ate_m");
  ASSERT_TRUE(std::isfinite(ate_chi2) && std::isfinite(ate_keep_all));
  std::cout << "[ elastic  ] ATE chi2 " << ate_chi2 << " m, keep_all " << ate_keep_all
            << " m, ratio " << ate_keep_all / ate_chi2 << "\n";
  EXPECT_LT(ate_chi2, 0.5);
  EXPECT_GT(ate_keep_all, 4.0 * ate_chi2);
}

// ---------------------------------------------------------------------------------------------
// A 60 s GNSS outage in the middle of a 400 s run (the suite's 450–480 s outage lies past the
// end), bridged by IMU dead reckoning: the online error grows through the outage, and the first
// window with GNSS again corrects it in one step (the figures: docs/benchmarks.md, elastic).
class GnssOutage : public ::testing::Test {
 protected:
  static constexpr double kOutageStart = 200.0, kOutageEnd = 260.0, kDuration = 400.0;

  static void SetUpTestSuite() {
    root_ = scratchRoot("outage");
    const std::string sets =
        " --set source.duration_s=400 --set 'source.gnss.outages=[[200, 260]]'";
    run_status_ =
        runVilog("run " + kConfig + sets + " --out " + (root_ / "run").string(), &run_log_);
    sim_status_ =
        runVilog("sim " + kConfig + sets + " --out " + (root_ / "data").string(), &sim_log_);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // Stamp of the data's start (the first ground-truth sample): the outage is relative to it.
  static std::int64_t startNs(const std::vector<TumPose>& truth) { return truth.front().stamp_ns; }
  static std::int64_t relative(std::int64_t start, double seconds) {
    return start + static_cast<std::int64_t>(std::llround(seconds * 1e9));
  }
  // GNSS returns with the first fix after the outage's start (none if there is no such fix).
  static std::optional<std::int64_t> returnStamp(std::int64_t start) {
    for (std::int64_t t : readFixStamps(root_ / "data" / (kGnss + ".csv"))) {
      if (t > relative(start, kOutageStart)) return t;
    }
    return std::nullopt;
  }

  static fs::path root_;
  static std::string run_log_, sim_log_;
  static int run_status_, sim_status_;
};

fs::path GnssOutage::root_;
std::string GnssOutage::run_log_, GnssOutage::sim_log_;
int GnssOutage::run_status_ = -1, GnssOutage::sim_status_ = -1;

TEST_F(GnssOutage, RunCompletesWithFinitePosesAndBoundedError) {
  ASSERT_EQ(run_status_, 0) << run_log_;
  ASSERT_EQ(sim_status_, 0) << sim_log_;
  const std::vector<TumPose> truth = readTum(root_ / "data" / "groundtruth.tum");
  ASSERT_FALSE(truth.empty());
  const std::int64_t start = startNs(truth);

  // The outage is in the data: no fix inside it, fixes on both sides.
  const std::vector<std::int64_t> fixes = readFixStamps(root_ / "data" / (kGnss + ".csv"));
  int before = 0, inside = 0, after = 0;
  for (std::int64_t t : fixes) {
    if (t < relative(start, kOutageStart)) {
      ++before;
    } else if (t <= relative(start, kOutageEnd)) {
      ++inside;
    } else {
      ++after;
    }
  }
  EXPECT_EQ(inside, 0);
  ASSERT_GT(before, 100);
  ASSERT_GT(after, 100);

  for (const char* file : {"trajectory.tum", "trajectory_realtime.tum"}) {
    const std::vector<TumPose> poses = readTum(root_ / "run" / file);
    // A keyframe at least every estimator.keyframe.max_interval_s (1 s in urban_ig.yaml), in
    // the outage too: no gap in the output longer than that.
    ASSERT_GE(poses.size(), static_cast<std::size_t>(kDuration) - 1) << file;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const TumPose& pose = poses[i];
      for (double v : pose.values) ASSERT_TRUE(std::isfinite(v)) << file << " at " << pose.stamp_ns;
      if (i > 0) {
        EXPECT_LE(pose.stamp_ns - poses[i - 1].stamp_ns, 1'000'000'000LL + 1'000)
            << file << ": gap before " << pose.stamp_ns;
      }
    }
    // The estimate reaches the end of the data (the run did not stop in the outage).
    EXPECT_GE(poses.back().stamp_ns, relative(start, kDuration - 1.0)) << file;
  }

  const std::optional<std::int64_t> t_return = returnStamp(start);
  ASSERT_TRUE(t_return);
  const std::vector<TumPose> online = readTum(root_ / "run" / "trajectory_realtime.tum");
  double drift = 0.0, drift_at = 0.0;  // online error at the last pose before GNSS returns
  double worst = 0.0;                  // online error over the whole outage
  for (const TumPose& pose : online) {
    if (pose.stamp_ns < relative(start, kOutageStart) || pose.stamp_ns >= *t_return) continue;
    const double e = positionError(truth, pose);
    ASSERT_TRUE(std::isfinite(e)) << pose.stamp_ns;
    worst = std::max(worst, e);
    drift = e;
    drift_at = nsToSeconds(pose.stamp_ns - start);
  }
  const double ate = summaryValue(root_ / "run", "ate_m");
  std::cout << "[ elastic  ] 60 s outage: ATE " << ate << " m over 400 s; online error at "
            << drift_at << " s (end of the IMU-only stretch) " << drift << " m, worst " << worst
            << " m\n";
  EXPECT_LT(ate, 1.0);
  EXPECT_LT(worst, 10.0);  // IMU-only drift over 60 s of driving
}

TEST_F(GnssOutage, NoJumpLargerThanTheErrorWhenGnssReturns) {
  ASSERT_EQ(run_status_, 0) << run_log_;
  ASSERT_EQ(sim_status_, 0) << sim_log_;
  const std::vector<TumPose> truth = readTum(root_ / "data" / "groundtruth.tum");
  const std::vector<TumPose> online = readTum(root_ / "run" / "trajectory_realtime.tum");
  ASSERT_FALSE(truth.empty());
  ASSERT_GT(online.size(), 2U);
  const std::int64_t start = startNs(truth);

  const std::optional<std::int64_t> t_return = returnStamp(start);
  ASSERT_TRUE(t_return);
  ASSERT_GE(*t_return, relative(start, kOutageEnd));

  // The online error at the last window before the return fix.
  std::optional<double> error_before;
  for (const TumPose& pose : online) {
    if (pose.stamp_ns < *t_return) error_before = positionError(truth, pose);
  }
  ASSERT_TRUE(error_before && std::isfinite(*error_before));

  // The accuracy the estimate has with GNSS: the worst online error over the 60 s before the
  // outage. After the return the estimate sits anywhere within that of the truth, so a full
  // correction is a step of up to error_before + aided: without this allowance a perfect
  // one-window correction would fail by the noise of the new estimate (a step a few cm above
  // error_before). A step beyond it is an overshoot.
  double aided = 0.0;
  for (const TumPose& pose : online) {
    if (pose.stamp_ns >= relative(start, kOutageStart - 60.0) &&
        pose.stamp_ns < relative(start, kOutageStart)) {
      aided = std::max(aided, positionError(truth, pose));
    }
  }
  ASSERT_GT(aided, 0.0);

  // Largest change of consecutive online positions from the return to 15 s later, less the
  // motion of the truth over the same interval.
  double largest_step = 0.0, largest_at = 0.0;
  double error_after = 0.0;  // worst online error 5–15 s after the return
  for (std::size_t i = 1; i < online.size(); ++i) {
    const TumPose& a = online[i - 1];
    const TumPose& b = online[i];
    if (b.stamp_ns < *t_return || b.stamp_ns > *t_return + 15'000'000'000LL) continue;
    const std::optional<Eigen::Vector3d> g_a = truthAt(truth, a.stamp_ns);
    const std::optional<Eigen::Vector3d> g_b = truthAt(truth, b.stamp_ns);
    ASSERT_TRUE(g_a && g_b);
    const double step = ((b.p_w_b - a.p_w_b) - (*g_b - *g_a)).norm();
    if (step > largest_step) {
      largest_step = step;
      largest_at = nsToSeconds(b.stamp_ns - start);
    }
    if (b.stamp_ns >= *t_return + 5'000'000'000LL) {
      error_after = std::max(error_after, (b.p_w_b - *g_b).norm());
    }
  }
  std::cout << "[ elastic  ] GNSS returns at " << nsToSeconds(*t_return - start)
            << " s: online error before " << *error_before << " m, largest step " << largest_step
            << " m at " << largest_at << " s, GNSS-aided error " << aided
            << " m, worst error 5-15 s after " << error_after << " m\n";
  EXPECT_LE(largest_step, *error_before + aided);
  // And the correction lands: back to the GNSS-aided accuracy within 5 s.
  EXPECT_LE(error_after, aided);
}

}  // namespace
