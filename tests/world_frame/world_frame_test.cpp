// World-frame changes end to end (issue #8, DESIGN.md "World frame changes"), through `vilog run`
// on the simulated urban IG suite:
//   - the world is aligned once: with two GNSS receivers, gnss0 aligns the heading and gnss1
//     joins the ENU world (one transform in the run), also when gnss1's lever arm is told 0.6 m
//     wrong (its fixes are then culled, the estimate keeps to gnss0's);
//   - plugin priors that touch no nav block do not hold the alignment back, and a plugin is told
//     of the change: the test plugin `test_world_probe` (plugins/world_probe.cpp) keeps
//     per-keyframe offsets linked by random-walk priors and a world-frame point.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "run_util.h"

namespace {

namespace fs = std::filesystem;
using vilog::e2e::readLines;
using vilog::e2e::runVilog;
using vilog::e2e::splitCsv;

const std::string kUrbanIg = std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_ig.yaml";
const std::string kTwoReceivers = std::string(VILOG_WORLD_FRAME_SOURCE_DIR) + "/two_receivers.yaml";

fs::path scratch(const std::string& name) {
  const fs::path root =
      fs::temp_directory_path() / ("vilog_world_frame_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  return root;
}

int countOf(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::vector<double> numbers(const YAML::Node& node) {
  std::vector<double> out;
  for (const auto& v : node) out.push_back(v.as<double>());
  return out;
}

// The first window (calibration.csv's `window`) whose column `key` reads 1, if any.
std::optional<int> firstWindowWithOne(const fs::path& csv, const std::string& key) {
  const std::vector<std::string> lines = readLines(csv);
  if (lines.empty()) return std::nullopt;
  const std::vector<std::string> header = splitCsv(lines[0]);
  const auto column = std::find(header.begin(), header.end(), key);
  if (column == header.end()) return std::nullopt;
  const std::size_t c = static_cast<std::size_t>(column - header.begin());
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> fields = splitCsv(lines[i]);
    if (c < fields.size() && std::stod(fields[c]) == 1.0) return std::stoi(fields[0]);
  }
  return std::nullopt;
}

// Windows in calibration.csv.
int windowCount(const fs::path& csv) { return static_cast<int>(readLines(csv).size()) - 1; }

// How many of `sensor`'s frames the policy declared degraded (topology.csv: "G:gnss1@42;...").
int degradedFrames(const fs::path& topology_csv, const std::string& sensor) {
  int n = 0;
  for (const std::string& line : readLines(topology_csv)) n += countOf(line, ":" + sensor + "@");
  return n;
}

// --- two receivers: one world transform ---

struct TwoReceiverRun {
  int status = -1;
  std::string log;
  fs::path out;
  YAML::Node summary;
};

TwoReceiverRun runTwoReceivers(const std::string& name, const std::string& extra_sets) {
  TwoReceiverRun run;
  run.out = scratch(name);
  run.status = runVilog("run " + kTwoReceivers + " --out " + run.out.string() +
                            " --set source.duration_s=300" + extra_sets,
                        &run.log);
  if (run.status == 0) run.summary = YAML::LoadFile((run.out / "summary.json").string());
  return run;
}

// What every two-receiver run must show: gnss0's heading alignment is the one world transform
// (one "heading aligned" line, no refused transform; only gnss0 reports a yaw) and gnss1 joined
// the world in the same window (calibration.csv: both heading_aligned columns turn 1 together).
void expectOneTransformAndAJoin(const TwoReceiverRun& run) {
  EXPECT_EQ(countOf(run.log, "GNSS heading aligned"), 1) << run.log;
  EXPECT_EQ(countOf(run.log, "[gnss0] GNSS heading aligned"), 1);
  EXPECT_EQ(countOf(run.log, "refused"), 0);
  EXPECT_EQ(countOf(run.log, "[gnss1] joins the ENU world frame"), 1);
  const YAML::Node calibration = run.summary["calibration"];
  EXPECT_EQ(calibration["gnss0.heading_aligned"][0].as<double>(), 1.0);
  EXPECT_EQ(calibration["gnss0.joined_world"][0].as<double>(), 0.0);
  EXPECT_TRUE(calibration["gnss0.heading_yaw_deg"].IsDefined());
  EXPECT_EQ(calibration["gnss1.heading_aligned"][0].as<double>(), 1.0);
  EXPECT_EQ(calibration["gnss1.joined_world"][0].as<double>(), 1.0);
  EXPECT_FALSE(calibration["gnss1.heading_yaw_deg"].IsDefined()) << "gnss1 aligned the world too";
  EXPECT_EQ(numbers(calibration["gnss1.origin"]), numbers(calibration["gnss0.origin"]));
  const fs::path csv = run.out / "calibration.csv";
  const std::optional<int> aligned = firstWindowWithOne(csv, "gnss0.heading_aligned");
  ASSERT_TRUE(aligned.has_value());
  EXPECT_EQ(firstWindowWithOne(csv, "gnss1.heading_aligned"), aligned);
  EXPECT_EQ(firstWindowWithOne(csv, "gnss1.joined_world"), aligned);
}

// gnss1 0.5 m beside gnss0, told correctly: one transform, gnss1's fixes in use, the IG goal
// (ATE <= 0.10 m, ARE <= 0.3 deg) held. Measured (300 s, seed 1): ATE 0.019 m, ARE 0.14 deg
// (gnss0 alone: 0.021 m, 0.19 deg); 4 of gnss1's fixes culled.
TEST(TwoGnssReceivers, OneWorldTransformTheSecondJoinsAndTheAccuracyHolds) {
  const TwoReceiverRun run = runTwoReceivers("good", "");
  ASSERT_EQ(run.status, 0) << run.log;
  expectOneTransformAndAJoin(run);
  EXPECT_LE(run.summary["ate_m"].as<double>(), 0.10);
  EXPECT_LE(run.summary["are_deg"].as<double>(), 0.3);
  // gnss1 is in use: few of its fixes after the join are culled.
  const int joined = windowCount(run.out / "calibration.csv") -
                     *firstWindowWithOne(run.out / "calibration.csv", "gnss1.joined_world");
  EXPECT_LE(degradedFrames(run.out / "topology.csv", "gnss1"), joined / 10);
  fs::remove_all(run.out);
}

// The issue's failure case: gnss1's lever arm told 0.6 m wrong ([0, 1.03, -0.365] for a true
// [0, 0.43, -0.365]). A second transform used to move the world by 6 m (ATE 0.18 m); joined, its
// fixes are inconsistent with the world gnss0 holds and are culled one by one. Measured (300 s,
// seed 1): ATE 0.023 m, ARE 0.24 deg; 251 of gnss1's 252 fixes after the join culled, 12 of
// gnss0's. Bound: the IG goal. (Not on the full 1200 s: ATE 0.27 m. After the 30 s outage at
// 450 s both receivers come back at once against a drifted estimate, split the difference and
// are both culled for 26 s. With gnss1's lever arm estimated, estimate_lever_arm: true, it is
// 0.023 m and the lever arm comes out within 1 cm of the truth.)
TEST(TwoGnssReceivers, ALeverArmToldWrongStillOneTransformAndItsFixesAreCulled) {
  const TwoReceiverRun run =
      runTwoReceivers("wrong_lever_arm", " --set \"sensors.gnss1.lever_arm=[0.0, 1.03, -0.365]\"");
  ASSERT_EQ(run.status, 0) << run.log;
  expectOneTransformAndAJoin(run);
  EXPECT_LE(run.summary["ate_m"].as<double>(), 0.10);
  EXPECT_LE(run.summary["are_deg"].as<double>(), 0.3);
  const int joined = windowCount(run.out / "calibration.csv") -
                     *firstWindowWithOne(run.out / "calibration.csv", "gnss1.joined_world");
  EXPECT_GE(degradedFrames(run.out / "topology.csv", "gnss1"), joined * 8 / 10);
  EXPECT_LE(degradedFrames(run.out / "topology.csv", "gnss0"), joined / 10);
  fs::remove_all(run.out);
}

// --- a plugin's world-frame and per-keyframe state across the alignment ---

// The heading alignment happens in the same window with and without `test_world_probe`, whose
// random-walk priors on keyframes are in the window then (the kernel used to refuse a world
// transform while any plugin prior on a keyframe was in the window: the alignment never came);
// the probe is told of it and its point is re-expressed, p = T_enu_old · p_before.
TEST(WorldProbe, AlignmentInTheSameWindowAndThePointIsReExpressed) {
  const fs::path root = scratch("probe");
  // A data set with a stream for the probe (a source serves sensors with data only: the probe
  // rides on a GNSS stream it ignores), replayed with and without the probe.
  std::ofstream(root / "sim.yaml") << "include: " << kUrbanIg
                                   << "\nsensors:\n  probe0: {plugin: gnss, topic: /probe}\n";
  std::ofstream(root / "no_source.yaml") << "include: " << kUrbanIg << "\nsource: null\n";
  std::ofstream(root / "without.yaml")
      << "include: no_source.yaml\nsource: {plugin: folder, path: data}\n";
  std::ofstream(root / "with.yaml") << "include: without.yaml\nplugin_paths: ["
                                    << VILOG_WORLD_FRAME_PLUGIN_DIR
                                    << "]\nsensors:\n  probe0: {plugin: test_world_probe, "
                                       "point: [10.0, -5.0, 2.0]}\n";
  std::string log;
  ASSERT_EQ(runVilog("sim " + (root / "sim.yaml").string() + " --set source.duration_s=120 --out " +
                         (root / "data").string(),
                     &log),
            0)
      << log;
  std::string without_log, with_log;
  ASSERT_EQ(runVilog("run " + (root / "without.yaml").string() + " --out " +
                         (root / "without").string(),
                     &without_log),
            0)
      << without_log;
  ASSERT_EQ(
      runVilog("run " + (root / "with.yaml").string() + " --out " + (root / "with").string(),
               &with_log),
      0)
      << with_log;

  const std::optional<int> aligned_without =
      firstWindowWithOne(root / "without" / "calibration.csv", "gnss0.heading_aligned");
  const std::optional<int> aligned_with =
      firstWindowWithOne(root / "with" / "calibration.csv", "gnss0.heading_aligned");
  ASSERT_TRUE(aligned_without.has_value()) << without_log;
  ASSERT_TRUE(aligned_with.has_value()) << "no heading alignment with the probe's priors\n"
                                        << with_log;
  EXPECT_EQ(*aligned_with, *aligned_without);
  EXPECT_EQ(countOf(with_log, "GNSS heading aligned"), 1);

  const YAML::Node summary = YAML::LoadFile((root / "with" / "summary.json").string());
  const YAML::Node calibration = summary["calibration"];
  ASSERT_TRUE(calibration["probe0.world_transforms"].IsDefined()) << with_log;
  EXPECT_EQ(calibration["probe0.world_transforms"][0].as<double>(), 1.0);
  // Its random-walk priors on keyframes were in the window when the world changed.
  EXPECT_GE(calibration["probe0.offset_priors_at_transform"][0].as<double>(), 5.0);
  // The transform it was told is gnss0's alignment: the yaw gnss0 reports, the translation it
  // logs (3 decimals).
  const std::vector<double> T = numbers(calibration["probe0.world_T_new_old"]);
  ASSERT_EQ(T.size(), 7u);
  const Eigen::Quaterniond q(T[6], T[3], T[4], T[5]);
  const Eigen::Vector3d t(T[0], T[1], T[2]);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)) * 180.0 / M_PI,
              calibration["gnss0.heading_yaw_deg"][0].as<double>(), 1e-9);
  std::smatch m;
  const std::regex translation(
      R"(heading aligned: .* translation \[([-0-9.]+), ([-0-9.]+), ([-0-9.]+)\])");
  ASSERT_TRUE(std::regex_search(with_log, m, translation)) << with_log;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(t[i], std::stod(m[i + 1].str()), 1e-3 + 1e-9);
  // Before the change the point sat at its prior (its only factor), and after it the point is
  // that value re-expressed, where the re-expressed prior holds it.
  const std::vector<double> before = numbers(calibration["probe0.world_point_before"]);
  const std::vector<double> after = numbers(calibration["probe0.world_point"]);
  ASSERT_EQ(before.size(), 3u);
  ASSERT_EQ(after.size(), 3u);
  const Eigen::Vector3d p_before(before[0], before[1], before[2]);
  const Eigen::Vector3d p_after(after[0], after[1], after[2]);
  EXPECT_LT((p_before - Eigen::Vector3d(10.0, -5.0, 2.0)).norm(), 1e-6);
  EXPECT_LT((p_after - (R * p_before + t)).norm(), 1e-6) << p_after.transpose();
  // Decoupled from the navigation states, the probe leaves the estimate as it was.
  const YAML::Node summary_without = YAML::LoadFile((root / "without" / "summary.json").string());
  EXPECT_NEAR(summary["ate_m"].as<double>(), summary_without["ate_m"].as<double>(), 1e-3);
  fs::remove_all(root);
}

}  // namespace
