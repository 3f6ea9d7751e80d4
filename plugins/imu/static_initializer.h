#pragma once
#include <deque>
#include <optional>
#include <string>

#include "preintegration.h"
#include "vilog/measurements/imu_sample.h"
#include "vilog/time.h"

namespace vilog::imu {

/// Detects a static period at the start of the IMU data and derives the initial state from it.
///
/// A window of `min_duration_s` of readings is static when, on every axis, the standard
/// deviation of the gyro is at most `max_gyro_std` and that of the specific force at most
/// `max_accel_std`. The window slides over the data until one is static (so a bump in the very
/// first readings does not prevent the initialisation); the initial state is at the last
/// reading of that window: zero position and velocity, roll and pitch from the mean specific
/// force (which points along the body's up axis, f̄ = R_w_bᵀ [0, 0, g]), yaw 0, gyro bias = the
/// mean gyro, accelerometer bias 0 (not separable from the tilt at rest).
/// No static window within `max_wait_s` of the first reading: InputError.
class StaticInitializer {
 public:
  struct Options {
    double min_duration_s = 1.0;
    double max_gyro_std = 0.01;   // rad/s
    double max_accel_std = 0.1;   // m/s²
    double max_wait_s = 10.0;
    /// Named in the error message ("sensors.imu0").
    std::string config_path = "imu";
  };

  explicit StaticInitializer(Options options) : options_(std::move(options)) {}

  /// Adds a reading (stamps increasing). Returns true once a static window was found (then
  /// state() and stamp() hold the initial state). Throws InputError when the data show no
  /// static start within max_wait_s.
  bool add(const ImuSample& sample);

  bool done() const { return state_.has_value(); }
  const NavState& state() const { return *state_; }
  Timestamp stamp() const { return stamp_; }
  /// The mean specific force and the mean gyro of the static window (once done()).
  const Eigen::Vector3d& meanAccel() const { return mean_accel_; }
  const Eigen::Vector3d& meanGyro() const { return mean_gyro_; }
  /// The roll/pitch-from-gravity rotation R_w_b (yaw 0) of a mean specific force.
  static Eigen::Quaterniond attitudeFromGravity(const Eigen::Vector3d& mean_accel_b);

 private:
  Options options_;
  std::deque<ImuSample> window_;
  std::optional<Timestamp> first_;
  std::optional<NavState> state_;
  Timestamp stamp_ = 0;
  Eigen::Vector3d mean_accel_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_gyro_ = Eigen::Vector3d::Zero();
};

}  // namespace vilog::imu
