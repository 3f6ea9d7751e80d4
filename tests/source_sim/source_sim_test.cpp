// Tests of the `sim` source: physical consistency of every stream with the truth (noise off),
// determinism across processes, independence of streams, the ray caster's index.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include <GeographicLib/LocalCartesian.hpp>
#include <gtest/gtest.h>

#include "camera_generator.h"
#include "camera_model.h"
#include "gnss_generator.h"
#include "random_stream.h"
#include "ray_caster.h"
#include "sim_source.h"
#include "stream_bytes.h"
#include "vilog/constants.h"
#include "vilog/errors.h"
#include "vilog/so3.h"

namespace vilog::sim {
namespace {

using Sensors = std::vector<std::pair<std::string, std::string>>;

std::unique_ptr<SimSource> makeSource(const std::string& params_yaml, const Sensors& sensors) {
  auto source = std::make_unique<SimSource>();
  source->configure(YAML::Load(params_yaml), PluginContext{"source", "source", "", nullptr});
  SourceContext context;
  for (const auto& [name, plugin] : sensors) context.sensors.push_back(SensorRequest{name, plugin, "", YAML::Node()});
  source->open(context);
  return source;
}

std::vector<Measurement> drain(SimSource& source) {
  std::vector<Measurement> out;
  Measurement m;
  while (source.next(m)) out.push_back(m);
  return out;
}

double rel(const SimSource& s, Timestamp t) { return toSeconds(t - fromSeconds(1700000000.0)); }

// RK4 dead reckoning over [t0, t0 + 10 s] from the true initial state, steps of two IMU periods
// with the middle sample as the midpoint.
double deadReckoningError(const std::string& scenario, double t0, const std::string& more = "") {
  auto source = makeSource("{scenario: " + scenario + ", duration_s: " + std::to_string(t0 + 11) + ", noise: false" + more + "}",
                           {{"imu0", "imu"}});
  std::vector<ImuSample> imu;
  for (const auto& m : drain(*source)) imu.push_back(std::get<ImuSample>(m.data));
  const Trajectory& traj = source->scenario().trajectory;
  const size_t k0 = static_cast<size_t>(std::llround(t0 * 200));
  const KinematicState x0 = traj.at(rel(*source, imu[k0].stamp));
  Eigen::Quaterniond q(x0.R_w_b);
  Eigen::Vector3d p = x0.p_w_b, v = x0.v_w_b;
  const Eigen::Vector3d g(0, 0, -kGravity);
  struct D {
    Eigen::Vector4d dq;
    Eigen::Vector3d dp, dv;
  };
  auto deriv = [&](const Eigen::Quaterniond& qq, const Eigen::Vector3d& vv, const ImuSample& s) {
    D d;
    const Eigen::Quaterniond w(0, s.gyro_b.x(), s.gyro_b.y(), s.gyro_b.z());
    d.dq = 0.5 * (qq * w).coeffs();
    d.dp = vv;
    d.dv = qq * s.accel_b + g;
    return d;
  };
  auto add = [](const Eigen::Quaterniond& qq, const Eigen::Vector4d& dq, double h) {
    return Eigen::Quaterniond(Eigen::Vector4d(qq.coeffs() + h * dq));
  };
  const double h = 0.01;
  size_t k = k0;
  for (; k + 2 <= k0 + 2000; k += 2) {
    const D a = deriv(q, v, imu[k]);
    const D b = deriv(add(q, a.dq, h / 2), v + h / 2 * a.dv, imu[k + 1]);
    const D c = deriv(add(q, b.dq, h / 2), v + h / 2 * b.dv, imu[k + 1]);
    const D e = deriv(add(q, c.dq, h), v + h * c.dv, imu[k + 2]);
    p += h / 6 * (a.dp + 2 * b.dp + 2 * c.dp + e.dp);
    v += h / 6 * (a.dv + 2 * b.dv + 2 * c.dv + e.dv);
    q = add(q, (a.dq + 2 * b.dq + 2 * c.dq + e.dq) / 6, h).normalized();
  }
  const KinematicState x1 = traj.at(rel(*source, imu[k].stamp));
  EXPECT_GT((x1.p_w_b - x0.p_w_b).norm(), 3.0) << "the test interval should contain motion";
  return (p - x1.p_w_b).norm();
}

TEST(SimImu, UrbanReadingsIntegrateBackOntoTrajectory) { EXPECT_LT(deadReckoningError("urban", 35.0), 0.01); }
TEST(SimImu, MavReadingsIntegrateBackOntoTrajectory) { EXPECT_LT(deadReckoningError("mav", 20.0), 0.01); }
TEST(SimImu, MavWithAttitudeSweepsIntegratesBackOntoTrajectory) {
  EXPECT_LT(deadReckoningError("mav", 20.0, ", mav: {attitude_sweep_deg: 20}"), 0.01);
  EXPECT_LT(deadReckoningError("mav", 61.0, ", mav: {attitude_sweep_deg: 20}"), 0.01);
}

// mav.attitude_sweep_deg: in cruise (15-130 s) roll and pitch sweep ±20° on top of the
// thrust's tilt (≤ 6° without; only the take-off transition tilts more, ~27° for a moment), so
// every axis of an extrinsic is excited; the ground phases stay exactly still.
TEST(SimScenario, MavAttitudeSweepsTiltRollAndPitch) {
  for (const double sweep : {0.0, 20.0}) {
    auto source = makeSource("{scenario: mav, start_heading_deg: 0, mav: {attitude_sweep_deg: " + std::to_string(sweep) + "}}", {});
    const Trajectory& traj = source->scenario().trajectory;
    const Eigen::Matrix3d R_v_b = Eigen::Vector3d(1, -1, -1).asDiagonal();
    double roll_max = 0.0, pitch_max = 0.0, roll_ss = 0.0, pitch_ss = 0.0;
    int n = 0;
    for (double t = 15.0; t <= 130.0; t += 0.05, ++n) {
      const Eigen::Vector3d ypr = so3::yawPitchRoll(traj.at(t).R_w_b * R_v_b.transpose()) * 180.0 / M_PI;
      pitch_max = std::max(pitch_max, std::fabs(ypr[1]));
      roll_max = std::max(roll_max, std::fabs(ypr[2]));
      pitch_ss += ypr[1] * ypr[1];
      roll_ss += ypr[2] * ypr[2];
    }
    if (sweep == 0.0) {
      EXPECT_LT(std::max(roll_max, pitch_max), 6.0);
    } else {
      EXPECT_GT(roll_max, 20.0);
      EXPECT_GT(pitch_max, 20.0);
      EXPECT_LT(std::max(roll_max, pitch_max), 30.0);
      EXPECT_GT(std::sqrt(roll_ss / n), 12.0) << "sustained, not a moment";
      EXPECT_GT(std::sqrt(pitch_ss / n), 12.0);
    }
    EXPECT_EQ((traj.at(0.0).p_w_b - traj.at(2.9).p_w_b).norm(), 0.0);
    EXPECT_EQ(traj.at(2.9).omega_b.norm(), 0.0);
  }
}

TEST(SimCamera, ObservationsAtTruthReprojectOntoLandmarks) {
  auto source = makeSource("{scenario: urban, duration_s: 40, noise: false}", {{"cam0", "camera"}});
  auto* gen = dynamic_cast<CameraGenerator*>(source->generator(0));
  ASSERT_NE(gen, nullptr);
  const CameraSetup setup;
  const auto& world = source->scenario().world;
  size_t frames = 0, features = 0;
  double worst = 0.0;
  std::map<std::uint64_t, std::uint32_t> track_landmark;
  Measurement m;
  while (source->next(m)) {
    const auto& f = std::get<FeatureFrame>(m.data);
    const auto& ids = gen->lastLandmarkIds();
    ASSERT_EQ(ids.size(), f.features.size());
    const Pose T_w_c = source->scenario().trajectory.poseAt(rel(*source, f.stamp)) * setup.T_b_c;
    for (size_t i = 0; i < ids.size(); ++i) {
      Eigen::Vector2d uv;
      ASSERT_TRUE(projectRadtan(setup, T_w_c.inverse() * world.landmarks[ids[i]].p_w, uv));
      worst = std::max(worst, (uv - f.features[i].uv).norm());
      auto [it, inserted] = track_landmark.emplace(f.features[i].id, ids[i]);
      EXPECT_EQ(it->second, ids[i]) << "a track id always follows one landmark";
      EXPECT_GE(f.features[i].uv.x(), 0);
      EXPECT_LE(f.features[i].uv.x(), f.width - 1);
    }
    ++frames;
    features += f.features.size();
  }
  EXPECT_EQ(frames, 401u);
  EXPECT_GT(features / frames, 50u);
  EXPECT_LT(worst, 1e-6);
  // Tracks end: there are many more track ids than features in one frame.
  EXPECT_GT(track_landmark.size(), 3 * features / frames);
}

TEST(SimCamera, DarknessEmptiesFramesAndTimeOffsetShiftsStamps) {
  auto source = makeSource(
      "{scenario: urban, duration_s: 6, noise: false, camera: {darkness: [[2.0, 3.0]]}, truth: {cam0: {dt_s: 0.02}}}",
      {{"cam0", "camera"}});
  for (const auto& m : drain(*source)) {
    const auto& f = std::get<FeatureFrame>(m.data);
    const double t_true = rel(*source, f.stamp) + 0.02;
    if (t_true >= 2.0 && t_true <= 3.0) {
      EXPECT_TRUE(f.features.empty());
    }
    if (t_true > 3.7) {
      EXPECT_FALSE(f.features.empty());
    }
    EXPECT_GE(t_true, 0.0);
  }
}

TEST(SimLidar, DeskewedPointsLieOnWorldSurfaces) {
  for (const std::string scenario : {"urban", "mav"}) {
    const double duration = scenario == "urban" ? 32.0 : 12.0;
    auto source = makeSource("{scenario: " + scenario + ", duration_s: " + std::to_string(duration) +
                                 ", noise: false, truth: {lidar0: {dt_s: -0.013}}}",
                             {{"lidar0", "lidar"}});
    const LidarSetup setup;
    const auto& traj = source->scenario().trajectory;
    double worst = 0.0;
    size_t points = 0;
    Measurement m;
    int sweep = 0;
    while (source->next(m)) {
      const auto& c = std::get<PointCloud>(m.data);
      if (++sweep % 10 != 0) continue;
      for (size_t i = 0; i < c.points.size(); i += 7) {
        const auto& p = c.points[i];
        const double t = rel(*source, c.stamp) + static_cast<double>(p.time_offset_s) - 0.013;
        const Eigen::Vector3d p_w = traj.poseAt(t) * (setup.T_b_l * Eigen::Vector3d(p.x, p.y, p.z));
        worst = std::max(worst, source->scenario().world.distanceToSurface(p_w));
        ++points;
      }
    }
    EXPECT_GT(points, 10000u) << scenario;
    EXPECT_LT(worst, 1e-3) << scenario;
  }
}

TEST(SimGnss, FixAtTruthMinusLeverArmLiesOnTrajectory) {
  auto source = makeSource("{scenario: urban, duration_s: 60, noise: false, truth: {gnss0: {dt_s: 0.05}}}",
                           {{"gnss0", "gnss"}});
  GeographicLib::LocalCartesian enu(30.528, 114.356, 20.0);
  size_t n = 0;
  for (const auto& m : drain(*source)) {
    const auto& f = std::get<GnssFix>(m.data);
    Eigen::Vector3d p;
    enu.Forward(f.lat_deg, f.lon_deg, f.h_m, p.x(), p.y(), p.z());
    const double t_true = rel(*source, f.stamp) + 0.05;
    const Pose T = source->scenario().trajectory.poseAt(t_true);
    EXPECT_LT((p - T.q * Eigen::Vector3d(0, -0.07, -0.365) - T.p).norm(), 1e-6);
    EXPECT_NEAR(std::fmod(rel(*source, f.stamp), 1.0), 0.37, 1e-9) << "fixes are not aligned with frames";
    EXPECT_NEAR(f.cov_enu(0, 0), 0.05 * 0.05, 1e-15);
    EXPECT_NEAR(f.cov_enu(2, 2), 0.10 * 0.10, 1e-15);
    ++n;
  }
  EXPECT_EQ(n, 60u);
}

// gnss.noise_frame: route draws the horizontal noise (and the outliers' azimuths) in the route's
// frame: at any start heading the fix errors are those at 0 deg turned by the heading; in enu
// (the default) they are the same draws in ENU, whatever the heading.
TEST(SimGnss, RouteNoiseFrameTurnsTheDrawsWithTheStartHeading) {
  auto errors = [](double heading_deg, const std::string& frame) {
    auto source = makeSource("{scenario: urban, duration_s: 120, start_heading_deg: " + std::to_string(heading_deg) +
                                 ", gnss: {noise_frame: " + frame + "}, truth: {gnss0: {rate_hz: 10}}}",
                             {{"gnss0", "gnss"}});
    GeographicLib::LocalCartesian enu(30.528, 114.356, 20.0);
    std::vector<Eigen::Vector3d> out;
    for (const auto& m : drain(*source)) {
      const auto& f = std::get<GnssFix>(m.data);
      Eigen::Vector3d p;
      enu.Forward(f.lat_deg, f.lon_deg, f.h_m, p.x(), p.y(), p.z());
      const Pose T = source->scenario().trajectory.poseAt(rel(*source, f.stamp));
      out.push_back(p - T.q * Eigen::Vector3d(0, -0.07, -0.365) - T.p);
    }
    return out;
  };
  const auto level = errors(0.0, "enu");
  ASSERT_GT(level.size(), 1000u);
  const auto turned = errors(90.0, "route");
  const auto enu_turned = errors(90.0, "enu");
  ASSERT_EQ(turned.size(), level.size());
  ASSERT_EQ(enu_turned.size(), level.size());
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double route_worst = 0.0, enu_worst = 0.0, turned_apart = 0.0;
  int outliers = 0;
  for (std::size_t i = 0; i < level.size(); ++i) {
    if (level[i].norm() > 1.0) ++outliers;  // a multipath outlier (2-20 m), turned as well
    route_worst = std::max(route_worst, (turned[i] - Rz * level[i]).norm());
    enu_worst = std::max(enu_worst, (enu_turned[i] - level[i]).norm());
    turned_apart = std::max(turned_apart, (turned[i] - level[i]).norm());
  }
  EXPECT_GT(outliers, 0);
  EXPECT_LT(route_worst, 1e-6);
  EXPECT_LT(enu_worst, 1e-6);
  EXPECT_GT(turned_apart, 0.05) << "the route frame must turn the draws";
}

TEST(SimGnss, MultipathOutlierShareIsAboutOnePercent) {
  auto source = makeSource("{scenario: urban, duration_s: 1200, truth: {gnss0: {rate_hz: 10}}, gnss: {outages: [[100, 130]]}}",
                           {{"gnss0", "gnss"}});
  const auto all = drain(*source);
  auto* gen = dynamic_cast<GnssGenerator*>(source->generator(0));
  (void)gen;  // the generator is released at the end of its stream; count via writeExtras
  const auto dir = std::filesystem::temp_directory_path() / "vilog_sim_outliers";
  source->writeExtras(dir.string());
  std::ifstream csv(dir / "gnss_outliers.csv");
  std::string line;
  size_t outliers = 0;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#') continue;
    ++outliers;
    double e, n, u;
    ASSERT_EQ(std::sscanf(line.c_str() + line.rfind(',', line.rfind(',', line.rfind(',') - 1) - 1) + 1,
                          "%lf,%lf,%lf", &e, &n, &u), 3);
    const double mag = std::sqrt(e * e + n * n + u * u);
    EXPECT_GE(mag, 2.0 - 1e-6);
    EXPECT_LE(mag, 20.0 + 1e-6);
  }
  // Fixes at k / 10 + 0.37 s up to 1200 s: 11997, less a 30 s outage at 10 Hz.
  EXPECT_EQ(all.size(), 11997u - 300u);
  const double share = static_cast<double>(outliers) / all.size();
  EXPECT_GT(share, 0.007);
  EXPECT_LT(share, 0.013);
  EXPECT_TRUE(std::filesystem::exists(dir / "truth.yaml"));
}

TEST(SimSource, MergedStreamIsOrderedAndTiesFollowSensorOrder) {
  auto source = makeSource("{scenario: urban, duration_s: 3, lidar: {columns: 64}}",
                           {{"gnss0", "gnss"}, {"lidar0", "lidar"}, {"imu0", "imu"}, {"cam0", "camera"}});
  const std::map<std::string, int> order{{"gnss0", 0}, {"lidar0", 1}, {"imu0", 2}, {"cam0", 3}};
  const auto all = drain(*source);
  std::map<std::string, int> count;
  for (size_t i = 0; i < all.size(); ++i) {
    ++count[all[i].sensor];
    if (i == 0) continue;
    const Timestamp a = stampOf(all[i - 1].data), b = stampOf(all[i].data);
    ASSERT_LE(a, b);
    if (a == b) {
      EXPECT_LT(order.at(all[i - 1].sensor), order.at(all[i].sensor));
    }
  }
  EXPECT_EQ(count["imu0"], 601);
  EXPECT_EQ(count["cam0"], 31);
  EXPECT_EQ(count["lidar0"], 30);  // sweeps k = 0..29: each must end inside the 3 s
  EXPECT_EQ(count["gnss0"], 3);
}

TEST(SimSource, RejectsSensorItCannotSimulate) {
  SimSource source;
  source.configure(YAML::Load("{}"), PluginContext{"source", "source", "", nullptr});
  SourceContext context;
  context.sensors.push_back(SensorRequest{"radar0", "radar", "", YAML::Node()});
  try {
    source.open(context);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "sensors.radar0.plugin");
  }
}

// What a sensor is comes from source.truth.<name>, never from the sensor's node (the
// estimator's guess): a node that says 50 Hz and other intrinsics changes nothing.
TEST(SimSource, TruthNotTheSensorNodeSetsRatesAndIntrinsics) {
  SimSource source;
  source.configure(YAML::Load("{scenario: urban, duration_s: 2, truth: {imu0: {rate_hz: 100}, "
                              "cam0: {rate_hz: 5, intrinsics: {fx: 500, fy: 500, cx: 320, cy: 240, "
                              "width: 640, height: 480, distortion: [0, 0, 0, 0]}}}}"),
                   PluginContext{"source", "source", "", nullptr});
  SourceContext context;
  context.sensors.push_back(SensorRequest{"imu0", "imu", "", YAML::Load("{rate_hz: 50}")});
  context.sensors.push_back(SensorRequest{
      "cam0", "camera", "", YAML::Load("{rate_hz: 50, intrinsics: {width: 1600, height: 1200}}")});
  source.open(context);
  std::map<std::string, int> count;
  Measurement m;
  while (source.next(m)) {
    ++count[m.sensor];
    if (m.sensor == "cam0") {
      EXPECT_EQ(std::get<FeatureFrame>(m.data).width, 640);
      EXPECT_EQ(std::get<FeatureFrame>(m.data).height, 480);
    }
  }
  EXPECT_EQ(count["imu0"], 201);
  EXPECT_EQ(count["cam0"], 11);
}

TEST(SimSource, TruthKeyOfAnotherKindOfSensorIsAnError) {
  for (const auto& [truth, key] : std::vector<std::pair<std::string, std::string>>{
           {"{lidar0: {T_b_c: {p: [0, 0, 0]}}}", "source.truth.lidar0.T_b_c"},
           {"{imu0: {dt_s: 0.01}}", "source.truth.imu0.dt_s"},
           {"{gnss0: {intrinsics: {fx: 1}}}", "source.truth.gnss0.intrinsics"}}) {
    SimSource source;
    source.configure(YAML::Load("{duration_s: 2, truth: " + truth + "}"),
                     PluginContext{"source", "source", "", nullptr});
    SourceContext context;
    for (const char* name : {"imu0", "lidar0", "gnss0"}) {
      context.sensors.push_back(SensorRequest{name, std::string(name).substr(0, std::string(name).size() - 1), "", YAML::Node()});
    }
    try {
      source.open(context);
      ADD_FAILURE() << "expected a ConfigError for " << key;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.keyPath(), key);
    }
  }
}

std::string streamBytes(const std::string& params, const Sensors& sensors, const std::string& only = "") {
  auto source = makeSource(params, sensors);
  std::string bytes;
  Measurement m;
  while (source->next(m)) {
    if (only.empty() || m.sensor == only) test::appendBytes(m, bytes);
  }
  return bytes;
}

TEST(SimSource, RemovingSensorLeavesOtherStreamsUnchanged) {
  const std::string params = "{scenario: urban, duration_s: 8, lidar: {columns: 128}}";
  const Sensors all{{"imu0", "imu"}, {"cam0", "camera"}, {"lidar0", "lidar"}, {"gnss0", "gnss"}};
  for (const std::string keep : {"imu0", "cam0", "gnss0"}) {
    Sensors fewer;
    for (const auto& s : all) if (s.first != "lidar0" && (s.first == keep || s.first == "imu0")) fewer.push_back(s);
    EXPECT_EQ(streamBytes(params, all, keep), streamBytes(params, fewer, keep)) << keep;
  }
  EXPECT_EQ(streamBytes(params, all, "lidar0"), streamBytes(params, {{"lidar0", "lidar"}}, "lidar0"));
}

std::string sha256OfRun(const std::string& file, const std::string& seed) {
  const std::string cmd = std::string(SIM_STREAM_DUMP) + " " + file + " " + seed + " 12";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  FILE* pipe = popen(("sha256sum " + file).c_str(), "r");
  char buf[128] = {0};
  EXPECT_NE(fgets(buf, sizeof(buf), pipe), nullptr);
  pclose(pipe);
  return std::string(buf).substr(0, 64);
}

TEST(SimSource, SameSeedSameBytesFromTwoProcessesDifferentSeedDifferentData) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string a = sha256OfRun((dir / "vilog_sim_a.bin").string(), "7");
  const std::string b = sha256OfRun((dir / "vilog_sim_b.bin").string(), "7");
  const std::string c = sha256OfRun((dir / "vilog_sim_c.bin").string(), "8");
  EXPECT_EQ(a.size(), 64u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_GT(std::filesystem::file_size(dir / "vilog_sim_a.bin"), 100000u);
}

TEST(SimRayCaster, IndexAgreesWithBruteForceOnRandomRays) {
  auto source = makeSource("{scenario: urban, duration_s: 60}", {});
  const auto& caster = source->caster();
  RandomStream rng(3, "rays");
  const Eigen::Vector4d b = source->scenario().world.boundsXY();
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d o(rng.uniform(b[0], b[2]), rng.uniform(b[1], b[3]), rng.uniform(0.2, 40.0));
    const Eigen::Vector3d d = rng.normal3().normalized();
    RayHit h1, h2;
    const bool a = caster.cast(o, d, 150.0, h1);
    const bool c = caster.castBruteForce(o, d, 150.0, h2);
    ASSERT_EQ(a, c) << i;
    if (a) {
      ASSERT_NEAR(h1.t, h2.t, 1e-9) << i;
      EXPECT_EQ(h1.kind, h2.kind);
      ++hits;
    }
  }
  EXPECT_GT(hits, 10000);
}

TEST(SimScenario, UrbanFollowsStreet00AndStartsStatic) {
  auto source = makeSource("{scenario: urban}", {});
  const auto& s = source->scenario();
  EXPECT_NEAR(s.duration_s, 1200.0, 1e-9);
  EXPECT_GT(s.length_m, 1400.0);
  EXPECT_LT(s.length_m, 1700.0);
  const auto x0 = s.trajectory.at(0.0), x2 = s.trajectory.at(2.5);
  EXPECT_EQ((x0.p_w_b - x2.p_w_b).norm(), 0.0);
  EXPECT_EQ(x2.v_w_b.norm(), 0.0);
  double vmax = 0;
  for (double t = 0; t < 1200; t += 0.5) vmax = std::max(vmax, s.trajectory.at(t).v_w_b.norm());
  EXPECT_GT(vmax, 1.5);
  EXPECT_LT(vmax, 2.3);
  // Body front-right-down: level with heading ψ, R_w_b = Rz(ψ) diag(1, −1, −1).
  const Eigen::Matrix3d R = x0.R_w_b;
  EXPECT_NEAR((R * Eigen::Vector3d::UnitZ()).z(), -1.0, 1e-3);
}

// start_heading_deg turns the world and the trajectory together about the start: what the
// sensors see in their own frames (IMU, camera features, LiDAR points) does not change, the
// ground truth turns about the start, which keeps its position.
TEST(SimScenario, StartHeadingTurnsWorldAndTrajectoryTogether) {
  for (const std::string scenario : {"urban", "mav"}) {
    const double duration = scenario == "urban" ? 36.0 : 12.0;
    const Sensors sensors{{"imu0", "imu"}, {"cam0", "camera"}, {"lidar0", "lidar"}};
    auto make = [&](double heading) {
      return makeSource("{scenario: " + scenario + ", duration_s: " + std::to_string(duration) +
                            ", noise: false, lidar: {columns: 256}, start_heading_deg: " +
                            std::to_string(heading) + "}",
                        sensors);
    };
    auto level = make(0.0);
    const auto reference = drain(*level);
    for (const double heading : {37.0, 180.0, -100.0}) {
      auto turned = make(heading);
      const auto data = drain(*turned);
      ASSERT_EQ(data.size(), reference.size()) << scenario << " " << heading;
      const Pose start = turned->scenario().trajectory.poseAt(0.0);
      const Eigen::Vector3d forward = start.q * Eigen::Vector3d::UnitX();
      EXPECT_NEAR(std::remainder(std::atan2(forward.y(), forward.x()) - heading * M_PI / 180.0, 2 * M_PI), 0.0, 1e-12);
      EXPECT_LT((start.p - level->scenario().trajectory.poseAt(0.0).p).norm(), 1e-12);
      const Eigen::Matrix3d Rz = Eigen::AngleAxisd(heading * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      for (double t = 0.0; t < duration; t += 0.5) {
        const Pose a = level->scenario().trajectory.poseAt(t), b = turned->scenario().trajectory.poseAt(t);
        EXPECT_LT((b.p - start.p - Rz * (a.p - start.p)).norm(), 1e-9);
        EXPECT_LT(Eigen::AngleAxisd(b.q.toRotationMatrix().transpose() * Rz * a.q.toRotationMatrix()).angle(), 1e-9);
      }
      double imu = 0.0, pixels = 0.0, points = 0.0;
      std::size_t lidar_points = 0, moved_points = 0;
      for (std::size_t i = 0; i < data.size(); ++i) {
        ASSERT_EQ(data[i].sensor, reference[i].sensor);
        ASSERT_EQ(stampOf(data[i].data), stampOf(reference[i].data));
        if (const auto* x = std::get_if<ImuSample>(&data[i].data)) {
          const auto& y = std::get<ImuSample>(reference[i].data);
          imu = std::max({imu, (x->gyro_b - y.gyro_b).norm(), (x->accel_b - y.accel_b).norm()});
        } else if (const auto* f = std::get_if<FeatureFrame>(&data[i].data)) {
          const auto& g = std::get<FeatureFrame>(reference[i].data);
          ASSERT_EQ(f->features.size(), g.features.size());
          for (std::size_t k = 0; k < f->features.size(); ++k) {
            ASSERT_EQ(f->features[k].id, g.features[k].id);
            pixels = std::max(pixels, (f->features[k].uv - g.features[k].uv).norm());
          }
        } else {
          const auto& c = std::get<PointCloud>(data[i].data);
          const auto& d = std::get<PointCloud>(reference[i].data);
          ASSERT_EQ(c.points.size(), d.points.size());
          for (std::size_t k = 0; k < c.points.size(); ++k) {
            const double e = Eigen::Vector3d(c.points[k].x - d.points[k].x, c.points[k].y - d.points[k].y,
                                             c.points[k].z - d.points[k].z).norm();
            points = std::max(points, e);
            moved_points += e > 1e-4;
            ++lidar_points;
          }
        }
      }
      EXPECT_LT(imu, 1e-9) << scenario << " " << heading;
      EXPECT_LT(pixels, 1e-6) << scenario << " " << heading;
      EXPECT_GT(lidar_points, 100000u);
      EXPECT_EQ(moved_points, 0u) << scenario << " " << heading << ": worst " << points << " m";
    }
  }
}

TEST(SimScenario, FileTrajectoryFromTumAndEuroc) {
  const std::string data = VILOG_SHARED_DATA_DIR;
  auto tum = makeSource("{scenario: file, trajectory_format: tum, trajectory_file: " + data +
                            "/urbannav_hk/gt_slam_UrbanNav-HK-TST-20210517.tum, duration_s: 100}",
                        {{"imu0", "imu"}, {"gnss0", "gnss"}});
  EXPECT_NEAR(tum->scenario().duration_s, 99.0, 1.01);
  EXPECT_GT(drain(*tum).size(), 19000u);
  auto euroc = makeSource("{scenario: file, trajectory_format: euroc, trajectory_file: " + data +
                              "/euroc_mav/MH_04_difficult_groundtruth.csv, duration_s: 20}",
                          {{"imu0", "imu"}});
  EXPECT_GT(euroc->scenario().length_m, 1.0);
}

}  // namespace
}  // namespace vilog::sim
