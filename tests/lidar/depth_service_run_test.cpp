// The depth service in a real run (`vilog run`, configs/sim/urban_li.yaml, 50 s: the static start,
// then 20 s of driving; simulated to a folder first, which gives the probe a stream): the test
// plugin `test_depth_probe` (plugins/depth_probe.cpp), loaded from this folder's build, finds
// the LiDAR's `depth_provider` through the kernel's service registry at its first use and asks
// it, for one keyframe per window, along a camera's rays (the suite's camera place, looking
// ahead), and again once the keyframe has left the window (nothing then). Its answers are
// checked against the simulator's ray-cast truth at the keyframe's true pose (the truth only
// evaluates). The maps are de-skewed through the IMU plugin's propagation;
// the LiDAR is told its calibration as a calibrated rig would be (T_b_l and dt held at the
// simulator's values, in the config): the depth's σ is the plane fit's, and an estimated T_b_l
// still off by tenths of a degree would move the map by more than that (docs/benchmarks.md).
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "run_util.h"
#include "sim_source.h"
#include "vilog/time.h"

namespace {

namespace fs = std::filesystem;
using vilog::e2e::readLines;
using vilog::e2e::runVilog;
using vilog::e2e::splitCsv;

constexpr double kDurationS = 50.0;
constexpr double kWithinThreeSigma = 0.95;  // the brief's bound, as in depth_provider_test

// A 4 × 4 matrix node as flow YAML.
std::string matrixText(const YAML::Node& rows) {
  YAML::Emitter out;
  out << YAML::Flow << rows;
  return out.c_str();
}

TEST(DepthServiceRun, ACameraLikeProbeGetsDepthsWithinThreeSigmaOfTheTruth) {
  const fs::path root = fs::temp_directory_path() / ("vilog_depth_run_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  const std::string config = std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban_li.yaml";
  const YAML::Node suite = YAML::LoadFile(std::string(VILOG_SOURCE_DIR) + "/configs/sim/urban.yaml");
  const YAML::Node truth = suite["source"]["truth"]["lidar0"];
  // A data set with a stream for the probe (a source serves sensors of its kinds only: the
  // probe rides on a GNSS stream it ignores), replayed with the probe.
  std::ofstream(root / "sim.yaml") << "include: " << config << "\nsource: { duration_s: " << kDurationS
                                   << " }\nsensors:\n  probe0: {plugin: gnss, topic: /probe}\n";
  std::ofstream(root / "no_source.yaml") << "include: " << config << "\nsource: null\n";
  std::ofstream(root / "probe.yaml")
      << "include: no_source.yaml\nsource: {plugin: folder, path: data}\nplugin_paths: ["
      << VILOG_LIDAR_TEST_PLUGIN_DIR << "]\n"
      << "sensors:\n"
      << "  lidar0:\n    estimate_extrinsic: false\n    dt: { init_s: " << truth["dt_s"].as<double>()
      << ", estimate: false }\n    T_b_l: { matrix: " << matrixText(truth["T_b_l"]["matrix"]) << " }\n"
      << "  probe0: { plugin: test_depth_probe, out: " << (root / "probe.csv").string()
      << ", origin_b: [0.09, -0.2, -0.054], forward_b: [1, 0, 0], down_b: [0, 0, 1], fov_deg: 70, "
         "columns: 40, rows: 30, keyframes_back: 10 }\n";
  std::string log;
  ASSERT_EQ(runVilog("sim " + (root / "sim.yaml").string() + " --out " + (root / "data").string(), &log), 0)
      << log;
  ASSERT_EQ(runVilog("run " + (root / "probe.yaml").string() + " --out " + (root / "run").string(), &log), 0)
      << log;
  const YAML::Node summary = YAML::LoadFile((root / "run" / "summary.json").string());
  ASSERT_TRUE(summary["calibration"]["probe0.provider_found"].IsDefined()) << log;
  EXPECT_EQ(summary["calibration"]["probe0.provider_found"][0].as<double>(), 1.0);
  // Rays answered for a keyframe, asked again once it left the window: nothing.
  ASSERT_TRUE(summary["calibration"]["probe0.asked_after_leaving"].IsDefined()) << log;
  EXPECT_GT(summary["calibration"]["probe0.asked_after_leaving"][0].as<double>(), 1000.0);
  EXPECT_EQ(summary["calibration"]["probe0.answered_after_leaving"][0].as<double>(), 0.0);

  // The truth: the same scenario, in process.
  YAML::Node params = YAML::Clone(suite["source"]);
  params["duration_s"] = kDurationS;
  vilog::sim::SimSource source;
  source.configure(params, vilog::PluginContext{"source", "source", "", nullptr});
  source.open(vilog::SourceContext{});
  const vilog::Timestamp start_ns = vilog::fromSeconds(1700000000.0);

  const std::vector<std::string> rows = readLines(root / "probe.csv");
  ASSERT_GT(rows.size(), 1u);
  int rays = 0, answered = 0, within = 0, into_sky = 0, keyframes = 0;
  long last_kf = -1;
  std::vector<double> errors, sigmas, errors_driving;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = splitCsv(rows[i]);
    ASSERT_EQ(f.size(), 15u) << rows[i];
    ++rays;
    const long kf = std::stol(f[0]);
    keyframes += kf != last_kf;
    last_kf = kf;
    if (f[8] != "1") continue;
    ++answered;
    // Keyframe stamps are on the IMU clock, the simulator's true time.
    const double t = vilog::toSeconds(std::stoll(f[1]) - start_ns);
    const vilog::Pose T_w_b = source.scenario().trajectory.poseAt(t);
    const Eigen::Vector3d o_b(std::stod(f[2]), std::stod(f[3]), std::stod(f[4]));
    const Eigen::Vector3d d_b(std::stod(f[5]), std::stod(f[6]), std::stod(f[7]));
    const double depth = std::stod(f[9]), sigma = std::stod(f[10]);
    vilog::sim::RayHit hit;
    if (!source.caster().cast(T_w_b * o_b, T_w_b.q * d_b, 200.0, hit)) {
      ++into_sky;
      continue;
    }
    errors.push_back(std::abs(depth - hit.t));
    sigmas.push_back(sigma);
    if (t > 35.0) errors_driving.push_back(std::abs(depth - hit.t));
    within += std::abs(depth - hit.t) <= 3.0 * sigma;
  }
  const auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const double share = answered > 0 ? static_cast<double>(within) / answered : 0.0;
  std::cout << "[ info ] " << keyframes << " keyframes, " << rays << " rays, " << answered << " answered, "
            << 100.0 * share << " % within 3 sigma, " << into_sky << " into the sky; median |error| "
            << 1e3 * median(errors) << " mm (" << 1e3 * median(errors_driving) << " mm after 35 s), median sigma "
            << 1e3 * median(sigmas) << " mm; asked again after leaving the window "
            << summary["calibration"]["probe0.asked_after_leaving"][0].as<double>() << ", answered "
            << summary["calibration"]["probe0.answered_after_leaving"][0].as<double>() << "\n";
  ASSERT_GT(keyframes, 20);
  ASSERT_GT(answered, 300);
  EXPECT_GE(share, kWithinThreeSigma);
  fs::remove_all(root);
}

}  // namespace
