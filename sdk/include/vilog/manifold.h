#pragma once
#include "vilog/export.h"

namespace vilog {

/// The kind of manifold of a state block. Every block of the registry has one; the kernel maps
/// each to one shared ceres::Manifold (never owned by a ceres::Problem).
///   kEuclidean  R^n, Plus(x, d) = x + d.
///   kSO3        unit quaternion stored x, y, z, w (Eigen's order), tangent 3:
///               Plus(q, δθ) = Exp(δθ) ⊗ q (left perturbation, full rotation angle).
///   kPose       [p (3), q (4, x y z w)], tangent [δp (3), δθ (3)]:
///               p' = p + δp, q' = Exp(δθ) ⊗ q. This is the `nav/<kf>/pose` layout.
enum class ManifoldKind { kEuclidean, kSO3, kPose };

/// The manifold operations on raw arrays, the contract of ceres::Manifold (which the SDK does
/// not include): Jacobians are row-major, PlusJacobian(x) = ∂Plus(x, δ)/∂δ at δ = 0
/// (ambient × tangent) and MinusJacobian(x) = ∂Minus(y, x)/∂y at y = x (tangent × ambient).
/// Minus(y, x) = Log(y ⊗ x⁻¹) on the rotation part, y − x elsewhere.
class VILOG_API Manifold {
 public:
  virtual ~Manifold();
  virtual int ambientSize() const = 0;
  virtual int tangentSize() const = 0;
  virtual bool plus(const double* x, const double* delta, double* x_plus_delta) const = 0;
  virtual bool plusJacobian(const double* x, double* jacobian) const = 0;
  virtual bool minus(const double* y, const double* x, double* y_minus_x) const = 0;
  virtual bool minusJacobian(const double* x, double* jacobian) const = 0;
};

/// Unit quaternion (x, y, z, w), left perturbation with the full rotation angle. Not Ceres'
/// EigenQuaternionManifold, whose tangent is half the angle and on the right.
class VILOG_API SO3Manifold final : public Manifold {
 public:
  int ambientSize() const override { return 4; }
  int tangentSize() const override { return 3; }
  bool plus(const double* q, const double* delta, double* q_plus_delta) const override;
  bool plusJacobian(const double* q, double* jacobian) const override;
  bool minus(const double* y, const double* x, double* y_minus_x) const override;
  bool minusJacobian(const double* x, double* jacobian) const override;
};

/// R^n.
class VILOG_API EuclideanManifold final : public Manifold {
 public:
  explicit EuclideanManifold(int size) : size_(size) {}
  int ambientSize() const override { return size_; }
  int tangentSize() const override { return size_; }
  bool plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool plusJacobian(const double* x, double* jacobian) const override;
  bool minus(const double* y, const double* x, double* y_minus_x) const override;
  bool minusJacobian(const double* x, double* jacobian) const override;

 private:
  int size_;
};

/// [p, q]: R^3 × SO3Manifold, tangent [δp, δθ].
class VILOG_API PoseManifold final : public Manifold {
 public:
  int ambientSize() const override { return 7; }
  int tangentSize() const override { return 6; }
  bool plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool plusJacobian(const double* x, double* jacobian) const override;
  bool minus(const double* y, const double* x, double* y_minus_x) const override;
  bool minusJacobian(const double* x, double* jacobian) const override;
};

/// Ambient size of a block of the given kind (`euclidean_size` for kEuclidean).
VILOG_API int ambientSize(ManifoldKind kind, int euclidean_size);
/// Tangent size of a block of the given kind (`euclidean_size` for kEuclidean).
VILOG_API int tangentSize(ManifoldKind kind, int euclidean_size);

}  // namespace vilog
