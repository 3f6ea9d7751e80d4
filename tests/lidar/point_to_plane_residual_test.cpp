#include "point_to_plane_residual.h"

#include <random>

#include <gtest/gtest.h>

#include "vilog/manifold.h"

namespace vilog::lidar {
namespace {

TEST(PointToPlaneResidual, TangentJacobianMatchesCentralDifferencesOnTheManifold) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const PoseManifold manifold;
  for (int trial = 0; trial < 20; ++trial) {
    const Pose T(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 2.0,
                 Eigen::Quaterniond(Eigen::AngleAxisd(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())));
    const Eigen::Vector3d p_i = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 20.0;
    const Eigen::Vector3d n_j = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const double d_j = 5.0 * u(rng);
    Eigen::Matrix<double, 1, 6> J;
    pointToPlaneResidual(T, p_i, n_j, d_j, &J);
    double x[7];
    T.toArray(x);
    const double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      double delta[6] = {0, 0, 0, 0, 0, 0};
      double xp[7], xm[7];
      delta[k] = h;
      manifold.plus(x, delta, xp);
      delta[k] = -h;
      manifold.plus(x, delta, xm);
      const double numeric = (pointToPlaneResidual(Pose::fromArray(xp), p_i, n_j, d_j) -
                              pointToPlaneResidual(Pose::fromArray(xm), p_i, n_j, d_j)) / (2 * h);
      EXPECT_NEAR(J(k), numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << "trial " << trial << " column " << k;
    }
    // The ambient Jacobian maps back onto the tangent one through PlusJacobian.
    Eigen::Matrix<double, 7, 6, Eigen::RowMajor> plus;
    manifold.plusJacobian(x, plus.data());
    const Eigen::Matrix<double, 1, 6> back = ambientPoseJacobian(J, x) * plus;
    EXPECT_LT((back - J).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(PointToPlaneResidual, VanishesAtTheTruthAndMeasuresTheOffset) {
  const Pose T_j_i(Eigen::Vector3d(0.7, -0.2, 0.05), Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d(0.1, 0.2, 1).normalized())));
  const Eigen::Vector3d n_j = Eigen::Vector3d(1, 2, 0.5).normalized();
  const double d_j = -4.0;
  // A point of the plane n_j·x + d_j = 0, expressed in frame i.
  const Eigen::Vector3d x_j = -d_j * n_j + n_j.unitOrthogonal() * 3.0;
  const Eigen::Vector3d p_i = T_j_i.inverse() * x_j;
  EXPECT_NEAR(pointToPlaneResidual(T_j_i, p_i, n_j, d_j), 0.0, 1e-12);
  Pose shifted = T_j_i;
  shifted.p += 0.03 * n_j;
  EXPECT_NEAR(pointToPlaneResidual(shifted, p_i, n_j, d_j), 0.03, 1e-12);
}

}  // namespace
}  // namespace vilog::lidar
