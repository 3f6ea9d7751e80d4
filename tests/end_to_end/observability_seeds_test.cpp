// The lever arm estimated as shipped against the same guess held, over many noise draws (label
// `long`): urban IG 1200 s, seeds 1-10. One run says little here: the lever arm is weakly
// observed (8 turns in 1200 s, 5 cm fixes), so each seed's noise moves the estimate by about as
// much as the guess is off. Issue 9 asks that estimating it not make the IG figures worse: the
// mean ATE over the seeds is no larger than with the guess held, no seed is more than 5 % worse,
// and the ARE does not change. The figures are in docs/benchmarks.md ("Calibration guesses").
#include <filesystem>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "run_util.h"

namespace {

namespace fs = std::filesystem;
using namespace vilog::e2e;  // NOLINT: test-local helpers

struct Figures {
  double ate_m = 0.0;
  double are_deg = 0.0;
};

Figures runUrbanIg(int seed, const std::string& sets, const fs::path& out) {
  std::string log;
  const int status = runVilog("run " + std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_ig.yaml" +
                                  " --set source.seed=" + std::to_string(seed) + sets +
                                  " --out " + out.string(),
                              &log);
  EXPECT_EQ(status, 0) << log;
  if (status != 0) return {};
  const YAML::Node summary = YAML::LoadFile((out / "summary.json").string());
  return {summary["ate_m"].as<double>(), summary["are_deg"].as<double>()};
}

TEST(CalibrationObservabilitySeeds, UrbanLeverArmEstimatedIsNoWorseThanHeldOverTenSeeds) {
  const fs::path root = fs::path(VILOG_BINARY_DIR) / "e2e_observability_seeds";
  fs::remove_all(root);
  constexpr int kSeeds = 10;
  double ate_estimated = 0.0, ate_held = 0.0, are_estimated = 0.0, are_held = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const std::string tag = "seed" + std::to_string(seed);
    const Figures e = runUrbanIg(seed, "", root / (tag + "_estimated"));
    const Figures h = runUrbanIg(seed, " --set sensors.gnss0.estimate_lever_arm=false", root / (tag + "_held"));
    EXPECT_LE(e.ate_m, 1.05 * h.ate_m) << tag;
    ate_estimated += e.ate_m / kSeeds;
    ate_held += h.ate_m / kSeeds;
    are_estimated += e.are_deg / kSeeds;
    are_held += h.are_deg / kSeeds;
    std::cout << "[ seeds    ] " << tag << ": ATE " << e.ate_m << " m estimated, " << h.ate_m
              << " m held; ARE " << e.are_deg << " / " << h.are_deg << " deg\n";
  }
  EXPECT_LE(ate_estimated, ate_held);
  EXPECT_LE(are_estimated, 1.02 * are_held);
  std::cout << "[ seeds    ] mean ATE " << ate_estimated << " m estimated, " << ate_held
            << " m held; mean ARE " << are_estimated << " / " << are_held << " deg\n";
}

}  // namespace
