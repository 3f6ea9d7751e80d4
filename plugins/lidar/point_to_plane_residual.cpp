#include "point_to_plane_residual.h"

#include <Eigen/Geometry>

#include "vilog/manifold.h"

namespace vilog::lidar {

double pointToPlaneResidual(const Pose& T_j_i, const Eigen::Vector3d& p_i, const Eigen::Vector3d& n_j,
                            double d_j, Eigen::Matrix<double, 1, 6>* J_tangent) {
  const Eigen::Vector3d Rp = T_j_i.q * p_i;
  if (J_tangent) {
    J_tangent->leftCols<3>() = n_j.transpose();
    J_tangent->rightCols<3>() = Rp.cross(n_j).transpose();
  }
  return n_j.dot(Rp + T_j_i.p) + d_j;
}

Eigen::Matrix<double, 1, 7> ambientPoseJacobian(const Eigen::Matrix<double, 1, 6>& J_tangent, const double* pose) {
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus;
  PoseManifold().minusJacobian(pose, minus.data());
  return J_tangent * minus;
}

}  // namespace vilog::lidar
