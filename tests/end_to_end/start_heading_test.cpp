// The IG estimator at any start heading (source.start_heading_deg turns the simulated world and
// trajectory about the start): the static initialiser assumes nothing about the yaw, the GNSS
// heading alignment finds it, and the IG goal (0.10 m / 0.3 deg over urban 1200 s) holds at
// 0, 37, 180 and -100 deg. The GNSS noise is drawn in the route's frame
// (`source.gnss.noise_frame: route`): the same distribution as in ENU, but the same draws
// relative to the route at every heading, so the four runs differ only by what the heading
// itself changes — and they must then give the same figures. (Drawn in ENU, each heading meets
// another realisation of the noise, and the figures spread as different seeds do:
// docs/benchmarks.md, "Start heading".)
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include "run_figures.h"

namespace {

namespace fs = std::filesystem;

struct HeadingRun {
  double heading_deg = 0.0;
  vilog::e2e::RunFigures run;
};

HeadingRun runAtHeading(double heading_deg) {
  const fs::path out = fs::temp_directory_path() /
                       ("vilog_heading_" + std::to_string(::getpid()) + "_" +
                        std::to_string(static_cast<int>(heading_deg)));
  fs::remove_all(out);
  HeadingRun r{heading_deg, vilog::e2e::runConfig("urban_ig.yaml",
                                                  "--set source.gnss.noise_frame=route --set source.start_heading_deg=" +
                                                      std::to_string(heading_deg),
                                                  out)};
  fs::remove_all(out);
  return r;
}

TEST(StartHeading, UrbanIgAlignsAndHoldsItsFiguresAtEveryHeading) {
  std::vector<HeadingRun> runs;
  for (const double heading : {0.0, 37.0, 180.0, -100.0}) runs.push_back(runAtHeading(heading));
  for (const HeadingRun& r : runs) {
    SCOPED_TRACE("start heading " + std::to_string(r.heading_deg) + " deg");
    ASSERT_EQ(r.run.status, 0) << r.run.log;
    const YAML::Node calibration = r.run.summary["calibration"];
    ASSERT_EQ(calibration["gnss0.heading_aligned"][0].as<int>(), 1) << r.run.log;
    // The alignment's yaw is the world's: within a few tenths of a degree of the start heading.
    const double yaw_deg = calibration["gnss0.heading_yaw_deg"][0].as<double>();
    EXPECT_NEAR(std::remainder(yaw_deg - r.heading_deg, 360.0), 0.0, 0.3);
    const double ate = r.run.ate_m;
    const double are = r.run.are_deg;
    EXPECT_LT(ate, 0.10);
    EXPECT_LT(are, 0.3);
    // The same figures as at 0 deg: the estimator is blind to the heading.
    const double ate0 = runs.front().run.ate_m;
    const double are0 = runs.front().run.are_deg;
    EXPECT_NEAR(ate, ate0, 0.01 * ate0);
    EXPECT_NEAR(are, are0, 0.005);
    std::cout << "[ heading  ] " << r.heading_deg << " deg: ATE " << ate << " m, ARE " << are
              << " deg, aligned yaw " << yaw_deg << " deg\n";
  }
}

}  // namespace
