#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>

#include "vilog/factor.h"
#include "vilog/ids.h"
#include "vilog/pose.h"

namespace vilog::lidar {

/// The frame-to-frame point-to-plane factor (eq. 11–12) with the LiDAR time offset (eq. 13),
/// modality 'L', one residual, belonging to keyframe i.
///
/// A plane point p_i of keyframe i, in l_i (its sweep de-skewed to the sweep's start), goes
/// through T_b_l and the two keyframe poses into keyframe j's LiDAR frame l_j, against a plane
/// n_j · x + d_j = 0 fitted there (|n_j| = 1):
///   a     = R_b_l p_i + p_b_l                                  (in b_i)
///   p_w   = R̃_i a + p̃_i,   p_bj = R̃_jᵀ (p_w − p̃_j),   p_lj = R_b_lᵀ (p_bj − p_b_l)
///   e     = w (n_jᵀ p_lj + d_j)                               (w = 1/σ, so e is whitened)
/// Time offset: keyframe k's nav state is at t_stamp,k + δt₀,k (the offset in force when the
/// keyframe was requested), its sweep's start at t_stamp,k + δt. The factor moves each keyframe
/// pose along its motion by Δ_k = δt − δt₀,k, with the exact rotation (not I + [ω]× Δ):
///   R̃_k = R_k Exp(ω_k Δ_k),   p̃_k = p_k + v_k Δ_k,   ω_k = ω_meas,k − b_g,k
/// (ω_meas,k the gyro reading at the keyframe, in b_k; v_k in w).
///
/// Blocks, in this order (tangents: pose [δp, δθ], p' = p + δp, q' = Exp(δθ) ⊗ q, the extrinsic
/// T_b_l the same; speed_bias [v, b_a, b_g] and dt Euclidean):
///   nav/i/pose, nav/j/pose,
///   nav/i/speed_bias, nav/j/speed_bias   when dt is estimated or the fixed Δ_i or Δ_j is not 0,
///   calib/<lidar>/extrinsic              when estimated (else the constant T_b_l),
///   calib/<lidar>/dt                     when estimated (else the constant dt).
/// Analytic tangent Jacobians (with θ_k = ω_k Δ_k, h = R̃_j R_b_l n_j w, g = R_b_l n_j w):
///   ∂e/∂δp_i = hᵀ                 ∂e/∂δθ_i = −hᵀ [R̃_i a]×
///   ∂e/∂δp_j = −hᵀ                ∂e/∂δθ_j = hᵀ [p_w − p̃_j]×
///   ∂e/∂v_i  = Δ_i hᵀ             ∂e/∂b_g,i = Δ_i hᵀ R̃_i [a]× Jr(θ_i)
///   ∂e/∂v_j  = −Δ_j hᵀ            ∂e/∂b_g,j = −Δ_j gᵀ [p_bj]× Jr(θ_j)
///   ∂e/∂δp_bl = gᵀ (R̃_jᵀ R̃_i − I)
///   ∂e/∂δθ_bl = gᵀ ([p_bj − p_b_l]× − R̃_jᵀ R̃_i [R_b_l p_i]×)
///   ∂e/∂δt    = hᵀ (v_i − v_j − R̃_i [a]× ω_i) + gᵀ [p_bj]× ω_j
/// mapped to the ambient pose parameters through the pose manifold's MinusJacobian (as the
/// GNSS and IMU factors do).
class LidarPlaneFactor final : public Factor {
 public:
  /// One correspondence: keyframe i's point against keyframe j's plane.
  ///   p_li               the plane point in l_i, m.
  ///   n_lj, d_lj         the plane in l_j: n_lj · x + d_lj = 0; n_lj is normalised here.
  ///   weight             w = 1/σ of the point-to-plane distance, 1/m, > 0.
  ///   omega_meas_i/j     the gyro reading at keyframe i / j, rad/s, in b.
  ///   dt0_i/j            the offset keyframe i / j was requested with, s.
  struct Correspondence {
    KeyframeId i = kNoKeyframe;
    KeyframeId j = kNoKeyframe;
    Eigen::Vector3d p_li = Eigen::Vector3d::Zero();
    Eigen::Vector3d n_lj = Eigen::Vector3d::UnitZ();
    double d_lj = 0.0;
    double weight = 1.0;
    Eigen::Vector3d omega_meas_i = Eigen::Vector3d::Zero();
    Eigen::Vector3d omega_meas_j = Eigen::Vector3d::Zero();
    double dt0_i = 0.0;
    double dt0_j = 0.0;
  };

  /// The LiDAR's calibration blocks: a name when estimated, else the constant used.
  struct Calibration {
    std::optional<std::string> extrinsic_block;
    Pose T_b_l;
    std::optional<std::string> dt_block;
    double dt_s = 0.0;
  };

  /// Throws std::invalid_argument (naming the keyframes) for a non-finite input, a zero normal,
  /// a weight that is not > 0, or i == j.
  LidarPlaneFactor(const Correspondence& correspondence, const Calibration& calibration);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

  const Correspondence& correspondence() const { return c_; }
  /// Whether the speed_bias blocks are among the blocks (see the class comment).
  bool touchesSpeedBias() const { return speed_bias_i_ >= 0; }

 private:
  Correspondence c_;
  Calibration calib_;
  int speed_bias_i_ = -1;
  int speed_bias_j_ = -1;
  int extrinsic_ = -1;
  int dt_ = -1;
};

}  // namespace vilog::lidar
