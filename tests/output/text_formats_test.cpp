// The text pieces of the output files: reals, CSV fields, JSON literals and objects.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

#include "output/csv_row.h"
#include "output/json_text.h"
#include "output/number_text.h"
#include "output/run_summary.h"

namespace vilog::kernel {
namespace {

TEST(FormatReal, ShortestTextThatReadsBack) {
  EXPECT_EQ(formatReal(0.5), "0.5");
  EXPECT_EQ(formatReal(-0.07), "-0.07");
  EXPECT_EQ(formatReal(2.0), "2");
  EXPECT_EQ(formatReal(1e-5), "1e-05");
  EXPECT_EQ(formatReal(1403715523.912), "1403715523.912");
  EXPECT_EQ(formatReal(std::nan("")), "nan");
  EXPECT_EQ(formatReal(-std::numeric_limits<double>::infinity()), "-inf");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> exponent(-30.0, 30.0);
  for (int i = 0; i < 2000; ++i) {
    const double x = std::pow(10.0, exponent(rng)) * (i % 2 ? -1.0 : 1.0);
    EXPECT_EQ(std::strtod(formatReal(x).c_str(), nullptr), x) << formatReal(x);
  }
}

TEST(CsvRow, QuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(CsvRow().text("a").text("b,c").text("say \"hi\"").text("").line(),
            "a,\"b,c\",\"say \"\"hi\"\"\",\n");
  EXPECT_EQ(CsvRow().integer(-3).real(0.25).stamp(1403715523912000001).empty().line(),
            "-3,0.25,1403715523.912000001,\n");
  EXPECT_EQ(CsvRow().stamp(-500000000).line(), "-0.500000000\n");
}

TEST(JsonText, LiteralsAndObjects) {
  EXPECT_EQ(jsonString("a\"b\\c\nd\x01"), "\"a\\\"b\\\\c\\nd\\u0001\"");
  EXPECT_EQ(jsonNumber(std::nan("")), "null");
  EXPECT_EQ(jsonNumber(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(jsonNumber(std::optional<double>()), "null");
  EXPECT_EQ(jsonArray({0.1, 2.0, std::nan("")}), "[0.1, 2, null]");
  EXPECT_EQ(jsonArray({}), "[]");
  EXPECT_EQ(JsonObject().text(), "{}");
  JsonObject inner;
  inner.add("x", "[1]");
  JsonObject outer;
  outer.add("b", "1").add("a", inner.text(1));
  EXPECT_EQ(outer.text(), "{\n  \"b\": 1,\n  \"a\": {\n    \"x\": [1]\n  }\n}");
}

TEST(SummaryJson, NonFiniteAndUnknownValuesAreNull) {
  RunSummary s;
  s.wall_s = 0.0;
  s.data_duration_s = std::numeric_limits<double>::infinity();
  s.calib_min_eigenvalue = std::nan("");
  s.calibration = {{"a\"b", {std::nan(""), 1.0}}, {"a\"b", {2.0}}};
  s.accuracy_error = "no pose matched";
  const std::string text = formatSummaryJson(s);
  const YAML::Node json = YAML::Load(text);
  ASSERT_TRUE(json.IsMap()) << text;
  EXPECT_TRUE(json["ate_m"].IsNull());
  EXPECT_EQ(json["accuracy_error"].as<std::string>(), "no pose matched");
  EXPECT_TRUE(json["data_duration_s"].IsNull());
  EXPECT_TRUE(json["realtime_factor"].IsNull());
  EXPECT_TRUE(json["peak_rss_mb"].IsNull());
  EXPECT_TRUE(json["calib_min_eigenvalue"].IsNull());
  EXPECT_TRUE(json["backend_ms_p99"].IsNull());
  ASSERT_EQ(json["calibration"].size(), 1u);  // a repeated key: the first report
  EXPECT_TRUE(json["calibration"]["a\"b"][0].IsNull());
  EXPECT_EQ(json["calibration"]["a\"b"][1].as<double>(), 1.0);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
}

TEST(SummaryJson, FixedKeyOrder) {
  RunSummary s;
  eval::AccuracyMetrics m;
  m.ate_m = 0.05;
  m.are_deg = 0.2;
  m.ate_m_noalign = 1.5;
  m.matched = 12;
  s.accuracy = m;
  s.topology_counts = {{"IG", 3}, {"I", 2}, {"LVIG", 1}};
  const YAML::Node json = YAML::Load(formatSummaryJson(s));
  std::vector<std::string> keys;
  for (const auto& kv : json) keys.push_back(kv.first.as<std::string>());
  const std::vector<std::string> expected = {
      "ate_m", "are_deg", "ate_m_noalign", "matched_poses", "windows", "keyframes",
      "backend_ms_median", "backend_ms_p99", "backend_ms_mean", "backend_ms_max",
      "data_duration_s", "wall_s", "realtime_factor", "peak_rss_mb", "calib_rank",
      "calib_min_eigenvalue", "calibration", "topology_counts"};
  EXPECT_EQ(keys, expected);
  std::vector<std::string> topologies;
  for (const auto& kv : json["topology_counts"]) topologies.push_back(kv.first.as<std::string>());
  EXPECT_EQ(topologies, (std::vector<std::string>{"I", "IG", "LVIG"}));
  EXPECT_EQ(json["matched_poses"].as<int>(), 12);
  EXPECT_EQ(json["ate_m"].as<double>(), 0.05);
}

}  // namespace
}  // namespace vilog::kernel
