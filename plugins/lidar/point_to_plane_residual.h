#pragma once
#include <Eigen/Core>

#include "vilog/pose.h"

namespace vilog::lidar {

/// The point-to-plane residual of a point p_i of frame i against a plane (n_j, d_j) of frame j
/// (n_j·x + d_j = 0), through the pose T_j_i:
///   r = n_jᵀ (R_j_i p_i + p_j_i) + d_j   (metres; divide by σ to whiten).
/// J_tangent (optional): ∂r/∂[δp, δθ] on the `kPose` manifold of T_j_i (p' = p + δp,
/// q' = Exp(δθ) ⊗ q):  ∂r/∂δp = n_jᵀ,  ∂r/∂δθ = −n_jᵀ [R_j_i p_i]× = (R_j_i p_i × n_j)ᵀ.
double pointToPlaneResidual(const Pose& T_j_i, const Eigen::Vector3d& p_i, const Eigen::Vector3d& n_j,
                            double d_j, Eigen::Matrix<double, 1, 6>* J_tangent = nullptr);

/// The Jacobian with respect to the 7 ambient values [p, q(x y z w)] of the pose block from the
/// tangent one: J_tangent · MinusJacobian(x) (the project's convention, vilog/manifold.h).
Eigen::Matrix<double, 1, 7> ambientPoseJacobian(const Eigen::Matrix<double, 1, 6>& J_tangent, const double* pose);

}  // namespace vilog::lidar
