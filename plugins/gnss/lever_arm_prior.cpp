#include "lever_arm_prior.h"

#include <vector>

namespace vilog::gnss {

LeverArmPrior::LeverArmPrior(const std::string& block, const Eigen::Vector3d& prior, double sigma_m)
    : Factor(modality::kPrior, kNoKeyframe, 3, std::vector<std::string>{block}),
      prior_(prior),
      inverse_sigma_(1.0 / sigma_m) {}

bool LeverArmPrior::evaluate(const double* const* parameters, double* residuals,
                             double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> value(parameters[0]);
  const Eigen::Vector3d e = inverse_sigma_ * (value - prior_);
  if (!e.allFinite()) return false;
  Eigen::Map<Eigen::Vector3d> residual_out(residuals);
  residual_out = e;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(jacobians[0]);
    J = inverse_sigma_ * Eigen::Matrix3d::Identity();
  }
  return true;
}

}  // namespace vilog::gnss
