#pragma once
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "vilog/parameters.h"

namespace vilog::sim {

/// The faults and tracker realism of a simulated camera (`source.faults.camera`). Every kind
/// draws from its own counter-based random stream ("<camera>/<kind>", hashUniform): with a kind
/// off, the data is byte-identical but for the entries that kind lists in `<camera>_faults.csv`.
///
/// Keyframe grid: the per-frame faults (a track's jump, a track's switch, a wrong frame) start
/// only on frames k ≡ 0 (mod keyframe_grid), k the frame's tick on the camera clock
/// (stamp = start + k / rate), so that they land on frames a keyframe request picks: with the
/// suite's 10 Hz camera and a keyframe every 0.5 s, every 5th frame. 1 = any frame.
struct CameraFaults {
  int keyframe_grid = 5;
  /// Share of the features of grid frames that jump, for that frame only, to the pixel of
  /// another landmark visible in the frame, at least jump_min_px away (and at most jump_max_px
  /// when such a landmark exists: a tracker's mismatch to a nearby corner).
  double track_jump_rate = 0.002;
  /// Share that jump the same way and follow the other landmark for the rest of the track.
  double track_switch_rate = 0.001;
  double jump_min_px = 5.0;
  double jump_max_px = 40.0;
  /// Share of grid frames in which wrong_frame_share of the tracks (rounded up) show other
  /// landmarks' pixels (≥ jump_min_px away) for that frame: the > 50 % rule's case.
  double wrong_frame_rate = 0.0;
  double wrong_frame_share = 0.7;
  /// σ of each frame's trigger time about its nominal time: the frame shows the scene at
  /// t_stamp + dt + jitter (default 0.5 ms; 0 for time-offset experiments).
  double trigger_jitter_s = 0.0005;
  /// Time-offset steps [[t_s, dt_s], ...]: from true time t_s on (judged at the frame's stamp
  /// plus the truth dt_s) the camera's offset is dt_s instead of the truth's.
  std::vector<std::pair<double, double>> dt_steps;
  /// σ per axis of the pixel velocities (a tracker's finite differences), px/s.
  double velocity_noise_px_s = 5.0;

  bool trackFaults() const { return track_jump_rate > 0.0 || track_switch_rate > 0.0; }
  /// Whether each frame's true offset differs from the truth's dt_s (then listed per frame).
  bool offsetVaries() const { return trigger_jitter_s > 0.0 || !dt_steps.empty(); }
};

/// A box crossing in front of the vehicle: at true time t_s its centre is ahead_m ahead of the
/// vehicle (along the horizontal heading at t_s), moving to the vehicle's left at speed_mps,
/// present while it is within crossing_m / 2 of that point; size_m = [along its motion, across,
/// height], standing on the ground. Only the LiDAR sees it (the camera's landmarks are static).
struct MovingObject {
  double t_s = 0.0;
  double speed_mps = 3.0;
  double ahead_m = 12.0;
  double crossing_m = 30.0;
  Eigen::Vector3d size_m = Eigen::Vector3d(4.5, 1.8, 1.5);
};

/// The faults of a simulated LiDAR (`source.faults.lidar`).
struct LidarFaults {
  /// Share of the returns replaced by a spurious one at a uniform range in [min, max_range_m]
  /// (dust, rain, multipath): decided per ray (sweep, column, ring), so the choice does not
  /// depend on which rays hit something.
  double spurious_rate = 0.001;
  std::vector<MovingObject> moving_objects;
};

/// Reads `node` (source.faults.camera / .lidar; absent = defaults). Throws ConfigError with the
/// key path on a bad value.
CameraFaults readCameraFaults(const YAML::Node& node, const std::string& path);
LidarFaults readLidarFaults(const YAML::Node& node, const std::string& path);

/// The schema of `source.faults` (camera, lidar), with the defaults above.
ParamSpec faultParameters();

}  // namespace vilog::sim
