#include "vilog/factors/extrinsic_prior.h"

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "vilog/manifold.h"
#include "vilog/so3.h"

namespace vilog {

ExtrinsicPrior::ExtrinsicPrior(const std::string& block, const Pose& T_b_s_prior, double sigma_p_m,
                               double sigma_rad)
    : Factor(modality::kPrior, kNoKeyframe, 6, std::vector<std::string>{block}),
      prior_(T_b_s_prior),
      inverse_sigma_p_(1.0 / sigma_p_m),
      inverse_sigma_rad_(1.0 / sigma_rad) {}

bool ExtrinsicPrior::evaluate(const double* const* parameters, double* residuals,
                              double** jacobians) const {
  const double* x = parameters[0];
  const Eigen::Map<const Eigen::Vector3d> p(x);
  const Eigen::Quaterniond q = Eigen::Quaterniond(x[6], x[3], x[4], x[5]).normalized();
  const Eigen::Vector3d phi = so3::log(q * prior_.q.conjugate());
  Eigen::Map<Eigen::Matrix<double, 6, 1>> e(residuals);
  e.head<3>() = inverse_sigma_p_ * (p - prior_.p);
  e.tail<3>() = inverse_sigma_rad_ * phi;
  if (!e.allFinite()) return false;
  if (jacobians == nullptr || jacobians[0] == nullptr) return true;
  // Tangent [δp, δθ] with q = Exp(δθ) ⊗ q̂: Log(Exp(δθ) ⊗ q̂ ⊗ q₀⁻¹) ≈ φ + J_l⁻¹(φ) δθ.
  Eigen::Matrix<double, 6, 6> J_tangent = Eigen::Matrix<double, 6, 6>::Zero();
  J_tangent.topLeftCorner<3, 3>() = inverse_sigma_p_ * Eigen::Matrix3d::Identity();
  J_tangent.bottomRightCorner<3, 3>() = inverse_sigma_rad_ * so3::leftJacobianInverse(phi);
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus_jacobian;
  PoseManifold().minusJacobian(x, minus_jacobian.data());
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobians[0]);
  J = J_tangent * minus_jacobian;
  return true;
}

ScalarPrior::ScalarPrior(const std::string& block, double prior, double sigma)
    : Factor(modality::kPrior, kNoKeyframe, 1, std::vector<std::string>{block}),
      prior_(prior),
      inverse_sigma_(1.0 / sigma) {}

bool ScalarPrior::evaluate(const double* const* parameters, double* residuals,
                           double** jacobians) const {
  residuals[0] = inverse_sigma_ * (parameters[0][0] - prior_);
  if (!std::isfinite(residuals[0])) return false;
  if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = inverse_sigma_;
  return true;
}

}  // namespace vilog
