#include "depth_prior_factor.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace vilog::camera {

DepthPriorFactor::DepthPriorFactor(const std::string& feature_block, KeyframeId anchor, double depth_m,
                                   double sigma_m)
    : Factor(modality::kVisual, anchor, 1, std::vector<std::string>{feature_block}),
      lambda_(1.0 / depth_m),
      sigma_lambda_(sigma_m / (depth_m * depth_m)) {
  if (!(depth_m > 0.0) || !std::isfinite(depth_m) || !(sigma_m > 0.0) || !std::isfinite(sigma_m) ||
      !std::isfinite(sigma_lambda_) || !(sigma_lambda_ > 0.0)) {
    throw std::invalid_argument("depth prior on '" + feature_block +
                                "': depth and sigma must be finite and > 0");
  }
}

bool DepthPriorFactor::evaluate(const double* const* parameters, double* residuals,
                                double** jacobians) const {
  residuals[0] = (parameters[0][0] - lambda_) / sigma_lambda_;
  if (!std::isfinite(residuals[0])) return false;
  if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = 1.0 / sigma_lambda_;
  return true;
}

CameraDepth cameraDepthAlongRay(double depth_m, double sigma_m, const Eigen::Vector2d& bearing) {
  const double norm = std::sqrt(1.0 + bearing.squaredNorm());
  return CameraDepth{depth_m / norm, sigma_m / norm};
}

BodyRay cameraRayInBody(const Pose& T_k_c, const Eigen::Vector2d& bearing) {
  BodyRay ray;
  ray.origin_k = T_k_c.p;
  ray.direction_k = (T_k_c.q * Eigen::Vector3d(bearing.x(), bearing.y(), 1.0)).normalized();
  return ray;
}

}  // namespace vilog::camera
