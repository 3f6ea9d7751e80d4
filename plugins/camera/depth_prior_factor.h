#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>

#include "vilog/factor.h"
#include "vilog/ids.h"
#include "vilog/pose.h"

namespace vilog::camera {

/// The LiDAR depth of a feature (the `depth_provider` service, DESIGN.md services) as a prior on
/// its inverse depth λ = 1/Z (Z in the anchor's camera frame), issue 12: not a fixed value, so
/// the reprojections still move the feature when they disagree with the LiDAR:
///   e = (λ − 1/Z_m) / σ_λ,   σ_λ = σ_Z / Z_m²
/// Modality 'V' (it is the camera's view of the feature), one residual, one block
/// (feat/<cam>/<id>, λ), belonging to the feature's anchor keyframe (the frame that saw it and
/// whose ray was cast). ∂e/∂λ = 1/σ_λ.
///
/// First order: σ_λ is the linearisation of λ = 1/Z at Z_m. The neglected term is relative
/// (σ_Z/Z)²: the LiDAR's σ is centimetres against depths of metres (σ_Z/Z of 1 % at most in the
/// suite, the plugin refuses answers with σ_Z/Z above kMaxRelativeSigma = 0.2 where the Gaussian
/// in λ would be visibly skewed), so the bias of 1/Z_m as a mean of λ (σ_Z²/Z³) is below 1e-4 of
/// λ and the σ below 1 % off: first order is fine.
class DepthPriorFactor final : public Factor {
 public:
  /// The largest σ_Z / Z a prior is made for (CameraPlugin): beyond it first order is not fine.
  static constexpr double kMaxRelativeSigma = 0.2;

  /// `depth_m` Z_m and `sigma_m` σ_Z, both in the anchor's camera frame (cameraDepthAlongRay()).
  /// Throws std::invalid_argument (naming the feature) unless both are finite and > 0.
  DepthPriorFactor(const std::string& feature_block, KeyframeId anchor, double depth_m, double sigma_m);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

  double inverseDepth() const { return lambda_; }
  double sigmaInverseDepth() const { return sigma_lambda_; }

 private:
  double lambda_;
  double sigma_lambda_;
};

/// A depth along a camera ray (the service's answer) as the camera-frame Z and its σ.
///   depth_m, sigma_m   distance along the unit ray from the camera centre (and its σ)
///   bearing            the undistorted observation (x, y) = (X/Z, Y/Z) of that ray
/// The point is depth_m · m/|m|, m = (x, y, 1), so Z = depth_m / |m| and σ_Z = sigma_m / |m|
/// (a ray through the image corner of urban's camera, |m| ≈ 1.2, is 20 % longer than its Z).
struct CameraDepth {
  double z_m = 0.0;
  double sigma_m = 0.0;
};
CameraDepth cameraDepthAlongRay(double depth_m, double sigma_m, const Eigen::Vector2d& bearing);

/// The ray of camera observation `bearing` (undistorted x, y), put into the body frame b_k of a
/// keyframe k: origin_k the camera centre, direction_k the unit direction. T_k_c is the
/// camera's pose in b_k: T_b_c for the anchor keyframe itself, T_k_a · T_b_c for another
/// keyframe k (T_k_a the anchor's body pose in b_k), as when the LiDAR's map is at a keyframe
/// near the anchor's time rather than at the anchor.
struct BodyRay {
  Eigen::Vector3d origin_k = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_k = Eigen::Vector3d::UnitX();
};
BodyRay cameraRayInBody(const Pose& T_k_c, const Eigen::Vector2d& bearing);

}  // namespace vilog::camera
