#pragma once
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vilog/pose.h"
#include "vilog/service.h"
#include "vilog/time.h"

namespace vilog {

/// The navigation state at one instant, from IMU propagation.
///   T_w_b    body pose in the world frame; v_w velocity in w; omega_b angular rate in b (bias
///   corrected); acc_w acceleration in w (gravity removed); bias_accel, bias_gyro the bias
///   estimate in force at that time (what a new keyframe's speed_bias block starts from).
struct NavSample {
  Timestamp stamp = 0;
  Pose T_w_b;
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_gyro = Eigen::Vector3d::Zero();
};

/// Pre-integrated IMU deltas between t0 and t1 (eq. 4), at the linearisation biases, with their
/// first-order bias Jacobians and the covariance of [δθ, δv, δp, δb_a, δb_g] (15 × 15).
struct PreintegratedDelta {
  Timestamp t0 = 0;
  Timestamp t1 = 0;
  Eigen::Quaterniond dq = Eigen::Quaterniond::Identity();
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_gyro = Eigen::Vector3d::Zero();
  Eigen::Matrix3d dq_dbg = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dv_dba = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dv_dbg = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dba = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dbg = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 15, 15> covariance = Eigen::Matrix<double, 15, 15>::Zero();
};

/// Offered by the IMU plugin: propagation from the window's current estimate, for LiDAR
/// de-skewing, time-offset compensation and high-rate output.
///
/// Thread safety: none. The kernel calls every plugin from the run loop's one thread; a plugin
/// that uses the service from a thread of its own must serialise its calls (the IMU plugin keeps
/// a propagation cache that the const calls update).
class VILOG_API ImuPropagation : public Service {
 public:
  ~ImuPropagation() override;
  static constexpr const char* kName = "imu_propagation";

  /// The state at `t`, inside the window or just after it (up to the newest IMU sample),
  /// propagated from the nearest keyframe at or before `t` at its current estimate (before the
  /// first keyframe exists: from the IMU plugin's initial state). False when `t` is outside what
  /// the IMU data covers or the IMU is not initialised yet (e.g. the static start is not over).
  virtual bool navStateAt(Timestamp t, NavSample& out) const = 0;

  /// The states at `count` non-decreasing stamps (a sweep's column times) in one pass over the
  /// IMU data, each as navStateAt() would give it, without redoing the pre-integration per
  /// stamp. Returns how many leading stamps were answered: `count` when all were; a stamp that
  /// navStateAt() would refuse (beyond coveredUntil(), before the initial state) ends the pass,
  /// and out[i] for i >= the returned number is left as it was. Stamps that go back are refused
  /// at that point too. The default asks navStateAt() stamp by stamp; the IMU plugin overrides it
  /// with one pass.
  virtual std::size_t navStatesAt(const Timestamp* stamps, std::size_t count,
                                  NavSample* out) const;

  /// The newest time propagation can answer: the stamp of the newest IMU sample consumed
  /// (kTimestampMin before the first one, or while the IMU is not initialised). A consumer
  /// waits until this reaches the end of what it needs (a LiDAR sweep is stamped at its start:
  /// no IMU covers it when it arrives) and says so through its readyUntil().
  virtual Timestamp coveredUntil() const = 0;

  /// Pre-integrated deltas between t0 < t1 at the current bias estimate. False when the IMU
  /// data does not cover [t0, t1].
  virtual bool preintegrate(Timestamp t0, Timestamp t1, PreintegratedDelta& out) const = 0;
};

}  // namespace vilog
