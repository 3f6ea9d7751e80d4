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
#include "run_figures.h"

namespace {

namespace fs = std::filesystem;
using namespace vilog::e2e;  // NOLINT: test-local helpers

TEST(CalibrationObservabilitySeeds, UrbanLeverArmEstimatedIsNoWorseThanHeldOverTenSeeds) {
  const fs::path root = fs::path(VILOG_BINARY_DIR) / "e2e_observability_seeds";
  fs::remove_all(root);
  const LeverArmSeeds r = leverArmEstimatedAgainstHeld("urban_ig.yaml", 10, root);
  for (std::size_t i = 0; i < r.estimated.size(); ++i) {
    const RunFigures& e = r.estimated[i];
    const RunFigures& h = r.held[i];
    ASSERT_EQ(e.status, 0) << e.log;
    ASSERT_EQ(h.status, 0) << h.log;
    EXPECT_LE(e.ate_m, 1.05 * h.ate_m) << "seed " << i + 1;
    std::cout << "[ seeds    ] seed" << i + 1 << ": ATE " << e.ate_m << " m estimated, " << h.ate_m
              << " m held; ARE " << e.are_deg << " / " << h.are_deg << " deg\n";
  }
  EXPECT_LE(r.ate_estimated, r.ate_held);
  EXPECT_LE(r.are_estimated, 1.02 * r.are_held);
  std::cout << "[ seeds    ] mean ATE " << r.ate_estimated << " m estimated, " << r.ate_held
            << " m held; mean ARE " << r.are_estimated << " / " << r.are_held << " deg\n";
}

}  // namespace
