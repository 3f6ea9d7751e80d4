#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>

#include "vilog/factor.h"
#include "vilog/ids.h"
#include "vilog/pose.h"

namespace vilog::camera {

/// The reprojection factor (eq. 6–8): an inverse-depth feature anchored at keyframe i, observed
/// in keyframe j; modality 'V', two residuals, belonging to the observing keyframe j (its frame
/// for the > 50 % rule).
///
/// Measurements are in normalised coordinates of the undistorted image (x = X/Z, y = Y/Z; the
/// plugin undistorts the pixels, CameraPlugin): ū_i, ū_j, with their velocities ν_i, ν_j (the
/// pixel velocities through the inverse distortion Jacobian), and the whitening S_j = J_j / σ_px
/// (J_j = ∂pixel/∂x at ū_j), so that e is in σ of the pixel noise.
///
/// Time offset convention (t_true = t_stamp + δt): keyframe k was requested at t_stamp,k + δt₀,k
/// (δt₀,k the camera's offset estimate when it was asked; GraphAccess::requestNavState), so its
/// nav state is at the image's true time only when δt_ck = δt₀,k. The image was taken
/// Δ_k = δt_ck − δt₀,k after the keyframe; the feature was at ū_k − Δ_k ν_k at the keyframe's
/// time (eq. 8, first order in Δ_k):
///   m_i   = [ū_i − Δ_i ν_i ; 1]                 the anchor's ray, compensated
///   P_ci  = m_i / λ                              λ = 1/Z in the anchor's camera frame
///   P_bi  = R_b_c P_ci + p_b_c,   P_w = R_i P_bi + p_i
///   P_bj  = R_jᵀ (P_w − p_j),     P_cj = R_b_cᵀ (P_bj − p_b_c)
///   e     = S_j ( π(P_cj) − (ū_j − Δ_j ν_j) ),   π(P) = (P_x / P_z, P_y / P_z)      (eq. 6–7)
///
/// Blocks, in this order (tangents: pose [δp, δθ], p' = p + δp, q' = Exp(δθ) ⊗ q; the rest
/// Euclidean):
///   nav/i/pose, nav/j/pose,
///   calib/<cam>/extrinsic              when estimated (else the constant T_b_c),
///   feat/<cam>/<id>                    λ, 1-vector,
///   the offsets: calib/<cam>/dt/<i>, calib/<cam>/dt/<j> (per keyframe), or calib/<cam>/dt once
///   (one shared offset: δt_ci = δt_cj), or none (the constant δt).
/// Analytic tangent Jacobians, with A = S_j ∂π/∂P_cj, R_cj_ci = R_b_cᵀ R_jᵀ R_i R_b_c:
///   ∂e/∂δp_i = A R_b_cᵀ R_jᵀ             ∂e/∂δθ_i = −A R_b_cᵀ R_jᵀ [R_i P_bi]×
///   ∂e/∂δp_j = −A R_b_cᵀ R_jᵀ            ∂e/∂δθ_j = A R_b_cᵀ R_jᵀ [P_w − p_j]×
///   ∂e/∂δp_bc = A R_b_cᵀ (R_jᵀ R_i − I)
///   ∂e/∂δθ_bc = A R_b_cᵀ ([P_bj − p_b_c]× − R_jᵀ R_i [R_b_c P_ci]×)
///   ∂e/∂λ    = −A R_cj_ci m_i / λ²
///   ∂e/∂δt_ci = −A R_cj_ci [ν_i; 0] / λ   ∂e/∂δt_cj = S_j ν_j   (their sum for a shared offset)
/// mapped to the ambient pose parameters through the pose manifold's MinusJacobian.
class ReprojectionFactor final : public Factor {
 public:
  /// One observation of the feature in keyframe k.
  ///   keyframe      k.
  ///   xy            ū_k, normalised undistorted coordinates.
  ///   velocity      ν_k, their time derivative, 1/s.
  ///   dt0_s         δt₀,k: the offset keyframe k was requested with, s.
  struct Observation {
    KeyframeId keyframe = kNoKeyframe;
    Eigen::Vector2d xy = Eigen::Vector2d::Zero();
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
    double dt0_s = 0.0;
  };

  /// How the camera's offsets enter.
  enum class OffsetMode { kConstant, kShared, kPerKeyframe };

  /// The camera's calibration blocks: a name when estimated, else the constant used.
  struct Calibration {
    std::optional<std::string> extrinsic_block;
    Pose T_b_c;
    OffsetMode offset_mode = OffsetMode::kConstant;
    /// kShared: the one block; kPerKeyframe: the anchor's and the observer's (dt_block_i, _j).
    std::string dt_block_i;
    std::string dt_block_j;
    double dt_s = 0.0;  // kConstant: the offset
  };

  /// `sqrt_information` is S_j (2 × 2, pixels per normalised unit over σ). Throws
  /// std::invalid_argument (naming the feature and keyframes) for a non-finite input, a
  /// singular S_j, or anchor == observer.
  ReprojectionFactor(const std::string& feature_block, const Observation& anchor,
                     const Observation& observer, const Eigen::Matrix2d& sqrt_information,
                     const Calibration& calibration);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

  const Observation& anchor() const { return anchor_; }
  const Observation& observer() const { return observer_; }

 private:
  Observation anchor_;
  Observation observer_;
  Eigen::Matrix2d sqrt_information_;
  Calibration calib_;
  int extrinsic_ = -1;
  int feature_ = -1;
  int dt_i_ = -1;
  int dt_j_ = -1;
};

}  // namespace vilog::camera
