// The active topology of `vilog run` does not flicker (DESIGN.md, graph manager): with keyframes
// at 10 Hz and GNSS at 1 Hz, a sensor is active while it has a surviving factor on a keyframe no
// older than its expected gap (1.5 × its measured period, 1.5 s here) before the newest
// keyframe. So IG in every window after the first GNSS factor, and I in exactly the windows of
// an outage whose newest keyframe is more than 1.5 s after the last surviving fix.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "run_util.h"

namespace {

namespace fs = std::filesystem;
using namespace vilog::e2e;  // NOLINT: test-local helpers

constexpr std::int64_t kGapNs = 1'500'000'000;  // 1.5 × the 1 s fix period

TEST(ActiveTopology, GnssUnderFastKeyframesIsActiveUntilItsGapRunsOut) {
  const fs::path root = fs::path(VILOG_BINARY_DIR) / "e2e_topology";
  fs::remove_all(root);
  const std::string config = std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_ig.yaml";
  // Keyframes every 0.1 s, clean fixes (outlier_rate 0), an outage of 30 s; fix keyframes at
  // the fixes' own stamps (tolerance 0), so that "the last surviving fix" has an exact stamp.
  // keep_all: this tests the topology rule, not the culling (with chi2 and windows this short,
  // 20 keyframes = 2 s, the fixes after this outage are culled: docs/benchmarks.md, elastic).
  const std::string sets =
      " --set source.duration_s=140 --set source.gnss.outlier_rate=0"
      " --set 'source.gnss.outages=[[90, 120]]' --set estimator.keyframe.max_interval_s=0.1"
      " --set sensors.gnss0.keyframe_tolerance_s=0 --set 'policy={plugin: keep_all}'";
  std::string run_log;
  std::string sim_log;
  ASSERT_EQ(runVilog("-v run " + config + sets + " --out " + (root / "run").string(), &run_log), 0)
      << run_log;
  ASSERT_EQ(runVilog("sim " + config + sets + " --out " + (root / "data").string(), &sim_log), 0)
      << sim_log;

  // The fixes that became surviving factors: every fix of the data set but those culled (none
  // with keep_all; the log would name each culled one).
  const std::set<std::int64_t> culled = culledGnssStamps(run_log, "gnss0");
  std::vector<std::int64_t> surviving;
  for (std::int64_t t : readFixStamps(root / "data" / "gnss0.csv")) {
    if (!culled.count(t)) surviving.push_back(t);
  }
  ASSERT_GT(surviving.size(), 80u);

  const std::vector<std::string> rows = readLines(root / "run" / "topology.csv");
  ASSERT_GT(rows.size(), 1000u) << "keyframes at 10 Hz";
  const std::vector<std::string> header = splitCsv(rows[0]);
  ASSERT_EQ(header.at(1), "newest_stamp");
  ASSERT_EQ(header.at(2), "topology");
  bool after_first_fix = false;
  int ig = 0;
  int i_in_outage = 0;
  int mismatches = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string> row = splitCsv(rows[r]);
    const std::int64_t newest = secondsTextToNs(row.at(1));
    const std::string& topology = row.at(2);
    if (!after_first_fix) {
      after_first_fix = topology == "IG";
      if (!after_first_fix) {
        EXPECT_EQ(topology, "I") << "window " << row[0];
        continue;
      }
    }
    // The last surviving fix at or before the newest keyframe.
    const auto it = std::upper_bound(surviving.begin(), surviving.end(), newest);
    ASSERT_NE(it, surviving.begin());
    const std::int64_t last_fix = *(it - 1);
    const std::string expected = newest - last_fix > kGapNs ? "I" : "IG";
    if (topology != expected) {
      ++mismatches;
      ADD_FAILURE() << "window " << row[0] << " (newest keyframe " << row[1] << " s, last fix "
                    << nsToSeconds(last_fix) << " s): " << topology << ", expected " << expected;
    }
    if (topology == "IG") ++ig;
    if (topology == "I") ++i_in_outage;
    if (mismatches > 10) break;
  }
  EXPECT_TRUE(after_first_fix);
  // GNSS from the alignment to the outage and after it: IG; the outage less the gap: I.
  EXPECT_GT(ig, 500);
  // 30 s of outage at 10 Hz, less the 1.5 s gap after the last fix before it and the time to
  // the first fix after it: about 285 windows.
  EXPECT_GT(i_in_outage, 250);
  EXPECT_LT(i_in_outage, 300);
}

}  // namespace

namespace {

// `policy: {plugin: chain, stages: [...]}` through `vilog run`: schedule then chi2, the
// loss-and-recovery experiment's chain. GNSS is scheduled off over [100, 130) s of the run: the
// topology reads I there (past the 1.5 s gap), IG before and after; a bad stage is a located
// configuration error.
TEST(ChainPolicyRun, ScheduleThenChi2TakesGnssOutAndBack) {
  const fs::path root = fs::path(VILOG_BINARY_DIR) / "e2e_chain";
  fs::remove_all(root);
  const std::string config = std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_ig.yaml";
  const std::string chain =
      " --set 'policy={plugin: chain, stages: [{plugin: schedule, time_reference: start, "
      "intervals: [{modality: G, from_s: 100, to_s: 130}]}, {plugin: chi2, confidence: 0.99}]}'";
  std::string log;
  ASSERT_EQ(runVilog("run " + config + " --set source.duration_s=180" + chain + " --out " +
                         (root / "run").string(),
                     &log),
            0)
      << log;
  const std::vector<std::string> rows = readLines(root / "run" / "topology.csv");
  ASSERT_GT(rows.size(), 150u);
  const std::int64_t start = secondsTextToNs(splitCsv(rows[1]).at(1));
  int ig_before = 0, i_inside = 0, ig_inside = 0, ig_after = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string> row = splitCsv(rows[r]);
    const double t = nsToSeconds(secondsTextToNs(row.at(1)) - start);
    const std::string& topology = row.at(2);
    if (t > 60.0 && t < 99.0 && topology == "IG") ++ig_before;
    if (t > 102.0 && t < 129.0) (topology == "I" ? i_inside : ig_inside)++;
    if (t > 135.0 && topology == "IG") ++ig_after;
  }
  EXPECT_GT(ig_before, 30);
  EXPECT_GT(i_inside, 20);
  EXPECT_EQ(ig_inside, 0);
  EXPECT_GT(ig_after, 30);
  // The effective config keeps the chain and its stages' validated parameters.
  const std::string effective = [&] {
    std::string text;
    for (const std::string& line : readLines(root / "run" / "config.yaml")) text += line + "\n";
    return text;
  }();
  EXPECT_NE(effective.find("chain"), std::string::npos);
  EXPECT_NE(effective.find("frame_reject_ratio"), std::string::npos) << "chi2's defaults filled";

  // A stage with an unknown plugin: exit 2 naming the stage's key.
  std::string bad_log;
  EXPECT_EQ(runVilog("run " + config +
                         " --set 'policy={plugin: chain, stages: [{plugin: chi2}, {plugin: no_such_policy}]}'"
                         " --out " + (root / "bad").string(),
                     &bad_log),
            2);
  EXPECT_NE(bad_log.find("policy.stages[1].plugin"), std::string::npos) << bad_log;
}

}  // namespace
