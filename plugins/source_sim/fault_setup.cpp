#include "fault_setup.h"

#include <cmath>
#include <sstream>

#include "vilog/errors.h"
#include "yaml_read.h"

namespace vilog::sim {
namespace {

double rate(const YAML::Node& node, const std::string& key, double fallback, const std::string& path) {
  const double v = readOr<double>(node, key, fallback, path);
  if (!(v >= 0.0 && v <= 1.0)) throw ConfigError(path + "." + key, "a share in [0, 1]");
  return v;
}

std::vector<double> numbers(const YAML::Node& node, const std::string& path) {
  try {
    return node.as<std::vector<double>>();
  } catch (const YAML::Exception&) {
    throw ConfigError(path, "a list of numbers");
  }
}

}  // namespace

CameraFaults readCameraFaults(const YAML::Node& node, const std::string& path) {
  CameraFaults f;
  f.keyframe_grid = readOr<int>(node, "keyframe_grid", f.keyframe_grid, path);
  if (f.keyframe_grid < 1) throw ConfigError(path + ".keyframe_grid", "an integer >= 1");
  f.track_jump_rate = rate(node, "track_jump_rate", f.track_jump_rate, path);
  f.track_switch_rate = rate(node, "track_switch_rate", f.track_switch_rate, path);
  if (f.track_jump_rate + f.track_switch_rate > 1.0) {
    throw ConfigError(path + ".track_switch_rate", "track_jump_rate + track_switch_rate <= 1");
  }
  f.jump_min_px = readOr<double>(node, "jump_min_px", f.jump_min_px, path);
  f.jump_max_px = readOr<double>(node, "jump_max_px", f.jump_max_px, path);
  if (!(f.jump_min_px >= 0.0)) throw ConfigError(path + ".jump_min_px", "a distance >= 0 px");
  if (!(f.jump_max_px >= f.jump_min_px)) throw ConfigError(path + ".jump_max_px", "a distance >= jump_min_px");
  f.wrong_frame_rate = rate(node, "wrong_frame_rate", f.wrong_frame_rate, path);
  f.wrong_frame_share = readOr<double>(node, "wrong_frame_share", f.wrong_frame_share, path);
  if (!(f.wrong_frame_share >= 0.6 && f.wrong_frame_share <= 1.0)) {
    throw ConfigError(path + ".wrong_frame_share", "a share in [0.6, 1] (more than the > 50 % rule's half)");
  }
  f.trigger_jitter_s = readOr<double>(node, "trigger_jitter_s", f.trigger_jitter_s, path);
  if (!(f.trigger_jitter_s >= 0.0 && f.trigger_jitter_s <= 0.1)) {
    throw ConfigError(path + ".trigger_jitter_s", "a standard deviation in [0, 0.1] s");
  }
  f.velocity_noise_px_s = readOr<double>(node, "velocity_noise_px_s", f.velocity_noise_px_s, path);
  if (!(f.velocity_noise_px_s >= 0.0 && f.velocity_noise_px_s <= 1e4)) {
    throw ConfigError(path + ".velocity_noise_px_s", "a standard deviation in [0, 1e4] px/s");
  }
  const YAML::Node steps = child(node, "dt_steps");
  if (steps) {
    if (!steps.IsSequence()) throw ConfigError(path + ".dt_steps", "a list of [t_s, dt_s]");
    for (size_t i = 0; i < steps.size(); ++i) {
      const std::string item = path + ".dt_steps[" + std::to_string(i) + "]";
      const auto v = numbers(steps[i], item);
      if (v.size() != 2 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || std::fabs(v[1]) > 1.0) {
        throw ConfigError(item, "[t_s, dt_s] with |dt_s| <= 1 s");
      }
      if (!f.dt_steps.empty() && !(v[0] > f.dt_steps.back().first)) {
        throw ConfigError(item, "steps in increasing t_s");
      }
      f.dt_steps.emplace_back(v[0], v[1]);
    }
  }
  return f;
}

LidarFaults readLidarFaults(const YAML::Node& node, const std::string& path) {
  LidarFaults f;
  f.spurious_rate = rate(node, "spurious_rate", f.spurious_rate, path);
  const YAML::Node objects = child(node, "moving_objects");
  if (objects) {
    if (!objects.IsSequence()) throw ConfigError(path + ".moving_objects", "a list of {t_s, speed_mps, ...}");
    for (size_t i = 0; i < objects.size(); ++i) {
      const std::string item = path + ".moving_objects[" + std::to_string(i) + "]";
      const YAML::Node o = objects[i];
      if (!o.IsMap()) throw ConfigError(item, "a map {t_s, speed_mps, ahead_m, crossing_m, size_m}");
      MovingObject m;
      m.t_s = readOr<double>(o, "t_s", m.t_s, item);
      m.speed_mps = readOr<double>(o, "speed_mps", m.speed_mps, item);
      m.ahead_m = readOr<double>(o, "ahead_m", m.ahead_m, item);
      m.crossing_m = readOr<double>(o, "crossing_m", m.crossing_m, item);
      const auto size = readOr<std::vector<double>>(o, "size_m", {m.size_m.x(), m.size_m.y(), m.size_m.z()}, item);
      if (!(m.t_s >= 0.0)) throw ConfigError(item + ".t_s", "a time >= 0 s");
      if (!(m.speed_mps > 0.0)) throw ConfigError(item + ".speed_mps", "a speed > 0 m/s");
      if (!(m.ahead_m >= 0.0)) throw ConfigError(item + ".ahead_m", "a distance >= 0 m");
      if (!(m.crossing_m > 0.0)) throw ConfigError(item + ".crossing_m", "a length > 0 m");
      if (size.size() != 3 || !(size[0] > 0 && size[1] > 0 && size[2] > 0)) {
        throw ConfigError(item + ".size_m", "3 sizes > 0 m");
      }
      m.size_m = Eigen::Vector3d(size[0], size[1], size[2]);
      f.moving_objects.push_back(m);
    }
  }
  return f;
}

ParamSpec faultParameters() {
  const CameraFaults c;
  const LidarFaults l;
  const MovingObject m;
  return ParamSpec::map(
      "faults",
      "faults the culling must catch, and tracker realism (listed in <sensor>_faults.csv beside the data; "
      "the estimator never reads the lists). Each kind has its own random stream: with it off, the data is "
      "byte-identical but for the entries it lists. noise: false turns every random kind off",
      {ParamSpec::map(
           "camera", "every simulated camera",
           {ParamSpec::integer("keyframe_grid",
                               "jumps, switches and wrong frames start only on frames k = 0 (mod grid), k the tick "
                               "of the camera clock: on the frames keyframes take (5: every 0.5 s at 10 Hz)")
                .withDefault(std::to_string(c.keyframe_grid))
                .range(1, 1e6)
                .unit("frames"),
            ParamSpec::real("track_jump_rate",
                            "share of the features of grid frames that jump for that frame to "
                            "another landmark's pixel")
                .withDefault(numberText(c.track_jump_rate))
                .range(0, 1),
            ParamSpec::real("track_switch_rate",
                            "share that jump and follow the other landmark for the rest of the track")
                .withDefault(numberText(c.track_switch_rate))
                .range(0, 1),
            ParamSpec::real("jump_min_px", "a wrong feature is at least this far from its true pixel")
                .withDefault(numberText(c.jump_min_px))
                .range(0, 1e4)
                .unit("px"),
            ParamSpec::real("jump_max_px", "a track's jump goes at most this far when a landmark is there")
                .withDefault(numberText(c.jump_max_px))
                .range(0, 1e4)
                .unit("px"),
            ParamSpec::real("wrong_frame_rate",
                            "share of grid frames in which wrong_frame_share of the tracks are wrong")
                .withDefault(numberText(c.wrong_frame_rate))
                .range(0, 1),
            ParamSpec::real("wrong_frame_share", "share of a wrong frame's tracks that are wrong (rounded up)")
                .withDefault(numberText(c.wrong_frame_share))
                .range(0.6, 1),
            ParamSpec::real("trigger_jitter_s", "σ of each frame's trigger time (0 for time-offset experiments)")
                .withDefault(numberText(c.trigger_jitter_s))
                .range(0, 0.1)
                .unit("s"),
            ParamSpec::list("dt_steps", "time-offset steps: from true time t_s on, the camera's offset is dt_s",
                            ParamSpec::vector("step", 2, "[t_s, dt_s]"))
                .withDefault("[]"),
            ParamSpec::real("velocity_noise_px_s", "σ per axis of the pixel velocities")
                .withDefault(numberText(c.velocity_noise_px_s))
                .range(0, 1e4)
                .unit("px/s")}),
       ParamSpec::map(
           "lidar", "every simulated LiDAR",
           {ParamSpec::real("spurious_rate",
                            "share of returns replaced by a random range in [min_range_m, max_range_m]")
                .withDefault(numberText(l.spurious_rate))
                .range(0, 1),
            ParamSpec::list(
                "moving_objects", "boxes crossing in front of the vehicle (seen by the LiDAR only)",
                ParamSpec::map(
                    "object", "a box crossing to the vehicle's left",
                    {ParamSpec::real("t_s", "true time its centre crosses the vehicle's heading line")
                         .required()
                         .range(0, 1e6)
                         .unit("s"),
                     ParamSpec::real("speed_mps", "").withDefault(numberText(m.speed_mps)).greaterThan(0).unit("m/s"),
                     ParamSpec::real("ahead_m", "crossing point ahead of the vehicle at t_s")
                         .withDefault(numberText(m.ahead_m))
                         .range(0, 1e3)
                         .unit("m"),
                     ParamSpec::real("crossing_m", "length of its path, centred on the crossing point")
                         .withDefault(numberText(m.crossing_m))
                         .greaterThan(0)
                         .unit("m"),
                     ParamSpec::vector("size_m", 3, "along its motion, across, height")
                         .withDefault("[" + numberText(m.size_m.x()) + ", " + numberText(m.size_m.y()) + ", " + numberText(m.size_m.z()) +
                                      "]")
                         .unit("m")}))
                .withDefault("[]")})});
}

}  // namespace vilog::sim
