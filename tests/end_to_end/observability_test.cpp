// Calibration observability (eq. 18) with the real plugins: urban IG as shipped, the GNSS lever
// arm estimated from the suite's guess (2 cm off on every axis, prior sigma 2 cm). The vehicle
// drives on the ground: its rotations are about the vertical, so the lever arm's z trades against
// the height of every pose and is held in every window; x and y trade against a shift of every
// position while the vehicle drives straight, and are observed only across a turn. A window's own
// measurements observe them weakly even then (scaled eigenvalues ~1e-3 against the 2 cm prior
// where a turn is in the window, ~1e-4 on straights, ~3e-5 along z), so urban_ig.yaml sets
// `hold_below: 4e-4` between them; the figures are in docs/benchmarks.md. Estimating the lever
// arm then does not make the IG figures worse than holding the same guess.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "run_figures.h"

namespace {

namespace fs = std::filesystem;
using namespace vilog::e2e;  // NOLINT: test-local helpers

// The yaw (rad, unwrapped) of each pose of a TUM trajectory: the body's forward axis in the world.
std::vector<double> unwrappedYaw(const std::vector<TumPose>& poses) {
  std::vector<double> yaw;
  for (const TumPose& p : poses) {
    const Eigen::Quaterniond q(p.values[6], p.values[3], p.values[4], p.values[5]);
    const Eigen::Vector3d forward = q.normalized() * Eigen::Vector3d::UnitX();
    double a = std::atan2(forward.y(), forward.x());
    if (!yaw.empty()) a = yaw.back() + std::remainder(a - yaw.back(), 2 * M_PI);
    yaw.push_back(a);
  }
  return yaw;
}

TEST(CalibrationObservabilityRun, UrbanLeverArmZHeldAlwaysXYReleasedInTurnsOnly) {
  const fs::path root = fs::path(VILOG_BINARY_DIR) / "e2e_observability";
  fs::remove_all(root);
  const RunFigures run = runConfig("urban_ig.yaml", "--set source.duration_s=300", root / "run");
  ASSERT_EQ(run.status, 0) << run.log;
  // The yaw swept over each window's span, from the estimated trajectory (one pose a keyframe).
  const std::vector<TumPose> poses = readTum(root / "run" / "trajectory.tum");
  const std::vector<double> yaw = unwrappedYaw(poses);
  auto yawSweptDeg = [&](std::int64_t from_ns, std::int64_t to_ns) {
    double lo = 1e9, hi = -1e9;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (poses[i].stamp_ns < from_ns || poses[i].stamp_ns > to_ns) continue;
      lo = std::min(lo, yaw[i]);
      hi = std::max(hi, yaw[i]);
    }
    return hi >= lo ? (hi - lo) * 180.0 / M_PI : 0.0;
  };

  const std::vector<std::string> lines = readLines(root / "run" / "calibration.csv");
  ASSERT_GT(lines.size(), 200u);
  const std::vector<std::string> header = splitCsv(lines[0]);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* key : {"newest_stamp", "gnss0.calib_rank", "gnss0.calib_held[0]",
                          "gnss0.calib_directions[8]"}) {
    ASSERT_TRUE(col.count(key)) << key << " missing from calibration.csv";
  }
  int windows = 0, z_released = 0;
  int turn_windows = 0, turn_released = 0;
  int straight_windows = 0, straight_released = 0;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const std::vector<std::string> row = splitCsv(lines[r]);
    if (row.at(col["gnss0.calib_rank"]).empty()) continue;
    ++windows;
    const int rank = std::stoi(row.at(col["gnss0.calib_rank"]));
    // The free (released) directions' parts along z and in the horizontal plane.
    double z_free = 0.0;
    double xy_free = 0.0;
    for (int i = 0; i < 3; ++i) {
      if (row.at(col["gnss0.calib_held[" + std::to_string(i) + "]"]) == "1") continue;
      auto d = [&](int k) {
        return std::stod(row.at(col["gnss0.calib_directions[" + std::to_string(3 * i + k) + "]"]));
      };
      z_free += d(2) * d(2);
      xy_free += d(0) * d(0) + d(1) * d(1);
    }
    if (std::sqrt(z_free) >= 0.1) ++z_released;
    // Λ_θ is computed before the solve, with the new keyframe in and the oldest not yet
    // marginalised: 21 keyframes a second apart, the 20 s before the newest one.
    const std::int64_t newest = secondsTextToNs(row.at(col["newest_stamp"]));
    const double swept = yawSweptDeg(newest - 20'000'000'000, newest);
    if (swept > 60.0) {  // a turn (the urban turns are 90 deg over ~10 s) is in the window
      ++turn_windows;
      if (rank == 2 && xy_free > 1.9) ++turn_released;
    } else if (swept < 3.0) {  // straight driving (or standing)
      ++straight_windows;
      if (rank > 0) ++straight_released;
    }
  }
  EXPECT_GT(windows, 200);
  EXPECT_EQ(z_released, 0) << "the lever arm's z must be held in every window";
  // 300 s hold two turns: ~20 windows with most of one in them.
  ASSERT_GT(turn_windows, 15);
  EXPECT_GE(turn_released, 0.9 * turn_windows) << turn_released << " of " << turn_windows;
  ASSERT_GT(straight_windows, 150);
  EXPECT_EQ(straight_released, 0) << "of " << straight_windows << " straight windows";
  std::cout << "[ observab ] " << windows << " windows: x and y released in " << turn_released
            << " of " << turn_windows << " turn windows, something released in "
            << straight_released << " of " << straight_windows << " straight ones, z in "
            << z_released << "\n";
}

// Estimating the lever arm as shipped does not make the figures worse than holding the same
// guess. (Before the square-root elimination the kernel read it as observed on straight roads
// too and released it; it then went where the turns' noisy fixes put it, and ATE doubled. With
// the default prior sigma of 10 cm, released in the turns only, it also went 2-5 cm from the
// truth: the data alone know it no better than the 2 cm guess, so the prior must say what the
// guess is worth — docs/benchmarks.md. observability_seeds_test.cpp checks ten 1200 s runs.)
TEST(CalibrationObservabilityRun, UrbanLeverArmEstimatedIsNoWorseThanHeld) {
  const fs::path root = fs::path(VILOG_BINARY_DIR) / "e2e_observability_figures";
  fs::remove_all(root);
  const RunFigures estimated_run = runConfig("urban_ig.yaml", "--set source.duration_s=300", root / "estimated");
  ASSERT_EQ(estimated_run.status, 0) << estimated_run.log;
  const RunFigures held_run = runConfig(
      "urban_ig.yaml", "--set source.duration_s=300 --set sensors.gnss0.estimate_lever_arm=false", root / "held");
  ASSERT_EQ(held_run.status, 0) << held_run.log;
  const YAML::Node& estimated = estimated_run.summary;
  const double ate_estimated = estimated_run.ate_m, ate_held = held_run.ate_m;
  const double are_estimated = estimated_run.are_deg, are_held = held_run.are_deg;
  EXPECT_LE(ate_estimated, 1.02 * ate_held);
  EXPECT_LE(are_estimated, 1.02 * are_held);
  // Its z is held in every window; the released directions (x and y in the turns) are
  // eigenvectors with <= 1e-3 of z in them, so z moves by that share of their steps only.
  const YAML::Node lever = estimated["calibration"]["gnss0.lever_arm"];
  ASSERT_TRUE(lever.IsSequence());
  EXPECT_NEAR(lever[2].as<double>(), -0.345, 1e-3);
  // x and y did move (released in the turns).
  EXPECT_GT(std::hypot(lever[0].as<double>() - 0.02, lever[1].as<double>() + 0.05), 1e-3);
  std::cout << "[ observab ] ATE " << ate_estimated << " m estimated, " << ate_held
            << " m held; ARE " << are_estimated << " / " << are_held << " deg\n";
}

// The MAV tilts, so every axis of its lever arm is observed in flight: estimated as shipped
// (mav_ig.yaml) over five 150 s noise draws, the mean ATE is no larger than with the same
// guess held, and the ARE does not change.
TEST(CalibrationObservabilityRun, MavLeverArmEstimatedIsNoWorseThanHeld) {
  const fs::path root = fs::path(VILOG_BINARY_DIR) / "e2e_observability_mav";
  fs::remove_all(root);
  const LeverArmSeeds r = leverArmEstimatedAgainstHeld("mav_ig.yaml", 5, root);
  ASSERT_TRUE(r.all_ran) << r.estimated.back().log << r.held.back().log;
  EXPECT_LE(r.ate_estimated, r.ate_held);
  EXPECT_LE(r.are_estimated, 1.02 * r.are_held);
  std::cout << "[ observab ] mav, mean of " << r.estimated.size() << " seeds: ATE " << r.ate_estimated
            << " m estimated, " << r.ate_held << " m held; ARE " << r.are_estimated << " / " << r.are_held
            << " deg\n";
}

}  // namespace
