#pragma once
#include "vilog/factor.h"
#include "vilog/ids.h"

namespace vilog::imu {

/// Zero angular-rate update (ZARU) between two keyframes i, j both known to be at rest
/// (modality 'I', 3-dim):
///   e = Log(R_iᵀ R_j) / σ
/// on nav/i/pose and nav/j/pose (tangent [δp, δθ], left perturbation R' = Exp(δθ) R). At rest
/// the body does not turn, so with the IMU factor between the same keyframes it pins the gyro
/// bias to the mean gyro of the whole static period (not only the initialiser's first window),
/// which is what holds the yaw afterwards: nothing else observes it while driving straight.
/// Jacobians: ∂e/∂δθ_j = J_r⁻¹(r) R_jᵀ / σ, ∂e/∂δθ_i = −J_r⁻¹(r) R_jᵀ / σ, zero for δp.
/// The factor belongs to keyframe j.
class ZeroRotationFactor final : public Factor {
 public:
  /// σ > 0 in rad (std::invalid_argument otherwise).
  ZeroRotationFactor(KeyframeId i, KeyframeId j, double sigma_rad);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

  KeyframeId from() const { return i_; }
  KeyframeId to() const { return j_; }

 private:
  KeyframeId i_;
  KeyframeId j_;
  double sigma_;
};

}  // namespace vilog::imu
