#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vilog/export.h"

namespace vilog {

/// A rigid transform T_a_b: maps coordinates in frame b into frame a, x_a = R_a_b x_b + p_a_b.
/// The name of every variable of this type carries both frames (`T_w_b`, `T_b_c`).
struct VILOG_API Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();

  Pose() = default;
  Pose(const Eigen::Vector3d& p_in, const Eigen::Quaterniond& q_in) : p(p_in), q(q_in) {}

  /// Composition: (T_a_b * T_b_c) = T_a_c.
  Pose operator*(const Pose& other) const;
  /// x_a = T_a_b * x_b.
  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const;
  /// T_b_a from T_a_b.
  Pose inverse() const;
  /// The 4×4 homogeneous matrix.
  Eigen::Matrix4d matrix() const;
  /// From a 4×4 homogeneous matrix (rotation re-orthonormalised through the quaternion).
  static Pose fromMatrix(const Eigen::Matrix4d& T);
  /// Writes [p, q(x y z w)] into a 7-array: the `kPose` block layout.
  void toArray(double* x) const;
  /// Reads the `kPose` block layout.
  static Pose fromArray(const double* x);
};

}  // namespace vilog
