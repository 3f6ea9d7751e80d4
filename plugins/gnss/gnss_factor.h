#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>

#include "vilog/factor.h"
#include "vilog/ids.h"

namespace vilog::gnss {

/// The GNSS position factor (eq. 14): the antenna phase centre predicted from the keyframe's
/// pose against the fix in the ENU world frame,
///   r = p_w_b + R_w_b · p_b_antenna − p_enu     (3, m)
///   e = S · r,  Sᵀ S = Σ⁻¹                       (whitened: Σ⁻¹ = L Lᵀ by LLT, S = Lᵀ)
/// Blocks: `nav/<kf>/pose` (kPose [p, q x y z w], tangent [δp, δθ] with the left perturbation
/// q' = Exp(δθ) ⊗ q) and, when the lever arm is estimated, its Euclidean 3-vector block
/// (then the constant lever arm given here is not used). Tangent Jacobians
///   ∂r/∂δp = I,  ∂r/∂δθ = −[R_w_b p_b_antenna]×,  ∂r/∂p_b_antenna = R_w_b,
/// mapped to the ambient pose parameters with the pose manifold's MinusJacobian (for the unit
/// quaternion it is the pseudo-inverse of the PlusJacobian, so J_ambient · PlusJacobian =
/// J_tangent as Ceres' contract requires). Modality 'G', one keyframe.
class GnssFactor final : public Factor {
 public:
  /// `sqrt_information` = S (3×3). `lever_arm_block` names the estimated lever arm, if any.
  GnssFactor(KeyframeId keyframe, const std::string& pose_block, const Eigen::Vector3d& p_enu,
             const Eigen::Matrix3d& sqrt_information, const Eigen::Vector3d& p_b_antenna,
             const std::optional<std::string>& lever_arm_block = std::nullopt);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

  /// S with Sᵀ S = Σ⁻¹ (upper triangular, from the Cholesky factor of Σ⁻¹), or nothing when Σ
  /// is not finite, not symmetric (relative 1e-9) or not positive definite.
  static std::optional<Eigen::Matrix3d> squareRootInformation(const Eigen::Matrix3d& covariance);

  const Eigen::Vector3d& measurement() const { return p_enu_; }
  const Eigen::Matrix3d& sqrtInformation() const { return sqrt_information_; }
  bool estimatesLeverArm() const { return estimates_lever_arm_; }

 private:
  Eigen::Vector3d p_enu_;
  Eigen::Matrix3d sqrt_information_;
  Eigen::Vector3d p_b_antenna_;
  bool estimates_lever_arm_;
};

}  // namespace vilog::gnss
