#pragma once
// The issues' drift requirement as they state it, for one seed: `config` run (and simulated, for
// the truth) over duration_s with source.seed = seed, the end-point error with the first keyframe
// anchored to the truth (driftOfRun) at most max_percent of the distance driven. Shared by the
// per-seed drift tests (label `long`).
#include <cmath>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "run_util.h"

namespace vilog::e2e {

// Checks one seed and prints its figure under `tag`; returns the drift in % of the distance (NaN
// when the run gave none, which is a failure). `sim_sets` go to the simulation only.
inline double expectSeedDriftWithin(const std::string& tag, const std::string& config, int seed, double duration_s,
                                    double max_percent, const std::string& sim_sets = "") {
  const std::string seed_text = std::to_string(seed);
  const RunAndTruth run = runAndSimulate(
      "vilog_" + tag + "_seed" + seed_text + "_" + std::to_string(::getpid()), config,
      "--set source.duration_s=" + std::to_string(duration_s) + " --set source.seed=" + seed_text, sim_sets);
  const double nan = std::nan("");
  EXPECT_EQ(run.sim_status, 0) << run.sim_log;
  EXPECT_EQ(run.run_status, 0) << run.run_log;
  if (run.sim_status != 0 || run.run_status != 0) return nan;
  const DriftOfRun d = driftOfRun(run, duration_s);
  fs::remove_all(run.root);
  EXPECT_TRUE(d.finite) << "seed " << seed << ": a written position is not finite";
  EXPECT_GT(d.distance_m, 1000.0) << "seed " << seed << ": the run drives";
  if (!d.finite || !(d.distance_m > 1000.0)) return nan;
  const double percent = 100.0 * d.drift_m / d.distance_m;
  std::cout << "[ " << tag << " seeds ] seed " << seed << ": drift " << d.drift_m << " m over " << d.distance_m
            << " m at " << d.at_s << " s (" << percent << " %)\n";
  EXPECT_LE(percent, max_percent) << "seed " << seed;
  return percent;
}

}  // namespace vilog::e2e
