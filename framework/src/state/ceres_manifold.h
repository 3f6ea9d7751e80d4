#pragma once
#include <map>
#include <memory>
#include <mutex>

#include <ceres/manifold.h>

#include "vilog/manifold.h"

namespace vilog::kernel {

/// A ceres::Manifold that forwards every operation to one of the SDK's manifolds
/// (vilog/manifold.h), so that Ceres, the GradientChecker and the plugins' own code use one and
/// the same Plus/Minus convention (left perturbation, full rotation angle). Jacobians are
/// row-major, as both contracts say. Instances are shared by every block of their kind and are
/// owned by a ManifoldSet, never by a ceres::Problem.
class CeresManifold final : public ceres::Manifold {
 public:
  CeresManifold(ManifoldKind kind, std::unique_ptr<const vilog::Manifold> manifold);

  int AmbientSize() const override { return ambient_size_; }
  int TangentSize() const override { return tangent_size_; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  /// ambient_matrix (num_rows × ambient, row-major) · PlusJacobian(x) into tangent_matrix
  /// (num_rows × tangent, row-major); a plain copy for Euclidean blocks.
  bool RightMultiplyByPlusJacobian(const double* x, int num_rows, const double* ambient_matrix,
                                   double* tangent_matrix) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

  /// The kind of blocks this manifold serves.
  ManifoldKind kind() const { return kind_; }
  /// The SDK manifold it forwards to.
  const vilog::Manifold& sdk() const { return *manifold_; }

 private:
  ManifoldKind kind_;
  std::unique_ptr<const vilog::Manifold> manifold_;
  int ambient_size_;
  int tangent_size_;
};

/// One shared CeresManifold per kind (kSO3, kPose, and kEuclidean per size) for a run. The set
/// owns them; a ceres::Problem that uses them must be built with
/// `manifold_ownership = DO_NOT_TAKE_OWNERSHIP` (see problem_options.h) and must not outlive
/// the set. Returned pointers stay valid for the set's life. Thread-safe: a Euclidean manifold
/// of a new size is created under a lock on first request.
class ManifoldSet {
 public:
  ManifoldSet();
  ManifoldSet(const ManifoldSet&) = delete;
  ManifoldSet& operator=(const ManifoldSet&) = delete;

  /// The shared manifold of `kind` (`euclidean_size` is used for kEuclidean only, and must be
  /// ≥ 1; std::invalid_argument otherwise).
  CeresManifold* get(ManifoldKind kind, int euclidean_size) const;

  CeresManifold* so3() const { return so3_.get(); }
  CeresManifold* pose() const { return pose_.get(); }
  /// R^size, size ≥ 1 (std::invalid_argument otherwise).
  CeresManifold* euclidean(int size) const;

 private:
  std::unique_ptr<CeresManifold> so3_;
  std::unique_ptr<CeresManifold> pose_;
  mutable std::mutex mutex_;
  mutable std::map<int, std::unique_ptr<CeresManifold>> euclidean_;
};

}  // namespace vilog::kernel
