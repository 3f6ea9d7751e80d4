#include "zero_rotation_factor.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "vilog/manifold.h"
#include "vilog/so3.h"
#include "vilog/state_names.h"

namespace vilog::imu {

ZeroRotationFactor::ZeroRotationFactor(KeyframeId i, KeyframeId j, double sigma_rad)
    : Factor(modality::kImu, j, 3, {state_names::navPose(i), state_names::navPose(j)}),
      i_(i),
      j_(j),
      sigma_(sigma_rad) {
  if (!(sigma_rad > 0.0) || !std::isfinite(sigma_rad)) {
    throw std::invalid_argument("ZeroRotationFactor: sigma must be a positive number");
  }
}

bool ZeroRotationFactor::evaluate(const double* const* parameters, double* residuals,
                                  double** jacobians) const {
  const Eigen::Quaterniond q_i = Eigen::Quaterniond(parameters[0][6], parameters[0][3],
                                                    parameters[0][4], parameters[0][5]).normalized();
  const Eigen::Quaterniond q_j = Eigen::Quaterniond(parameters[1][6], parameters[1][3],
                                                    parameters[1][4], parameters[1][5]).normalized();
  const Eigen::Vector3d r = so3::log(q_i.conjugate() * q_j);
  if (!r.allFinite()) return false;
  Eigen::Map<Eigen::Vector3d> e(residuals);
  e = r / sigma_;
  if (jacobians == nullptr) return true;
  const Eigen::Matrix3d D = so3::rightJacobianInverse(r) * q_j.toRotationMatrix().transpose() / sigma_;
  for (int b = 0; b < 2; ++b) {
    if (jacobians[b] == nullptr) continue;
    Eigen::Matrix<double, 3, 6> J_tangent = Eigen::Matrix<double, 3, 6>::Zero();
    J_tangent.rightCols<3>() = b == 0 ? Eigen::Matrix3d(-D) : D;
    Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus;
    if (!PoseManifold().minusJacobian(parameters[b], minus.data())) return false;
    Eigen::Map<Eigen::Matrix<double, 3, 7, Eigen::RowMajor>> J(jacobians[b]);
    J = J_tangent * minus;
  }
  return true;
}

}  // namespace vilog::imu
