#include "sim_source.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>

#include "camera_generator.h"
#include "fault_setup.h"
#include "file_scenario.h"
#include "image_generator.h"
#include "imu_generator.h"
#include "lidar_generator.h"
#include "mav_scenario.h"
#include "urban_scenario.h"
#include "vilog/errors.h"
#include "vilog/pose_parameter.h"
#include "yaml_read.h"

namespace vilog::sim {
namespace {

std::string resolvePath(const std::string& dir, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || dir.empty()) return path;
  return (std::filesystem::path(dir) / path).string();
}

// The keys source.truth.<name> may hold for a sensor of each kind: a camera's T_b_c on a LiDAR
// would be ignored silently, so it is an error.
void checkTruthKeys(const YAML::Node& truth, const std::string& kind, const std::string& path) {
  if (!truth || !truth.IsMap()) return;
  const std::vector<std::string> allowed =
      kind == "imu"      ? std::vector<std::string>{"rate_hz"}
      : kind == "camera" ? std::vector<std::string>{"rate_hz", "intrinsics", "T_b_c", "dt_s", "output"}
      : kind == "lidar"  ? std::vector<std::string>{"rate_hz", "T_b_l", "dt_s"}
                         : std::vector<std::string>{"rate_hz", "lever_arm", "dt_s"};
  for (YAML::const_iterator it = truth.begin(); it != truth.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw ConfigError(path + "." + key, "a key of a " + kind + " sensor's truth (" + list + ")");
  }
}

// Turns the scenario's world and trajectory together about the vertical through the start
// position so that the body's forward (x) axis points `heading` (rad from east towards north)
// at the start. The start keeps its position, so its geodetic position and source.origin stay.
void turnToStartHeading(Scenario& scenario, double heading) {
  const Pose start = scenario.trajectory.poseAt(scenario.trajectory.startTime());
  const Eigen::Vector3d forward = start.q * Eigen::Vector3d::UnitX();
  const double angle = std::remainder(heading - std::atan2(forward.y(), forward.x()), 2.0 * M_PI);
  if (angle == 0.0) return;
  const Eigen::Vector2d pivot = start.p.head<2>();
  scenario.trajectory = scenario.trajectory.rotatedAbout(pivot, angle);
  scenario.world.rotateAbout(pivot, angle);
  // The corridor's centreline turns with its walls (its times stay: the drive is the same).
  if (scenario.corridor.present) {
    const Eigen::Rotation2Dd R(angle);
    scenario.corridor.a = pivot + R * (scenario.corridor.a - pivot);
    scenario.corridor.b = pivot + R * (scenario.corridor.b - pivot);
  }
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

SimSource::SimSource() = default;
SimSource::~SimSource() = default;

void SimSource::configure(const YAML::Node& params, const PluginContext& context) {
  params_ = YAML::Clone(params ? params : YAML::Node(YAML::NodeType::Map));
  config_dir_ = context.config_dir;
  const std::string path = context.config_path.empty() ? "source" : context.config_path;
  scenario_name_ = readOr<std::string>(params_, "scenario", "urban", path);
  if (scenario_name_ != "urban" && scenario_name_ != "mav" && scenario_name_ != "file") {
    throw ConfigError(path + ".scenario", "one of urban, mav, file");
  }
  if (scenario_name_ == "file" && readOr<std::string>(params_, "trajectory_file", "", path).empty()) {
    throw ConfigError(path + ".trajectory_file", "a trajectory file for scenario file");
  }
  seed_ = readOr<std::uint64_t>(params_, "seed", 1, path);
  duration_s_ = readOr<double>(params_, "duration_s", 0.0, path);
  if (!(duration_s_ >= 0.0)) throw ConfigError(path + ".duration_s", "a duration >= 0 s");
  if (!(readOr<double>(params_, "speed_scale", 1.0, path) > 0.0)) throw ConfigError(path + ".speed_scale", "a factor > 0");
  start_ns_ = fromSeconds(readOr<double>(params_, "start_time_s", 1700000000.0, path));
  noise_ = readOr<bool>(params_, "noise", true, path);
  skip_s_ = readOr<double>(params_, "start_s", 0.0, path);
  if (!(skip_s_ >= 0.0)) throw ConfigError(path + ".start_s", "a time >= 0 s");
  if (duration_s_ > 0.0 && skip_s_ >= duration_s_) {
    throw ConfigError(path + ".start_s", "a time before the end of the data (duration_s " + numberText(duration_s_) + " s)");
  }
  begin_ns_ = start_ns_ + fromSeconds(skip_s_);
  const YAML::Node o = child(params_, "origin");
  origin_.lat_deg = readOr<double>(o, "lat_deg", origin_.lat_deg, path + ".origin");
  origin_.lon_deg = readOr<double>(o, "lon_deg", origin_.lon_deg, path + ".origin");
  origin_.h_m = readOr<double>(o, "h_m", origin_.h_m, path + ".origin");
}

void SimSource::buildScenario(const std::string& config_dir) {
  const std::string path = "source";
  if (scenario_name_ == "urban") {
    UrbanOptions options;
    options.duration_s = duration_s_ > 0 ? duration_s_ : 1200.0;
    options.speed_scale = readOr<double>(params_, "speed_scale", 1.0, path);
    options.corridor = readOr<bool>(params_, "corridor", false, path);
    const std::string profile = readOr<std::string>(params_, "speed_profile", "", path);
    options.speed = profile.empty() ? parseSpeedProfile(builtinSpeedProfileText(), "built-in street00 profile")
                                    : parseSpeedProfile(readFile(resolvePath(config_dir, profile)), profile);
    scenario_ = std::make_unique<Scenario>(makeUrbanScenario(options, seed_));
  } else if (readOr<bool>(params_, "corridor", false, path)) {
    throw ConfigError(path + ".corridor", "false: the corridor is part of the urban scenario");
  } else if (scenario_name_ == "mav") {
    const double sweep_deg = readOr<double>(child(params_, "mav"), "attitude_sweep_deg", 0.0, path + ".mav");
    scenario_ = std::make_unique<Scenario>(
        makeMavScenario(duration_s_ > 0 ? duration_s_ : 150.0, seed_, sweep_deg * M_PI / 180.0));
  } else {
    scenario_ = std::make_unique<Scenario>(
        makeFileScenario(resolvePath(config_dir, readOr<std::string>(params_, "trajectory_file", "", path)),
                         readOr<std::string>(params_, "trajectory_format", "tum", path), duration_s_, seed_));
  }
  if (scenario_name_ != "file") {
    turnToStartHeading(*scenario_, readOr<double>(params_, "start_heading_deg", kDefaultStartHeadingDeg, path) * M_PI / 180.0);
  }
  caster_ = std::make_unique<RayCaster>(scenario_->world);
}

void SimSource::open(const SourceContext& context) {
  if (!params_) configure(YAML::Node(YAML::NodeType::Map), PluginContext{"source", "source", context.config_dir, context.log});
  // Check the sensors before any work.
  for (const auto& s : context.sensors) {
    if (s.plugin != "imu" && s.plugin != "camera" && s.plugin != "lidar" && s.plugin != "gnss") {
      throw ConfigError("sensors." + s.name + ".plugin",
                        "a sensor the sim source can simulate (imu, camera, lidar, gnss), not '" + s.plugin + "'");
    }
  }
  buildScenario(context.config_dir.empty() ? config_dir_ : context.config_dir);
  const double duration = scenario_->duration_s;
  if (skip_s_ >= duration) {
    throw ConfigError("source.start_s", "a time before the end of the scenario (" + numberText(duration) + " s)");
  }
  const YAML::Node truth = child(params_, "truth");
  const YAML::Node faults = child(params_, "faults");
  const CameraFaults camera_faults = readCameraFaults(child(faults, "camera"), "source.faults.camera");
  const LidarFaults lidar_faults = readLidarFaults(child(faults, "lidar"), "source.faults.lidar");
  streams_.clear();
  for (const auto& s : context.sensors) {
    const YAML::Node t = child(truth, s.name);
    const std::string tpath = "source.truth." + s.name;
    checkTruthKeys(t, s.plugin, tpath);
    Stream stream;
    stream.sensor = s.name;
    if (s.plugin == "imu") {
      const YAML::Node m = child(params_, "imu");
      ImuSetup x;
      x.name = s.name;
      x.rate_hz = readOr<double>(t, "rate_hz", x.rate_hz, tpath);
      x.gyro_noise_density = readOr<double>(m, "gyro_noise_density", x.gyro_noise_density, "source.imu");
      x.accel_noise_density = readOr<double>(m, "accel_noise_density", x.accel_noise_density, "source.imu");
      x.gyro_bias_rw = readOr<double>(m, "gyro_bias_rw", x.gyro_bias_rw, "source.imu");
      x.accel_bias_rw = readOr<double>(m, "accel_bias_rw", x.accel_bias_rw, "source.imu");
      x.gyro_bias_sigma = readOr<double>(m, "gyro_bias_sigma", x.gyro_bias_sigma, "source.imu");
      x.accel_bias_sigma = readOr<double>(m, "accel_bias_sigma", x.accel_bias_sigma, "source.imu");
      x.loss = readIntervals(m, "loss", "source.imu");
      x.noise = noise_;
      imus_.push_back(x);
      stream.make = [this, x, duration] {
        return std::make_unique<ImuGenerator>(x, scenario_->trajectory, duration, start_ns_, seed_);
      };
    } else if (s.plugin == "camera") {
      const YAML::Node m = child(params_, "camera");
      CameraSetup x;
      x.name = s.name;
      x.rate_hz = readOr<double>(t, "rate_hz", x.rate_hz, tpath);
      const YAML::Node in = child(t, "intrinsics");
      if (in) {
        const std::string ip = tpath + ".intrinsics";
        x.fx = readOr<double>(in, "fx", x.fx, ip);
        x.fy = readOr<double>(in, "fy", x.fy, ip);
        x.cx = readOr<double>(in, "cx", x.cx, ip);
        x.cy = readOr<double>(in, "cy", x.cy, ip);
        x.width = readOr<int>(in, "width", x.width, ip);
        x.height = readOr<int>(in, "height", x.height, ip);
        const auto d = readOr<std::vector<double>>(in, "distortion", {x.k1, x.k2, x.p1, x.p2, x.k3}, ip);
        if (d.size() != 4 && d.size() != 5) {
          throw ConfigError(ip + ".distortion", "radial-tangential k1, k2, p1, p2[, k3] (4 or 5 numbers)");
        }
        x.k1 = d[0];
        x.k2 = d[1];
        x.p1 = d[2];
        x.p2 = d[3];
        x.k3 = d.size() == 5 ? d[4] : 0.0;
      }
      x.pixel_noise_px = readOr<double>(m, "pixel_noise_px", x.pixel_noise_px, "source.camera");
      x.min_range_m = readOr<double>(m, "min_range_m", x.min_range_m, "source.camera");
      x.max_range_m = readOr<double>(m, "max_range_m", x.max_range_m, "source.camera");
      x.max_features = readOr<int>(m, "max_features", x.max_features, "source.camera");
      x.mean_track_length = readOr<double>(m, "mean_track_length", x.mean_track_length, "source.camera");
      x.min_distance_px = readOr<double>(m, "min_distance_px", x.min_distance_px, "source.camera");
      x.darkness = readIntervals(m, "darkness", "source.camera");
      x.loss = readIntervals(m, "loss", "source.camera");
      if (child(t, "T_b_c")) x.T_b_c = readPoseParameter(child(t, "T_b_c"), tpath + ".T_b_c");
      x.dt_s = readOr<double>(t, "dt_s", 0.0, tpath);
      x.noise = noise_;
      // The kind's mode (source.camera.output), or this camera's own (source.truth.<name>.output).
      const bool own_output = static_cast<bool>(child(t, "output"));
      const std::string output = own_output ? readOr<std::string>(t, "output", "features", tpath)
                                            : readOr<std::string>(m, "output", "features", "source.camera");
      if (output != "features" && output != "images") {
        throw ConfigError(own_output ? tpath + ".output" : std::string("source.camera.output"),
                          "features or images, not '" + output + "'");
      }
      x.output = output == "images" ? CameraOutput::kImages : CameraOutput::kFeatures;
      x.exposure_noise = readOr<double>(m, "exposure_noise", x.exposure_noise, "source.camera");
      x.render_threads = readOr<int>(m, "render_threads", x.render_threads, "source.camera");
      x.supersampling = readOr<int>(m, "supersampling", x.supersampling, "source.camera");
      if (!(x.exposure_noise >= 0.0 && x.exposure_noise <= 100.0)) {
        throw ConfigError("source.camera.exposure_noise", "a noise σ in [0, 100] grey levels");
      }
      if (x.render_threads < 1 || x.render_threads > 64) throw ConfigError("source.camera.render_threads", "1 to 64 threads");
      if (x.supersampling < 1 || x.supersampling > 16) throw ConfigError("source.camera.supersampling", "1 to 16 samples a side");
      cameras_.push_back(x);
      if (x.output == CameraOutput::kImages) {
        if (!patches_) patches_ = std::make_shared<LandmarkPatches>(scenario_->world);
        stream.images = true;
        auto make = [this, x, duration, camera_faults](bool render) {
          return std::make_unique<ImageGenerator>(x, scenario_->trajectory, scenario_->world, *caster_, patches_, duration,
                                                  start_ns_, begin_ns_, seed_, camera_faults, render);
        };
        stream.make = [make] { return make(true); };
        stream.make_schedule = [make] { return make(false); };
      } else {
        stream.make = [this, x, duration, camera_faults] {
          return std::make_unique<CameraGenerator>(x, scenario_->trajectory, scenario_->world, *caster_, duration,
                                                   start_ns_, seed_, camera_faults);
        };
      }
    } else if (s.plugin == "lidar") {
      const YAML::Node m = child(params_, "lidar");
      LidarSetup x;
      x.name = s.name;
      x.rate_hz = readOr<double>(t, "rate_hz", x.rate_hz, tpath);
      x.beams = readOr<int>(m, "beams", x.beams, "source.lidar");
      x.columns = readOr<int>(m, "columns", x.columns, "source.lidar");
      x.fov_up_deg = readOr<double>(m, "fov_up_deg", x.fov_up_deg, "source.lidar");
      x.fov_down_deg = readOr<double>(m, "fov_down_deg", x.fov_down_deg, "source.lidar");
      x.min_range_m = readOr<double>(m, "min_range_m", x.min_range_m, "source.lidar");
      x.max_range_m = readOr<double>(m, "max_range_m", x.max_range_m, "source.lidar");
      x.range_noise_m = readOr<double>(m, "range_noise_m", x.range_noise_m, "source.lidar");
      x.loss = readIntervals(m, "loss", "source.lidar");
      if (child(t, "T_b_l")) x.T_b_l = readPoseParameter(child(t, "T_b_l"), tpath + ".T_b_l");
      x.dt_s = readOr<double>(t, "dt_s", 0.0, tpath);
      x.noise = noise_;
      lidars_.push_back(x);
      stream.make = [this, x, duration, lidar_faults] {
        return std::make_unique<LidarGenerator>(x, scenario_->trajectory, *caster_, duration, start_ns_, seed_,
                                                lidar_faults, scenario_->world.ground_z);
      };
    } else {
      const YAML::Node m = child(params_, "gnss");
      GnssSetup x;
      x.name = s.name;
      x.rate_hz = readOr<double>(t, "rate_hz", x.rate_hz, tpath);
      x.phase_s = readOr<double>(m, "phase_s", x.phase_s, "source.gnss");
      x.sigma_en_m = readOr<double>(m, "sigma_en_m", x.sigma_en_m, "source.gnss");
      x.sigma_u_m = readOr<double>(m, "sigma_u_m", x.sigma_u_m, "source.gnss");
      x.outlier_rate = readOr<double>(m, "outlier_rate", x.outlier_rate, "source.gnss");
      x.outlier_min_m = readOr<double>(m, "outlier_min_m", x.outlier_min_m, "source.gnss");
      x.outlier_max_m = readOr<double>(m, "outlier_max_m", x.outlier_max_m, "source.gnss");
      x.outages = readIntervals(m, "outages", "source.gnss");
      x.loss = readIntervals(m, "loss", "source.gnss");
      if (readOr<std::string>(m, "noise_frame", "enu", "source.gnss") == "route" && scenario_name_ != "file") {
        x.noise_turn_rad = readOr<double>(params_, "start_heading_deg", kDefaultStartHeadingDeg, "source") * M_PI / 180.0;
      }
      const auto lever = readOr<std::vector<double>>(t, "lever_arm", {}, tpath);
      if (!lever.empty()) {
        if (lever.size() != 3) throw ConfigError(tpath + ".lever_arm", "3 numbers");
        x.lever_arm = Eigen::Vector3d(lever[0], lever[1], lever[2]);
      }
      x.dt_s = readOr<double>(t, "dt_s", 0.0, tpath);
      x.noise = noise_;
      if (!noise_) x.outlier_rate = 0.0;
      gnss_.push_back(x);
      stream.make = [this, x, duration] {
        return std::make_unique<GnssGenerator>(x, origin_, scenario_->trajectory, duration, start_ns_, seed_);
      };
    }
    stream.generator = stream.make();
    streams_.push_back(std::move(stream));
  }
}

bool SimSource::next(Measurement& out) {
  int best = -1;
  Timestamp best_stamp = 0;
  for (size_t i = 0; i < streams_.size(); ++i) {
    Stream& s = streams_[i];
    while (!s.has_pending && s.generator) {
      s.has_pending = s.generator->next(s.pending);
      if (s.has_pending && stampOf(s.pending) < begin_ns_) {  // source.start_s: cut
        s.has_pending = false;
        continue;
      }
      if (!s.has_pending) {
        s.faults = s.generator->faults();
        s.finished = true;
        s.generator.reset();
      }
    }
    if (s.has_pending) {
      const Timestamp t = stampOf(s.pending);
      if (best < 0 || t < best_stamp) {
        best = static_cast<int>(i);
        best_stamp = t;
      }
    }
  }
  if (best < 0) return false;
  Stream& s = streams_[best];
  out.sensor = s.sensor;
  out.data = std::move(s.pending);
  s.has_pending = false;
  return true;
}

std::optional<std::pair<Timestamp, Timestamp>> SimSource::timeSpan() const {
  if (!scenario_) return std::nullopt;
  return std::make_pair(begin_ns_, start_ns_ + fromSeconds(scenario_->duration_s));
}

std::vector<GroundTruthPose> SimSource::groundTruth() const {
  std::vector<GroundTruthPose> out;
  if (!scenario_) return out;
  const long long n = static_cast<long long>(std::floor(scenario_->duration_s * 100.0 + 1e-6));
  out.reserve(n + 1);
  for (long long k = 0; k <= n; ++k) {
    if (start_ns_ + k * 10000000LL < begin_ns_) continue;
    GroundTruthPose g;
    g.stamp = start_ns_ + k * 10000000LL;
    g.T_w_b = scenario_->trajectory.poseAt(static_cast<double>(k) * 0.01);
    out.push_back(g);
  }
  return out;
}

void SimSource::writeExtras(const std::string& directory) const {
  if (!scenario_) return;
  std::filesystem::create_directories(directory);
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "scenario" << YAML::Value << scenario_->name;
  y << YAML::Key << "seed" << YAML::Value << seed_;
  y << YAML::Key << "duration_s" << YAML::Value << scenario_->duration_s;
  y << YAML::Key << "length_m" << YAML::Value << scenario_->length_m;
  if (scenario_->corridor.present) {  // the degenerate corridor (corridor.h)
    const Corridor& c = scenario_->corridor;
    y << YAML::Key << "corridor" << YAML::Value << YAML::Flow << YAML::BeginMap;
    y << YAML::Key << "a" << YAML::Value << YAML::Flow << YAML::BeginSeq << c.a.x() << c.a.y() << YAML::EndSeq;
    y << YAML::Key << "b" << YAML::Value << YAML::Flow << YAML::BeginSeq << c.b.x() << c.b.y() << YAML::EndSeq;
    y << YAML::Key << "half_width_m" << YAML::Value << c.half_width_m << YAML::Key << "wall_height_m"
      << YAML::Value << c.wall_height_m;
    y << YAML::Key << "stretch_from_a_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << c.stretchStart()
      << c.stretchEnd() << YAML::EndSeq;
    y << YAML::Key << "stretch_t_s" << YAML::Value << YAML::Flow << YAML::BeginSeq << c.t_enter_s << c.t_exit_s
      << YAML::EndSeq << YAML::EndMap;
  }
  y << YAML::Key << "start_time" << YAML::Value << formatSeconds(start_ns_);
  if (skip_s_ > 0.0) y << YAML::Key << "start_s" << YAML::Value << skip_s_;
  y << YAML::Key << "noise" << YAML::Value << noise_;
  y << YAML::Key << "origin" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "lat_deg"
    << YAML::Value << origin_.lat_deg << YAML::Key << "lon_deg" << YAML::Value << origin_.lon_deg << YAML::Key
    << "h_m" << YAML::Value << origin_.h_m << YAML::EndMap;
  y << YAML::Key << "ground_truth" << YAML::Value << "IMU pose T_w_b in ENU of origin, 100 Hz, IMU clock";
  y << YAML::Key << "sensors" << YAML::Value << YAML::BeginMap;
  auto intervals = [&y](const char* key, const Intervals& iv) {
    y << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& s : iv.spans) y << YAML::Flow << YAML::BeginSeq << s.first << s.second << YAML::EndSeq;
    y << YAML::EndSeq;
  };
  for (const auto& x : imus_) {
    y << YAML::Key << x.name << YAML::Value << YAML::BeginMap << YAML::Key << "plugin" << YAML::Value << "imu";
    y << YAML::Key << "rate_hz" << YAML::Value << x.rate_hz;
    intervals("loss", x.loss);
    y << YAML::EndMap;
  }
  for (const auto& x : cameras_) {
    y << YAML::Key << x.name << YAML::Value << YAML::BeginMap << YAML::Key << "plugin" << YAML::Value << "camera";
    y << YAML::Key << "T_b_c" << YAML::Value;
    emitPose(y, x.T_b_c);
    y << YAML::Key << "dt_s" << YAML::Value << x.dt_s << YAML::Key << "rate_hz" << YAML::Value << x.rate_hz;
    y << YAML::Key << "output" << YAML::Value << (x.output == CameraOutput::kImages ? "images" : "features");
    y << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow << YAML::BeginSeq << x.fx << x.fy << x.cx << x.cy
      << YAML::EndSeq;
    y << YAML::Key << "distortion" << YAML::Value << YAML::Flow << YAML::BeginSeq << x.k1 << x.k2 << x.p1 << x.p2
      << x.k3 << YAML::EndSeq;
    intervals("darkness", x.darkness);
    intervals("loss", x.loss);
    y << YAML::EndMap;
  }
  for (const auto& x : lidars_) {
    y << YAML::Key << x.name << YAML::Value << YAML::BeginMap << YAML::Key << "plugin" << YAML::Value << "lidar";
    y << YAML::Key << "T_b_l" << YAML::Value;
    emitPose(y, x.T_b_l);
    y << YAML::Key << "dt_s" << YAML::Value << x.dt_s;
    intervals("loss", x.loss);
    y << YAML::EndMap;
  }
  for (const auto& x : gnss_) {
    y << YAML::Key << x.name << YAML::Value << YAML::BeginMap << YAML::Key << "plugin" << YAML::Value << "gnss";
    y << YAML::Key << "lever_arm" << YAML::Value << YAML::Flow << YAML::BeginSeq << x.lever_arm.x()
      << x.lever_arm.y() << x.lever_arm.z() << YAML::EndSeq;
    y << YAML::Key << "dt_s" << YAML::Value << x.dt_s << YAML::Key << "outlier_rate" << YAML::Value << x.outlier_rate;
    intervals("outages", x.outages);
    intervals("loss", x.loss);
    y << YAML::EndMap;
  }
  y << YAML::EndMap << YAML::EndMap;
  std::ofstream(std::filesystem::path(directory) / "truth.yaml") << y.c_str() << "\n";

  // Every stream's fault list: the finished stream's own, or regenerated from the stream's
  // seeds (the same as streamed) when it was not read to its end.
  for (const Stream& s : streams_) {
    FaultLog regenerated;
    if (!s.finished) {
      std::unique_ptr<StreamGenerator> g = s.make_schedule ? s.make_schedule() : s.make();
      MeasurementData m;
      while (g->next(m)) {
      }
      regenerated = g->faults();
    }
    FaultLog log = s.finished ? s.faults : regenerated;
    // source.start_s: the rows of the cut part go with it (track births stay: a track alive at
    // the start was born before it).
    log.rows.erase(std::remove_if(log.rows.begin(), log.rows.end(), [this](const FaultRow& r) { return r.stamp < begin_ns_; }),
                   log.rows.end());
    writeFaultFiles(directory, s.sensor, log, scenario_->world);
    if (s.images) {  // the rendered frames' truth, from the schedule (nothing is rendered again)
      std::unique_ptr<StreamGenerator> g = s.make_schedule();
      writeImageTruth(directory, s.sensor, dynamic_cast<ImageGenerator&>(*g));
    }
  }

  // The multipath outliers, regenerated from each GNSS stream's own seed (same as streamed).
  std::ofstream csv(std::filesystem::path(directory) / "gnss_outliers.csv");
  csv << "# sensor,stamp_ns,stamp_s,offset_e_m,offset_n_m,offset_u_m\n";
  csv << std::fixed << std::setprecision(6);
  for (const auto& x : gnss_) {
    GnssGenerator g(x, origin_, scenario_->trajectory, scenario_->duration_s, start_ns_, seed_);
    MeasurementData m;
    while (g.next(m)) {
    }
    for (const auto& o : g.outliers()) {
      if (o.stamp < begin_ns_) continue;
      csv << x.name << "," << o.stamp << "," << formatSeconds(o.stamp) << "," << o.offset_enu.x() << ","
          << o.offset_enu.y() << "," << o.offset_enu.z() << "\n";
    }
  }
}

}  // namespace vilog::sim
