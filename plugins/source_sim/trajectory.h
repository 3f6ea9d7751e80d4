#pragma once
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vilog/pose.h"

namespace vilog::sim {

/// The kinematic state of the body (IMU) frame b at one instant, in the ENU world frame w.
///   p_w_b, v_w_b, a_w_b  position, velocity, acceleration of the body origin.
///   R_w_b                orientation; omega_b = angular rate ω_w_b expressed in b.
struct KinematicState {
  Eigen::Vector3d p_w_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_w_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_w_b = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_w_b = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();

  Pose pose() const { return Pose(p_w_b, Eigen::Quaterniond(R_w_b).normalized()); }
};

/// A sample that seeds the spline: time (s from the scenario start), the body position and the
/// Z-Y-X Euler angles (yaw, pitch, roll; yaw unwrapped) of the vehicle frame v.
struct TrajectorySample {
  double t = 0.0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d ypr = Eigen::Vector3d::Zero();
};

/// The true motion of a scenario: a uniform cubic B-spline over the six values (p_w_b, yaw,
/// pitch, roll) whose control points are uniformly spaced samples (the first and last repeated,
/// so a static start stays exactly static). The orientation is R_w_b = R_w_v(ypr) · R_v_b with
/// R_w_v = Rz(yaw) Ry(pitch) Rx(roll) and a constant R_v_b (diag(1, −1, −1) turns the
/// front-left-up vehicle frame into the front-right-down body of the i2Nav-Robot platform).
/// Position, velocity and acceleration are the spline's exact derivatives (acceleration is
/// continuous, piecewise linear); ω_b comes from the exact Euler-angle rates, so IMU readings
/// derived from it integrate back onto the trajectory.
class Trajectory {
 public:
  Trajectory() = default;
  /// `samples` uniformly spaced by `dt` (> 0), at least two.
  Trajectory(const std::vector<TrajectorySample>& samples, const Eigen::Matrix3d& R_v_b);

  double startTime() const { return t0_; }
  double endTime() const { return t0_ + dt_ * static_cast<double>(ctrl_.size() - 3); }

  /// The state at t (clamped into [startTime, endTime]).
  KinematicState at(double t) const;
  /// The pose only (cheaper: no derivatives).
  Pose poseAt(double t) const;

  /// The same motion turned by `angle` (rad, counter-clockwise seen from above) about the
  /// vertical line through `pivot` (x, y in w): the control points' positions rotate and their
  /// yaw grows by `angle`. Exact, since the spline is affine in its control points and
  /// Rz(angle)·Rz(yaw)·Ry·Rx = Rz(yaw + angle)·Ry·Rx: every pose turns, ω_b and the specific
  /// force stay what they were.
  Trajectory rotatedAbout(const Eigen::Vector2d& pivot, double angle) const;

 private:
  void basis(double t, int& i, double& s) const;

  double t0_ = 0.0;
  double dt_ = 1.0;
  std::vector<Eigen::Matrix<double, 6, 1>> ctrl_;
  Eigen::Matrix3d R_v_b_ = Eigen::Matrix3d::Identity();
};

}  // namespace vilog::sim
