#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vilog/export.h"

/// Rotation helpers on SO(3), shared by every factor, the simulator and the evaluation.
/// Quaternions are Eigen's (Hamilton, stored x, y, z, w); angles are full rotation angles.
namespace vilog::so3 {

/// The skew-symmetric matrix [v]× with [v]× w = v × w.
VILOG_API Eigen::Matrix3d hat(const Eigen::Vector3d& v);

/// The exponential map: the unit quaternion of the rotation vector θ (angle |θ|, axis θ/|θ|).
/// Exact to machine precision near θ = 0 (Taylor series below 1e-8 rad).
VILOG_API Eigen::Quaterniond exp(const Eigen::Vector3d& theta);

/// The logarithm: the rotation vector of q, with angle in [0, π]. q need not have w ≥ 0 (q and −q
/// give the same result).
VILOG_API Eigen::Vector3d log(const Eigen::Quaterniond& q);

/// The right Jacobian Jr(θ) of SO(3): Exp(θ + δ) ≈ Exp(θ) Exp(Jr(θ) δ).
VILOG_API Eigen::Matrix3d rightJacobian(const Eigen::Vector3d& theta);

/// Inverse of the right Jacobian.
VILOG_API Eigen::Matrix3d rightJacobianInverse(const Eigen::Vector3d& theta);

/// The left Jacobian Jl(θ) = Jr(−θ): Exp(θ + δ) ≈ Exp(Jl(θ) δ) Exp(θ).
VILOG_API Eigen::Matrix3d leftJacobian(const Eigen::Vector3d& theta);

/// Inverse of the left Jacobian.
VILOG_API Eigen::Matrix3d leftJacobianInverse(const Eigen::Vector3d& theta);

/// Rotation about the world z axis by yaw ψ (rad).
VILOG_API Eigen::Matrix3d rotZ(double yaw);

/// Yaw, pitch, roll (z-y-x, rad) of R: R = Rz(yaw) Ry(pitch) Rx(roll).
VILOG_API Eigen::Vector3d yawPitchRoll(const Eigen::Matrix3d& R);

}  // namespace vilog::so3
