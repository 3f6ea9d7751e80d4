#pragma once
#include <string>

#include "vilog/export.h"
#include "vilog/factor.h"
#include "vilog/pose.h"

namespace vilog {

/// The initial-guess prior of an estimated sensor extrinsic T_b_s (a pose block, ManifoldKind
/// kPose: p, then q as x, y, z, w), added once by the sensor that owns the block:
///   e = [ (p − p₀) / σ_p ;  Log(q ⊗ q₀⁻¹) / σ_θ ]      (6 rows; left perturbation, as SO3Manifold)
/// Modality P: never culled, on no keyframe; it stays for the run (a calibration block is never
/// marginalised), so its information is counted once. The kernel reads σ_p and σ_θ off this
/// factor's Jacobian to scale the block's observability (DESIGN.md, eq. 18). Shared by the camera
/// and LiDAR plugins.
class VILOG_API ExtrinsicPrior final : public Factor {
 public:
  /// σ_p in metres and σ_θ in radians, both > 0.
  ExtrinsicPrior(const std::string& block, const Pose& T_b_s_prior, double sigma_p_m,
                 double sigma_rad);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Pose prior_;
  double inverse_sigma_p_;
  double inverse_sigma_rad_;
};

/// The prior of a scalar calibration block (a time offset, s): e = (x − x₀) / σ. Modality P, on
/// no keyframe, added once.
class VILOG_API ScalarPrior final : public Factor {
 public:
  ScalarPrior(const std::string& block, double prior, double sigma);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  double prior_;
  double inverse_sigma_;
};

}  // namespace vilog
