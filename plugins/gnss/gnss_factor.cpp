#include "gnss_factor.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "vilog/manifold.h"
#include "vilog/so3.h"

namespace vilog::gnss {
namespace {

std::vector<std::string> blockNames(const std::string& pose_block,
                                    const std::optional<std::string>& lever_arm_block) {
  std::vector<std::string> names{pose_block};
  if (lever_arm_block) names.push_back(*lever_arm_block);
  return names;
}

}  // namespace

GnssFactor::GnssFactor(KeyframeId keyframe, const std::string& pose_block,
                       const Eigen::Vector3d& p_enu, const Eigen::Matrix3d& sqrt_information,
                       const Eigen::Vector3d& p_b_antenna,
                       const std::optional<std::string>& lever_arm_block)
    : Factor(modality::kGnss, keyframe, 3, blockNames(pose_block, lever_arm_block)),
      p_enu_(p_enu),
      sqrt_information_(sqrt_information),
      p_b_antenna_(p_b_antenna),
      estimates_lever_arm_(lever_arm_block.has_value()) {}

bool GnssFactor::evaluate(const double* const* parameters, double* residuals,
                          double** jacobians) const {
  const double* x = parameters[0];
  const Eigen::Map<const Eigen::Vector3d> p_w_b(x);
  const Eigen::Quaterniond q_w_b(x[6], x[3], x[4], x[5]);
  const Eigen::Vector3d p_b_a =
      estimates_lever_arm_ ? Eigen::Vector3d(parameters[1][0], parameters[1][1], parameters[1][2])
                           : p_b_antenna_;
  const Eigen::Matrix3d R_w_b = q_w_b.normalized().toRotationMatrix();
  const Eigen::Vector3d lever_w = R_w_b * p_b_a;
  const Eigen::Vector3d e = sqrt_information_ * (p_w_b + lever_w - p_enu_);
  if (!e.allFinite()) return false;
  Eigen::Map<Eigen::Vector3d> residual_out(residuals);
  residual_out = e;
  if (jacobians == nullptr) return true;

  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 3, 6> J_tangent;
    J_tangent.leftCols<3>() = sqrt_information_;
    J_tangent.rightCols<3>() = -sqrt_information_ * so3::hat(lever_w);
    Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus_jacobian;
    PoseManifold().minusJacobian(x, minus_jacobian.data());
    Eigen::Map<Eigen::Matrix<double, 3, 7, Eigen::RowMajor>> J_pose(jacobians[0]);
    J_pose = J_tangent * minus_jacobian;
  }
  if (estimates_lever_arm_ && jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J_lever(jacobians[1]);
    J_lever = sqrt_information_ * R_w_b;
  }
  return true;
}

std::optional<Eigen::Matrix3d> GnssFactor::squareRootInformation(
    const Eigen::Matrix3d& covariance) {
  if (!covariance.allFinite()) return std::nullopt;
  const double scale = covariance.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return std::nullopt;
  if ((covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    return std::nullopt;
  }
  const Eigen::Matrix3d sym = 0.5 * (covariance + covariance.transpose());
  Eigen::LLT<Eigen::Matrix3d> cov_llt(sym);
  if (cov_llt.info() != Eigen::Success) return std::nullopt;
  // Condition guard: a covariance whose smallest direction is ~0 relative to its largest is
  // numerically not positive definite (its inverse would be meaningless).
  const Eigen::Vector3d diag = cov_llt.matrixL().toDenseMatrix().diagonal();
  if (!(diag.minCoeff() > 1e-12 * std::sqrt(scale))) return std::nullopt;
  const Eigen::Matrix3d information = cov_llt.solve(Eigen::Matrix3d::Identity());
  Eigen::LLT<Eigen::Matrix3d> info_llt(0.5 * (information + information.transpose()));
  if (info_llt.info() != Eigen::Success) return std::nullopt;
  const Eigen::Matrix3d S = info_llt.matrixU();
  if (!S.allFinite()) return std::nullopt;
  return S;
}

}  // namespace vilog::gnss
