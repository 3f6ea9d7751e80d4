#pragma once
#include <Eigen/Core>

#include "preintegration.h"
#include "vilog/factor.h"
#include "vilog/ids.h"

namespace vilog::imu {

/// The IMU pre-integration factor between keyframes i and j (eq. 5), modality 'I', 15-dim:
///   r_θ  = Log(ΔR̃ᵀ R_iᵀ R_j)
///   r_v  = R_iᵀ (v_j − v_i + g^w Δt) − Δṽ
///   r_p  = R_iᵀ (p_j − p_i − v_i Δt + ½ g^w Δt²) − Δp̃
///   r_ba = b_a,j − b_a,i,   r_bg = b_g,j − b_g,i   (bias random walk)
/// with g^w = [0, 0, kGravity] and ΔR̃, Δṽ, Δp̃ the deltas corrected to first order for the
/// biases of i. The residual is whitened, e = S r with S = L⁻¹, Σ = L Lᵀ the pre-integration
/// covariance of [δθ, δv, δp, δb_a, δb_g].
///
/// Blocks: nav/i/pose, nav/i/speed_bias, nav/j/pose, nav/j/speed_bias. The Jacobians are
/// analytic in the tangent spaces (pose [δp, δθ] with the left perturbation q' = Exp(δθ) ⊗ q;
/// speed_bias Euclidean) and mapped to the ambient pose parameters through the pose manifold's
/// MinusJacobian, which is the pseudo-inverse of its PlusJacobian on unit quaternions. The
/// factor belongs to keyframe j.
class ImuFactor final : public Factor {
 public:
  /// Takes a copy of the pre-integration of [t_i, t_j]. Throws std::invalid_argument when its
  /// covariance is not positive definite (e.g. an empty interval).
  ImuFactor(KeyframeId i, KeyframeId j, const Preintegration& preintegration);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

  KeyframeId from() const { return i_; }
  KeyframeId to() const { return j_; }
  const Preintegration& preintegration() const { return pre_; }
  /// S, with Sᵀ S = Σ⁻¹.
  const Eigen::Matrix<double, 15, 15>& sqrtInformation() const { return sqrt_information_; }

 private:
  KeyframeId i_;
  KeyframeId j_;
  Preintegration pre_;
  Eigen::Matrix<double, 15, 15> sqrt_information_;
};

/// The initial prior on the first keyframe (modality 'P', 15-dim), around its value x̄ at the
/// time the prior is made:
///   r_p = p − p̄, r_θ = Log(R R̄ᵀ) (world-frame rotation error: x, y ≈ the tilt, z the yaw),
///   r_v = v − v̄, r_ba = b_a − b̄_a, r_bg = b_g − b̄_g,
/// each divided by its standard deviation (a loose one on the tilt, which gravity makes
/// observable). On position and yaw nothing observes them before GNSS: the prior fixes the
/// gauge of the odometry frame (its yaw is 0 by the static initialisation's convention, not
/// the true heading), and the heading alignment re-expresses it with the rest of the
/// marginalisation prior. Not too loose (10 m, 10°): a gauge held at 100 m / 180° leaves the
/// window's normal equations so ill-conditioned (1e-4 against 1e10) that undamped LM steps
/// moved the whole static start by metres (measured with an initial radius of 1e9). Not too
/// tight either: over-confidence in the dead-reckoned frame once made the first GNSS fixes
/// after the alignment look inconsistent (then the dead reckoning drifted by metres).
/// Blocks nav/k/pose, nav/k/speed_bias.
class ImuPriorFactor final : public Factor {
 public:
  /// Standard deviations of the prior, each > 0.
  struct Sigmas {
    double position_m = 10.0;
    double roll_pitch_rad = 0.0872664625997165;  // 5°
    double yaw_rad = 0.174532925199433;          // 10°
    double velocity_mps = 0.1;
    double bias_accel = 0.05;
    double bias_gyro = 0.002;
  };

  ImuPriorFactor(KeyframeId k, const NavState& mean, const Sigmas& sigmas);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  NavState mean_;
  Eigen::Matrix<double, 15, 1> inv_sigma_;
};

}  // namespace vilog::imu
