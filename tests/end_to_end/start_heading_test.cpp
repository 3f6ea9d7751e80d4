// The IG estimator at any start heading (source.start_heading_deg turns the simulated world and
// trajectory about the start): the static initialiser assumes nothing about the yaw, the GNSS
// heading alignment finds it, and the accuracy holds. Urban 300 s (the 30 s static start, the
// alignment, ~270 s of driving).
#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "run_util.h"

namespace {

namespace fs = std::filesystem;

class StartHeading : public ::testing::TestWithParam<double> {};

TEST_P(StartHeading, UrbanIgAlignsAndHoldsItsAccuracy) {
  const double heading = GetParam();
  const fs::path out = fs::temp_directory_path() /
                       ("vilog_heading_" + std::to_string(::getpid()) + "_" +
                        std::to_string(static_cast<int>(heading)));
  fs::remove_all(out);
  std::string log;
  const int status = vilog::e2e::runVilog(
      "run " + std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_ig.yaml" +
          " --set source.duration_s=300 --set source.start_heading_deg=" +
          std::to_string(heading) + " --out " + out.string(),
      &log);
  ASSERT_EQ(status, 0) << log;
  const YAML::Node summary = YAML::LoadFile((out / "summary.json").string());
  const YAML::Node calibration = summary["calibration"];
  ASSERT_EQ(calibration["gnss0.heading_aligned"][0].as<int>(), 1) << log;
  // The alignment's yaw is the world's: within a few tenths of a degree of the start heading.
  const double yaw_deg = calibration["gnss0.heading_yaw_deg"][0].as<double>();
  EXPECT_NEAR(std::remainder(yaw_deg - heading, 360.0), 0.0, 0.3);
  // The IG goal is 0.10 m / 0.3 deg over 1200 s. 300 s end before the yaw has settled, and
  // each heading meets another realisation of the GNSS noise (drawn in ENU), so the ARE bound is
  // looser here; the figures per heading and why they differ are in docs/benchmarks.md.
  EXPECT_LT(summary["ate_m"].as<double>(), 0.10);
  EXPECT_LT(summary["are_deg"].as<double>(), 0.6);
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Degrees, StartHeading, ::testing::Values(0.0, 37.0, 180.0, -100.0),
                         [](const ::testing::TestParamInfo<double>& info) {
                           const int d = static_cast<int>(info.param);
                           return d < 0 ? "minus" + std::to_string(-d) : std::to_string(d);
                         });

}  // namespace
