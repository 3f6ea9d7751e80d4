#pragma once
#include <Eigen/Core>
#include <deque>
#include <optional>

#include "vilog/measurements/imu_sample.h"
#include "vilog/time.h"

namespace vilog::imu {

/// Finds the end of the static start: the first moment the platform, at rest when the IMU was
/// initialised, starts to move.
///
/// A platform at rest can only start moving by accelerating or turning, so the readings are
/// compared with the static reference (the mean specific force and the mean gyro of the static
/// initialisation window): over a sliding window of `window_s`, motion has begun when the mean
/// specific force differs from the reference by more than `max_accel_change` (norm), the mean
/// gyro from the reference by more than `max_gyro_change`, or the per-axis standard deviation
/// exceeds the static initialiser's limits (vibration of a moving vehicle). The onset is the
/// start of that first window. Rest is certain up to the start of the last still window
/// (`quietUntil()`): motion that began inside a window may only show in a later one.
/// (An IMU cannot tell rest from constant velocity, so only this first static period is found;
/// later stops are not.)
class MotionOnsetDetector {
 public:
  struct Options {
    double window_s = 0.2;
    double max_accel_change = 0.05;  // m/s²
    double max_gyro_change = 0.005;  // rad/s
    double max_accel_std = 0.1;      // m/s²
    double max_gyro_std = 0.01;      // rad/s
  };

  /// The reference of the platform at rest, and the time from which it is known to be at rest.
  MotionOnsetDetector(Options options, const Eigen::Vector3d& mean_accel_b,
                      const Eigen::Vector3d& mean_gyro_b, Timestamp rest_from);

  /// Adds a reading (stamps increasing). Nothing happens once the onset was found.
  void add(const ImuSample& sample);

  /// The onset of motion, once found.
  const std::optional<Timestamp>& onset() const { return onset_; }
  /// Every instant in [restFrom(), quietUntil()] is at rest; quietUntil() < onset().
  Timestamp quietUntil() const { return quiet_until_; }
  Timestamp restFrom() const { return rest_from_; }
  /// True when instant t is known to be at rest; false when it is after the onset or not yet
  /// decided (data not seen yet).
  bool atRest(Timestamp t) const { return t >= rest_from_ && t <= quiet_until_; }
  /// True when instant t is known to be in motion (at or after the onset).
  bool moving(Timestamp t) const { return onset_ && t >= *onset_; }

 private:
  Options options_;
  Eigen::Vector3d mean_accel_b_;
  Eigen::Vector3d mean_gyro_b_;
  Timestamp rest_from_;
  Timestamp quiet_until_;
  std::deque<ImuSample> window_;
  Eigen::Vector3d sum_a_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_g_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_a2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_g2_ = Eigen::Vector3d::Zero();
  std::optional<Timestamp> onset_;
};

}  // namespace vilog::imu
