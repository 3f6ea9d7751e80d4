#pragma once
#include <string>

#include <yaml-cpp/yaml.h>

#include "camera_model.h"
#include "feature_tracker.h"
#include "vilog/parameters.h"
#include "vilog/pose.h"

namespace vilog::camera {

/// How the camera's time offset is estimated.
///   kPerKeyframe  one block calib/<cam>/dt/<kf> a camera keyframe, consecutive ones linked by a
///                 random walk (σ dt_random_walk_sigma): eq. 8's δt_ci, δt_cj differ.
///   kShared       one block calib/<cam>/dt for the run (δt_ci = δt_cj).
enum class OffsetEstimation { kPerKeyframe, kShared };

/// The `camera` sensor's configuration (sensors.<name>: see cameraParameters() for the keys,
/// their defaults, ranges and units).
struct CameraOptions {
  double rate_hz = 10.0;
  CameraModel intrinsics;           // pinhole-radtan or pinhole-equidistant
  Pose T_b_c;                       // the initial guess (or the constant) of the extrinsic
  bool estimate_extrinsic = true;   // calib/<name>/extrinsic
  double extrinsic_sigma_m = 0.05;  // its prior, per axis
  double extrinsic_sigma_deg = 2.0;
  double dt_init_s = 0.0;           // t_true = t_stamp + dt
  bool estimate_dt = false;
  OffsetEstimation dt_mode = OffsetEstimation::kPerKeyframe;
  double dt_sigma_s = 0.02;             // prior of the first (or the shared) offset
  double dt_random_walk_sigma = 3e-4;   // s/√s, between consecutive per-keyframe offsets
  double pixel_sigma_px = 1.0;
  bool anchor_noise = false;            // whiten for the anchor's pixel noise too (anchor_noise.h)
  int keyframe_every = 2;               // every k-th frame with features becomes a keyframe
  double keyframe_tolerance_s = 0.002;
  double min_depth_m = 0.5;
  double max_depth_m = 100.0;
  double min_parallax_deg = 0.1;        // to triangulate a feature
  bool depth_prior = true;              // LiDAR depth (depth_provider) as a prior, when offered
  double depth_prior_max_gap_s = 0.15;  // the map asked: a keyframe this near the anchor's time
  double depth_prior_bearing_sigma_deg = 0.0;  // the ray's direction uncertainty, into σ_Z
  std::string feature_log;              // CSV of every feature as its anchor leaves ("" none)
  FeatureTrackerOptions tracker;        // the front end, for Image input
};

/// The declared parameters (Plugin::parameters()).
ParamSchema cameraParameters();

/// The example parameters (Plugin::exampleParameters()).
std::string cameraExampleParameters();

/// Reads a node validated against cameraParameters() (defaults filled in); throws ConfigError
/// naming `<prefix>.<key>` for what the schema cannot say (T_b_c's form, min < max depth).
CameraOptions readCameraOptions(const YAML::Node& params, const std::string& prefix);

}  // namespace vilog::camera
