#pragma once
#include <Eigen/Core>
#include <ceres/manifold.h>

namespace vilog::kernel {

/// A block's manifold with some tangent directions held (calibration observability, eq. 18):
/// the tangent is reduced to the free directions B (base tangent × free, columns),
///   Plus(x, δ) = base.Plus(x, B δ),  PlusJacobian = base.PlusJacobian · B,
///   Minus(y, x) = B⁺ base.Minus(y, x),  MinusJacobian = B⁺ · base.MinusJacobian,
/// so the solver cannot move the block along the held directions (Ceres 2.1's SubsetManifold
/// holds coordinates, not directions). The base manifold must outlive it; the graph manager keeps
/// one per held block for the window it is set in (problems do not own manifolds here).
class HeldDirectionsManifold final : public ceres::Manifold {
 public:
  /// `free_basis` has the base's tangent size rows and at least one column of full rank.
  HeldDirectionsManifold(const ceres::Manifold& base, Eigen::MatrixXd free_basis);

  int AmbientSize() const override { return base_.AmbientSize(); }
  int TangentSize() const override { return static_cast<int>(basis_.cols()); }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

 private:
  const ceres::Manifold& base_;
  Eigen::MatrixXd basis_;    // base tangent × free
  Eigen::MatrixXd inverse_;  // free × base tangent: the pseudo-inverse of basis_
};

}  // namespace vilog::kernel
