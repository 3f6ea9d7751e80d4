#pragma once
#include <string>

#include <yaml-cpp/yaml.h>

#include "ray_depth.h"
#include "vilog/parameters.h"
#include "vilog/pose.h"

namespace vilog::lidar {

/// The `lidar` sensor's configuration (sensors.<name>: see lidarParameters() for the keys, their
/// defaults, ranges and units).
struct LidarOptions {
  double rate_hz = 10.0;
  Pose T_b_l;                       // the initial guess (or the constant) of the extrinsic
  bool estimate_extrinsic = true;   // calib/<name>/extrinsic
  double extrinsic_sigma_m = 0.05;  // its prior, per axis
  double extrinsic_sigma_deg = 2.0;
  double dt_init_s = 0.0;           // t_true = t_stamp + dt
  bool estimate_dt = false;         // calib/<name>/dt
  double dt_sigma_s = 0.02;
  int keyframe_every = 1;           // every k-th sweep becomes a keyframe
  double keyframe_tolerance_s = 0.002;
  double min_range_m = 1.0;
  double max_range_m = 80.0;
  double voxel_m = 0.4;             // the frame map's voxel
  double plane_voxel_m = 1.0;       // one plane point per voxel of this size
  int plane_neighbours = 8;
  double plane_search_m = 4.0;      // how far a plane fit's neighbours are searched
  double plane_max_distance_m = 0.05;  // largest point-to-fitted-plane distance of a plane fit
  double plane_min_planarity = 0.5;    // smallest (√λ1 − √λ0) / √λ2 of a plane fit
  int flat_patch_neighbours = 16;      // a plane point's wider patch (isFlatPatch); 0: not checked
  int max_points_per_pair = 50;     // N of issue 11
  double point_sigma_m = 0.05;      // σ of a point-to-plane distance
  int pairs_back = 2;               // j ∈ {i−1, …, i−pairs_back} of the LiDAR keyframes
  double degenerate_min_eigenvalue = 50.0;  // see lidarParameters()
  double degenerate_length_m = 10.0;
  std::string factor_log;           // CSV of every factor made ("" none)
  int threads = 0;                  // plane points, flat patches, association; 0: one a core
  bool offer_depth = true;          // depth.offer: offer the depth_provider service
  RayDepthOptions depth;            // depth.*: how it reads a ray's depth off a keyframe's map
};

/// The declared parameters (Plugin::parameters()).
ParamSchema lidarParameters();

/// The example parameters (Plugin::exampleParameters()).
std::string lidarExampleParameters();

/// Reads a node validated against lidarParameters() (defaults filled in); throws ConfigError
/// naming `<prefix>.<key>` for what the schema cannot say (T_b_l's form, min_range < max_range).
LidarOptions readLidarOptions(const YAML::Node& params, const std::string& prefix);

}  // namespace vilog::lidar
