// vilog eval against evo's own numbers: every case of
// shared/data/evo_testdata/evo_reference_results.json (evo v1.36.5, see the README.md there)
// that is computed from files, re-computed through vilog::eval::evaluate() with the same settings.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <ostream>
#include <string>
#include <vector>

#include "eval/eval_command.h"

namespace vilog::eval {
namespace {

const std::string kDataDir = std::string(VILOG_SHARED_DATA_DIR) + "/evo_testdata";

struct EvoCase {
  std::string label;  // a gtest-safe name
  YAML::Node node;
};

// What gtest (and so ctest's test names) show for a case.
void PrintTo(const EvoCase& c, std::ostream* os) { *os << c.label; }

bool isBagCase(const YAML::Node& c) {
  return c["ref"].as<std::string>().find(".bag:") != std::string::npos;
}

// The JSON is read with yaml-cpp (JSON is YAML 1.2 flow syntax).
// Excluded: the cases whose poses come from a ROS bag (`evo_ROS_example.bag:/topic`, named
// "rosbag_*"). vilog eval reads trajectory files (TUM, KITTI, EuRoC CSV) only; decoding
// geometry_msgs/PoseStamped from a bag belongs to the rosbag source plugin, not to the kernel's
// evaluation, so these cases are not run here (evoCaseCounts below checks that exactly those
// are left out).
std::vector<EvoCase> loadCases(bool bag_cases) {
  std::vector<EvoCase> cases;
  const YAML::Node root = YAML::LoadFile(kDataDir + "/evo_reference_results.json");
  int index = 0;
  for (const YAML::Node& c : root["cases"]) {
    ++index;
    if (isBagCase(c) != bag_cases) continue;
    const YAML::Node o = c["options"];
    std::string label = c["name"].as<std::string>() + "_" + c["metric"].as<std::string>() + "_" +
                        o["pose_relation"].as<std::string>();
    if (o["delta"]) {
      label += "_d" + o["delta"].as<std::string>() + o["delta_unit"].as<std::string>();
    }
    if (o["all_pairs"] && o["all_pairs"].as<bool>()) label += "_allpairs";
    if (o["align"] && o["align"].as<bool>()) {
      label += (o["correct_scale"] && o["correct_scale"].as<bool>()) ? "_sim3" : "_se3";
    }
    for (char& ch : label) {
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    }
    cases.push_back({"case" + std::to_string(index) + "_" + label, c});
  }
  return cases;
}

EvalOptions optionsFor(const YAML::Node& c) {
  const YAML::Node o = c["options"];
  EvalOptions options;
  options.estimate = kDataDir + "/" + c["est"].as<std::string>();
  options.groundtruth = kDataDir + "/" + c["ref"].as<std::string>();
  options.format = c["format"].as<std::string>();
  const bool align = o["align"] && o["align"].as<bool>();
  const bool scale = o["correct_scale"] && o["correct_scale"].as<bool>();
  options.align = align ? (scale ? "sim3" : "se3") : "none";
  const std::string relation = o["pose_relation"].as<std::string>();
  options.relation = relation == "translation part"            ? "trans"
                     : relation == "rotation angle in degrees" ? "angle_deg"
                     : relation == "full transformation"       ? "full"
                                                               : "unknown: " + relation;
  options.rpe = c["metric"].as<std::string>() == "rpe";
  if (options.rpe) {
    options.delta = o["delta"].as<double>();
    options.unit = o["delta_unit"].as<std::string>();
    options.all_pairs = o["all_pairs"] && o["all_pairs"].as<bool>();
  }
  return options;
}

class EvoReferenceTest : public ::testing::TestWithParam<EvoCase> {};

void expectRelative(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, 1e-6 * std::abs(expected)) << what;
}

TEST_P(EvoReferenceTest, MatchesEvo) {
  const YAML::Node& c = GetParam().node;
  const EvalOptions options = optionsFor(c);
  const EvalResult result = evaluate(options);

  EXPECT_EQ(result.matched_poses, c["matched_poses"].as<std::size_t>());
  EXPECT_EQ(result.errors.size(), c["n_values"].as<std::size_t>());
  EXPECT_EQ(result.title, c["title"].as<std::string>());
  const YAML::Node s = c["stats"];
  expectRelative(result.stats.rmse, s["rmse"].as<double>(), "rmse");
  expectRelative(result.stats.mean, s["mean"].as<double>(), "mean");
  expectRelative(result.stats.median, s["median"].as<double>(), "median");
  expectRelative(result.stats.std, s["std"].as<double>(), "std");
  expectRelative(result.stats.min, s["min"].as<double>(), "min");
  expectRelative(result.stats.max, s["max"].as<double>(), "max");
  expectRelative(result.stats.sse, s["sse"].as<double>(), "sse");
}

INSTANTIATE_TEST_SUITE_P(EvoV1365, EvoReferenceTest, ::testing::ValuesIn(loadCases(false)),
                         [](const ::testing::TestParamInfo<EvoCase>& info) {
                           return info.param.label;
                         });

// 41 cases in the file: 33 from files (all run above), 8 from the ROS bag (excluded, see above).
TEST(EvoReferenceData, EveryFileCaseIsRunAndOnlyBagCasesAreLeftOut) {
  EXPECT_EQ(loadCases(false).size(), 33u);
  const std::vector<EvoCase> bag = loadCases(true);
  EXPECT_EQ(bag.size(), 8u);
  for (const EvoCase& c : bag) {
    EXPECT_EQ(c.node["name"].as<std::string>().rfind("rosbag_", 0), 0u) << c.label;
  }
}

}  // namespace
}  // namespace vilog::eval
