#pragma once
#include <string>

#include <Eigen/Core>

#include "intervals.h"
#include "vilog/pose.h"

namespace vilog::sim {

/// i2Nav-Robot defaults (calibration/calibration.yaml of github.com/i2Nav-WHU/i2Nav-Robot).
Pose defaultTbc();  // camera.left.T_imu_cam
Pose defaultTbl();  // lidar.at128.T_lidar_imu (LiDAR to IMU despite the name)
Eigen::Vector3d defaultLeverArm();  // adis16465.gnss_lever

/// The true model of one IMU. Noise densities are the ADIS16465 datasheet's (the i2Nav-Robot
/// IMU): angle random walk 0.15 °/√h → 4.36e-5 rad/s/√Hz; velocity random walk 0.037 m/s/√h →
/// 6.2e-4 m/s²/√Hz. The bias random walks come from the in-run bias stability (2 °/h, 3.6 µg)
/// spread over a 1000 s correlation time: σ_b/√τ. The turn-on biases are drawn once.
struct ImuSetup {
  std::string name;
  double rate_hz = 200.0;
  double gyro_noise_density = 4.36e-5;   // rad/s/√Hz
  double accel_noise_density = 6.2e-4;   // m/s²/√Hz
  double gyro_bias_rw = 3.1e-7;          // rad/s²/√Hz
  double accel_bias_rw = 1.1e-6;         // m/s³/√Hz
  double gyro_bias_sigma = 5e-4;         // rad/s, turn-on bias
  double accel_bias_sigma = 0.02;        // m/s², turn-on bias
  bool noise = true;
  Intervals loss;
};

/// What a simulated camera emits: a KLT-like tracker's feature frames (the default), or 8-bit
/// grayscale images ray-cast from the textured world (image_generator.h).
enum class CameraOutput { kFeatures, kImages };

/// The true model of one camera: pinhole + radial-tangential distortion (k1 k2 p1 p2 k3), the
/// i2Nav-Robot left camera by default; a KLT-like tracker's output (feature frames) or rendered
/// images (`output`).
struct CameraSetup {
  std::string name;
  double rate_hz = 10.0;
  int width = 1600, height = 1200;
  double fx = 1064.8950, fy = 1065.2546, cx = 801.4049, cy = 624.6878;
  double k1 = -0.1516, k2 = 0.0942, p1 = 0.000169, p2 = -0.000142, k3 = -0.0229;
  Pose T_b_c = defaultTbc();
  double dt_s = 0.0;            // t_true = t_stamp + dt_s
  double pixel_noise_px = 0.7;  // σ per axis
  double min_range_m = 0.5, max_range_m = 60.0;
  int max_features = 150;
  double mean_track_length = 30.0;  // frames; a track dies with probability 1/mean each frame
  double min_distance_px = 20.0;    // between new detections and existing tracks
  int redetect_cooldown = 5;        // frames before a lost landmark can be detected again
  bool noise = true;
  Intervals darkness, loss;
  // The image mode (output = kImages); the tracker model above is the feature mode's only.
  CameraOutput output = CameraOutput::kFeatures;
  double exposure_noise = 2.0;  // σ of the Gaussian intensity noise, grey levels of 255
  double dark_gain = 0.04;      // a dark frame's exposure gain on the scene (1 = a normal frame)
  double dark_noise = 4.0;      // σ in a dark frame, grey levels (the gain is up: more noise)
  int render_threads = 2;       // threads a frame is rendered with (the image does not depend on it)
  int supersampling = 4;        // n × n samples a pixel inside a landmark's corner patch
};

/// The true model of one spinning LiDAR: `beams` rings spread evenly over [fov_down, fov_up],
/// `columns` firings a revolution, each column at its own time in the sweep.
struct LidarSetup {
  std::string name;
  double rate_hz = 10.0;
  int beams = 16, columns = 1024;
  double fov_up_deg = 15.0, fov_down_deg = -15.0;
  double min_range_m = 0.5, max_range_m = 100.0;
  double range_noise_m = 0.02;
  Pose T_b_l = defaultTbl();
  double dt_s = 0.0;
  bool noise = true;
  Intervals loss;
};

/// The true model of one GNSS receiver: fixes of the antenna (lever arm in b) at `rate_hz`,
/// `phase_s` after each whole period (so fixes do not align with camera or LiDAR frames).
struct GnssSetup {
  std::string name;
  double rate_hz = 1.0;
  double phase_s = 0.37;
  Eigen::Vector3d lever_arm = defaultLeverArm();
  double dt_s = 0.0;
  double sigma_en_m = 0.05, sigma_u_m = 0.10;
  double outlier_rate = 0.01;
  double outlier_min_m = 2.0, outlier_max_m = 20.0;
  bool noise = true;
  Intervals outages, loss;
  /// The noise's and outliers' horizontal draws turned by this (rad, towards north) before they
  /// are added in ENU: the start heading with `noise_frame: route`, 0 with `enu`. The same
  /// distribution either way (σ is the same east and north); `route` gives every start heading
  /// the same draws relative to the route, so that runs at different headings differ only by
  /// what the heading itself changes.
  double noise_turn_rad = 0.0;
};

/// The geodetic origin of the ENU world frame.
struct GeodeticOrigin {
  double lat_deg = 30.528, lon_deg = 114.356, h_m = 20.0;
};

}  // namespace vilog::sim
