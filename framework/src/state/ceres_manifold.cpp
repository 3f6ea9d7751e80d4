#include "state/ceres_manifold.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace vilog::kernel {

CeresManifold::CeresManifold(ManifoldKind kind, std::unique_ptr<const vilog::Manifold> manifold)
    : kind_(kind), manifold_(std::move(manifold)) {
  if (!manifold_) throw std::invalid_argument("CeresManifold: null SDK manifold");
  ambient_size_ = manifold_->ambientSize();
  tangent_size_ = manifold_->tangentSize();
}

bool CeresManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  return manifold_->plus(x, delta, x_plus_delta);
}

bool CeresManifold::PlusJacobian(const double* x, double* jacobian) const {
  return manifold_->plusJacobian(x, jacobian);
}

bool CeresManifold::RightMultiplyByPlusJacobian(const double* x, int num_rows,
                                                const double* ambient_matrix,
                                                double* tangent_matrix) const {
  if (num_rows == 0) return true;
  if (kind_ == ManifoldKind::kEuclidean) {
    std::copy(ambient_matrix, ambient_matrix + num_rows * ambient_size_, tangent_matrix);
    return true;
  }
  // The rotation kinds are at most 7 × 6 (kPose): a stack buffer; anything larger takes
  // Ceres' generic path.
  constexpr int kMaxAmbient = 7;
  constexpr int kMaxTangent = 6;
  if (ambient_size_ > kMaxAmbient || tangent_size_ > kMaxTangent) {
    return ceres::Manifold::RightMultiplyByPlusJacobian(x, num_rows, ambient_matrix,
                                                        tangent_matrix);
  }
  using PlusJacobianMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic,
                                           Eigen::RowMajor, kMaxAmbient, kMaxTangent>;
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  PlusJacobianMatrix plus_jacobian(ambient_size_, tangent_size_);
  if (!manifold_->plusJacobian(x, plus_jacobian.data())) return false;
  Eigen::Map<const RowMajor> ambient(ambient_matrix, num_rows, ambient_size_);
  Eigen::Map<RowMajor> tangent(tangent_matrix, num_rows, tangent_size_);
  tangent.noalias() = ambient * plus_jacobian;
  return true;
}

bool CeresManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  return manifold_->minus(y, x, y_minus_x);
}

bool CeresManifold::MinusJacobian(const double* x, double* jacobian) const {
  return manifold_->minusJacobian(x, jacobian);
}

ManifoldSet::ManifoldSet()
    : so3_(std::make_unique<CeresManifold>(ManifoldKind::kSO3,
                                           std::make_unique<SO3Manifold>())),
      pose_(std::make_unique<CeresManifold>(ManifoldKind::kPose,
                                            std::make_unique<PoseManifold>())) {}

CeresManifold* ManifoldSet::get(ManifoldKind kind, int euclidean_size) const {
  switch (kind) {
    case ManifoldKind::kSO3: return so3();
    case ManifoldKind::kPose: return pose();
    case ManifoldKind::kEuclidean: break;
  }
  return euclidean(euclidean_size);
}

CeresManifold* ManifoldSet::euclidean(int size) const {
  if (size < 1) {
    throw std::invalid_argument("Euclidean manifold size must be >= 1, got " +
                                std::to_string(size));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = euclidean_[size];
  if (!slot) {
    slot = std::make_unique<CeresManifold>(ManifoldKind::kEuclidean,
                                           std::make_unique<EuclideanManifold>(size));
  }
  return slot.get();
}

}  // namespace vilog::kernel
