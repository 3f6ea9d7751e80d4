#include "vilog/manifold.h"

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vilog/so3.h"

namespace vilog {
namespace {

using ConstQuat = Eigen::Map<const Eigen::Quaterniond>;
using Quat = Eigen::Map<Eigen::Quaterniond>;
using RowMajor43 = Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>>;
using RowMajor34 = Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>;

bool finite(const double* x, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) return false;
  }
  return true;
}

// q' = Exp(δθ) ⊗ q. With Exp(δθ) ≈ [δθ/2, 1] (vector, scalar), the Hamilton product gives
// ∂q'/∂δθ at 0 = ½ [qw I − [qv]×; −qvᵀ] (rows x, y, z, w).
void so3PlusJacobian(const double* q, double* jacobian) {
  const Eigen::Vector3d qv(q[0], q[1], q[2]);
  const double qw = q[3];
  RowMajor43 J(jacobian);
  J.topRows<3>() = 0.5 * (qw * Eigen::Matrix3d::Identity() - so3::hat(qv));
  J.bottomRows<1>() = -0.5 * qv.transpose();
}

// Minus(y, x) = Log(y ⊗ x⁻¹). At y = x, y ⊗ x⁻¹ ≈ [δ/2, 1] and Log ≈ 2·vec, so
// ∂/∂y = 2 · (rows x, y, z of the right-multiplication matrix of x⁻¹).
void so3MinusJacobian(const double* x, double* jacobian) {
  // Right multiplication by r = x⁻¹ = [−xv, xw]: (y ⊗ r).vec = rw yv + yw rv + yv × rv
  //                                             = (rw I − [rv]×) yv + rv yw.
  const Eigen::Vector3d rv(-x[0], -x[1], -x[2]);
  const double rw = x[3];
  RowMajor34 J(jacobian);
  J.leftCols<3>() = 2.0 * (rw * Eigen::Matrix3d::Identity() - so3::hat(rv));
  J.rightCols<1>() = 2.0 * rv;
}

}  // namespace

Manifold::~Manifold() = default;

bool SO3Manifold::plus(const double* q, const double* delta, double* q_plus_delta) const {
  if (!finite(delta, 3)) return false;
  const Eigen::Vector3d d(delta[0], delta[1], delta[2]);
  Quat out(q_plus_delta);
  out = (so3::exp(d) * ConstQuat(q)).normalized();
  return true;
}

bool SO3Manifold::plusJacobian(const double* q, double* jacobian) const {
  so3PlusJacobian(q, jacobian);
  return true;
}

bool SO3Manifold::minus(const double* y, const double* x, double* y_minus_x) const {
  const Eigen::Vector3d d = so3::log(ConstQuat(y) * ConstQuat(x).conjugate());
  y_minus_x[0] = d.x();
  y_minus_x[1] = d.y();
  y_minus_x[2] = d.z();
  return true;
}

bool SO3Manifold::minusJacobian(const double* x, double* jacobian) const {
  so3MinusJacobian(x, jacobian);
  return true;
}

bool EuclideanManifold::plus(const double* x, const double* delta, double* x_plus_delta) const {
  for (int i = 0; i < size_; ++i) x_plus_delta[i] = x[i] + delta[i];
  return true;
}

bool EuclideanManifold::plusJacobian(const double*, double* jacobian) const {
  Eigen::Map<Eigen::MatrixXd>(jacobian, size_, size_).setIdentity();
  return true;
}

bool EuclideanManifold::minus(const double* y, const double* x, double* y_minus_x) const {
  for (int i = 0; i < size_; ++i) y_minus_x[i] = y[i] - x[i];
  return true;
}

bool EuclideanManifold::minusJacobian(const double*, double* jacobian) const {
  Eigen::Map<Eigen::MatrixXd>(jacobian, size_, size_).setIdentity();
  return true;
}

bool PoseManifold::plus(const double* x, const double* delta, double* x_plus_delta) const {
  for (int i = 0; i < 3; ++i) x_plus_delta[i] = x[i] + delta[i];
  return SO3Manifold().plus(x + 3, delta + 3, x_plus_delta + 3);
}

bool PoseManifold::plusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topLeftCorner<3, 3>().setIdentity();
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> Jq;
  so3PlusJacobian(x + 3, Jq.data());
  J.bottomRightCorner<4, 3>() = Jq;
  return true;
}

bool PoseManifold::minus(const double* y, const double* x, double* y_minus_x) const {
  for (int i = 0; i < 3; ++i) y_minus_x[i] = y[i] - x[i];
  return SO3Manifold().minus(y + 3, x + 3, y_minus_x + 3);
}

bool PoseManifold::minusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topLeftCorner<3, 3>().setIdentity();
  Eigen::Matrix<double, 3, 4, Eigen::RowMajor> Jq;
  so3MinusJacobian(x + 3, Jq.data());
  J.bottomRightCorner<3, 4>() = Jq;
  return true;
}

int ambientSize(ManifoldKind kind, int euclidean_size) {
  switch (kind) {
    case ManifoldKind::kSO3: return 4;
    case ManifoldKind::kPose: return 7;
    case ManifoldKind::kEuclidean: break;
  }
  return euclidean_size;
}

int tangentSize(ManifoldKind kind, int euclidean_size) {
  switch (kind) {
    case ManifoldKind::kSO3: return 3;
    case ManifoldKind::kPose: return 6;
    case ManifoldKind::kEuclidean: break;
  }
  return euclidean_size;
}

}  // namespace vilog
