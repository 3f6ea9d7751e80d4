#include "state/held_directions_manifold.h"

#include <stdexcept>

#include <Eigen/QR>

namespace vilog::kernel {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

HeldDirectionsManifold::HeldDirectionsManifold(const ceres::Manifold& base,
                                               Eigen::MatrixXd free_basis)
    : base_(base), basis_(std::move(free_basis)) {
  if (basis_.rows() != base_.TangentSize() || basis_.cols() < 1 ||
      basis_.cols() > basis_.rows()) {
    throw std::invalid_argument("held-directions manifold: the free basis must have the base's "
                                "tangent size rows and 1 to that many columns");
  }
  inverse_ = basis_.completeOrthogonalDecomposition().pseudoInverse();
}

bool HeldDirectionsManifold::Plus(const double* x, const double* delta,
                                  double* x_plus_delta) const {
  const Eigen::VectorXd full = basis_ * Eigen::Map<const Eigen::VectorXd>(delta, basis_.cols());
  return base_.Plus(x, full.data(), x_plus_delta);
}

bool HeldDirectionsManifold::PlusJacobian(const double* x, double* jacobian) const {
  RowMatrix base(base_.AmbientSize(), base_.TangentSize());
  if (!base_.PlusJacobian(x, base.data())) return false;
  Eigen::Map<RowMatrix>(jacobian, base_.AmbientSize(), basis_.cols()) = base * basis_;
  return true;
}

bool HeldDirectionsManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::VectorXd full(base_.TangentSize());
  if (!base_.Minus(y, x, full.data())) return false;
  Eigen::Map<Eigen::VectorXd>(y_minus_x, basis_.cols()) = inverse_ * full;
  return true;
}

bool HeldDirectionsManifold::MinusJacobian(const double* x, double* jacobian) const {
  RowMatrix base(base_.TangentSize(), base_.AmbientSize());
  if (!base_.MinusJacobian(x, base.data())) return false;
  Eigen::Map<RowMatrix>(jacobian, basis_.cols(), base_.AmbientSize()) = inverse_ * base;
  return true;
}

}  // namespace vilog::kernel
