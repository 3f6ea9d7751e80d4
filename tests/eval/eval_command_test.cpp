// `vilog eval` end to end: runEval's table and JSON, option errors, the accuracy summary used by
// `vilog run`, and the program's subcommand itself.
#include "eval/eval_command.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>

#include "eval/accuracy.h"
#include "vilog/errors.h"

namespace vilog::eval {
namespace {

const std::string kDataDir = std::string(VILOG_SHARED_DATA_DIR) + "/evo_testdata";

// evo's numbers for `evo_ape euroc V102_groundtruth.csv V102.txt` (evo_reference_results.json).
constexpr double kV102AteSe3 = 0.09172711520685754;
constexpr double kV102AteNone = 2.5541740462181335;
constexpr double kV102AreSe3 = 2.7167713602780568;

EvalOptions v102() {
  EvalOptions o;
  o.estimate = kDataDir + "/V102.txt";
  o.groundtruth = kDataDir + "/V102_groundtruth.csv";
  o.format = "euroc";
  return o;
}

TEST(RunEval, PrintsTheTableAsEvo) {
  std::ostringstream out;
  EXPECT_EQ(runEval(v102(), out), 0);
  const std::string text = out.str();
  EXPECT_EQ(text.rfind("APE w.r.t. translation part (m)\n(with SE(3) Umeyama alignment)\n", 0),
            0u)
      << text;
  EXPECT_NE(text.find("matched poses   798 (nearest stamp within 0.01 s)"), std::string::npos);
  EXPECT_NE(text.find("      rmse\t0.091727\n"), std::string::npos) << text;
  for (const char* row : {"mean", "median", "std", "min", "max", "sse"}) {
    EXPECT_NE(text.find(std::string(row) + "\t"), std::string::npos) << row;
  }
}

TEST(RunEval, PrintsJsonThatRoundTrips) {
  EvalOptions o = v102();
  o.json = true;
  o.rpe = true;
  o.delta = 1;
  o.unit = "m";
  std::ostringstream out;
  EXPECT_EQ(runEval(o, out), 0);
  const YAML::Node j = YAML::Load(out.str());
  const EvalResult r = evaluate(o);
  EXPECT_EQ(j["metric"].as<std::string>(), "rpe");
  EXPECT_EQ(j["title"].as<std::string>(), r.title);
  EXPECT_EQ(j["matched_poses"].as<std::size_t>(), 798u);
  EXPECT_EQ(j["n_values"].as<std::size_t>(), 71u);
  EXPECT_EQ(j["delta_unit"].as<std::string>(), "m");
  EXPECT_EQ(j["alignment"]["method"].as<std::string>(), "se3");
  EXPECT_EQ(j["alignment"]["rotation"].size(), 3u);
  EXPECT_EQ(j["stats"]["rmse"].as<double>(), r.stats.rmse);  // %.17g round-trips
  EXPECT_EQ(j["stats"]["sse"].as<double>(), r.stats.sse);
}

TEST(RunEval, KittiTableSaysByIndex) {
  EvalOptions o;
  o.estimate = kDataDir + "/KITTI_00_ORB.txt";
  o.groundtruth = kDataDir + "/KITTI_00_gt.txt";
  o.format = "kitti";
  o.align = "sim3";
  std::ostringstream out;
  runEval(o, out);
  EXPECT_NE(out.str().find("matched poses   4541 (by index)"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("(with Sim(3) Umeyama alignment)"), std::string::npos);
}

TEST(RunEval, BadOptionsAreConfigErrors) {
  const auto expectConfigError = [](EvalOptions o, const std::string& key) {
    try {
      evaluate(o);
      ADD_FAILURE() << "no error for " << key;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.keyPath(), key) << e.what();
    }
  };
  EvalOptions o = v102();
  o.format = "bag";
  expectConfigError(o, "--format");
  o = v102();
  o.align = "sim(3)";
  expectConfigError(o, "--align");
  o = v102();
  o.relation = "rotation";
  expectConfigError(o, "--relation");
  o = v102();
  o.rpe = true;
  o.unit = "s";
  expectConfigError(o, "--unit");
  o = v102();
  o.rpe = true;
  o.delta = 2.5;  // frames
  expectConfigError(o, "--delta");
  o.unit = "m";
  o.delta = -1;
  expectConfigError(o, "--delta");
}

// --series: per matched pose, after the same alignment. Its translation errors' RMS is the ATE
// the table prints, its rotation errors' RMS the ARE (evo's figures for V102).
std::vector<std::vector<std::string>> readCsv(const std::string& path, std::string* header) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, *header);
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    rows.push_back(fields);
  }
  return rows;
}

TEST(RunEval, SeriesRmsIsTheAteAndTheAre) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "vilog_eval_series.csv").string();
  EvalOptions o = v102();
  o.series = path;
  std::ostringstream out;
  ASSERT_EQ(runEval(o, out), 0);
  std::string header;
  const auto rows = readCsv(path, &header);
  EXPECT_EQ(header, "stamp_s,translation_error_m,rotation_error_deg");
  ASSERT_EQ(rows.size(), 798u);
  double sst = 0.0, ssr = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 3u);
    EXPECT_EQ(rows[i][0].size() - rows[i][0].find('.'), 10u) << "nine decimals: " << rows[i][0];
    // Non-decreasing: V102.txt repeats 4 stamps.
    if (i > 0) {
      EXPECT_LE(std::stod(rows[i - 1][0]), std::stod(rows[i][0]));
    }
    sst += std::pow(std::stod(rows[i][1]), 2);
    ssr += std::pow(std::stod(rows[i][2]), 2);
  }
  const double ate = std::sqrt(sst / rows.size()), are = std::sqrt(ssr / rows.size());
  EXPECT_NEAR(ate, kV102AteSe3, 1e-8);
  EXPECT_NEAR(are, kV102AreSe3, 1e-8);
  char printed[64];
  std::snprintf(printed, sizeof(printed), "      rmse\t%.6f\n", ate);
  EXPECT_NE(out.str().find(printed), std::string::npos) << out.str();
  std::filesystem::remove(path);

  o.rpe = true;
  try {
    evaluate(o);
    ADD_FAILURE() << "--series with --rpe";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "--series");
  }
}

TEST(RunEval, BadInputIsAnInputErrorNamingTheFile) {
  EvalOptions o = v102();
  o.groundtruth = kDataDir + "/no_such_file.csv";
  try {
    evaluate(o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_file.csv"), std::string::npos);
  }
  // The EuRoC CSV read as TUM: the first data line is malformed.
  o = v102();
  o.format = "tum";
  try {
    evaluate(o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("V102_groundtruth.csv:2: expected 8 numbers"),
              std::string::npos)
        << e.what();
  }
  // KITTI files of different lengths cannot be matched by index.
  o.estimate = kDataDir + "/KITTI_00_ORB.txt";
  o.groundtruth = kDataDir + "/KITTI_00_gt_times.txt";
  o.format = "kitti";
  EXPECT_THROW(evaluate(o), InputError);
}

TEST(ComputeAccuracy, MatchesEvoOnV102) {
  const AccuracyMetrics m =
      computeAccuracy(readTumTrajectory(kDataDir + "/V102.txt"),
                      readEurocGroundTruth(kDataDir + "/V102_groundtruth.csv"));
  EXPECT_EQ(m.matched, 798u);
  EXPECT_NEAR(m.ate_m, kV102AteSe3, 1e-6 * kV102AteSe3);
  EXPECT_NEAR(m.ate_m_noalign, kV102AteNone, 1e-6 * kV102AteNone);
  EXPECT_NEAR(m.are_deg, kV102AreSe3, 1e-6 * kV102AreSe3);
  // A flight around a room: the alignment's rotation is known far better than the errors.
  EXPECT_LT(m.alignment_axis_sigma_deg, 0.25 * m.are_deg);
  EXPECT_FALSE(alignmentRotationIsWeak(m.alignment_axis_sigma_deg, m.are_deg));
}

TEST(ComputeAccuracy, ZeroForTheTruthItself) {
  const Trajectory gt = readTumTrajectory(kDataDir + "/freiburg1_xyz-groundtruth.txt");
  const AccuracyMetrics m = computeAccuracy(gt, gt);
  EXPECT_EQ(m.matched, gt.size());
  EXPECT_LT(m.ate_m, 1e-9);
  EXPECT_LT(m.are_deg, 1e-6);
  EXPECT_EQ(m.ate_m_noalign, 0.0);
}

/// Runs the `vilog` program; returns its exit status and stdout.
std::pair<int, std::string> runVilog(const std::string& args) {
  const std::string command = std::string(VILOG_EXECUTABLE) + " " + args + " 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string out;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe.get())) > 0) out.append(buffer.data(), n);
  const int status = pclose(pipe.release());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(VilogEvalProgram, RunsTheSubcommand) {
  // Estimate first, then ground truth (evo's order is the other way round).
  const auto [status, out] = runVilog("eval " + kDataDir + "/V102.txt " + kDataDir +
                                      "/V102_groundtruth.csv --format euroc --align none --json");
  ASSERT_EQ(status, 0) << out;
  const YAML::Node j = YAML::Load(out);
  EXPECT_NEAR(j["stats"]["rmse"].as<double>(), kV102AteNone, 1e-6 * kV102AteNone);

  const auto rpe = runVilog("eval " + kDataDir + "/KITTI_00_ORB.txt " + kDataDir +
                            "/KITTI_00_gt.txt --format kitti --rpe --delta 10 --unit m --json");
  ASSERT_EQ(rpe.first, 0) << rpe.second;
  EXPECT_EQ(YAML::Load(rpe.second)["n_values"].as<int>(), 353);
}

TEST(VilogEvalProgram, ExitsTwoOnBadInputOrOptions) {
  EXPECT_EQ(runVilog("eval " + kDataDir + "/V102.txt /nonexistent.csv --format euroc").first, 2);
  EXPECT_NE(runVilog("eval a b --align foo").first, 0);
  EXPECT_NE(runVilog("eval a b --delta 3").first, 0);  // --delta needs --rpe
}

}  // namespace
}  // namespace vilog::eval
