#pragma once
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vilog/factor.h"
#include "vilog/manifold.h"
#include "vilog/pose.h"

namespace vilog::kernel {

/// The linear prior the marginalisation of a keyframe leaves on the blocks it connected to
/// (modality 'P', owned by the kernel, never culled):
///   e = A · (x ⊖ x₀) + e₀
/// with x ⊖ x₀ = Manifold::minus(x, x₀) per block (the tangent space: for a rotation
/// Log(q ⊗ q₀⁻¹)), stacked in the order of blocks(); x₀ the FIXED linearisation point; A = Λ^½Uᵀ
/// and e₀ = Λ^-½Uᵀ g* from the eigen-decomposition of the Schur complement (H*, g*) with the
/// small eigenvalues dropped (squareRootForm): ½‖e‖² is the marginal cost, to first order.
/// Jacobians: ∂e/∂δ = A · blockdiag(∂(x ⊖ x₀)/∂δ) — I for Euclidean parts, Jl⁻¹(x ⊖ x₀) for
/// rotations (left perturbation) — returned in ambient form through MinusJacobian(x), so that
/// Ceres' product with PlusJacobian(x) gives the tangent Jacobian back.
class MarginalizationPrior final : public Factor {
 public:
  /// One block of the prior: its name, kind, sizes and linearisation point.
  struct Block {
    std::string name;
    ManifoldKind kind = ManifoldKind::kEuclidean;
    int ambient_size = 0;
    int tangent_size = 0;
    std::vector<double> x0;
  };

  /// `A` has one column per tangent dimension of `blocks` (in order), as many rows as e₀.
  MarginalizationPrior(KeyframeId keyframe, std::vector<Block> blocks, Eigen::MatrixXd A,
                       Eigen::VectorXd e0);

  bool evaluate(const double* const* parameters, double* residuals,
                double** jacobians) const override;

  const std::vector<Block>& priorBlocks() const { return blocks_; }
  const Eigen::MatrixXd& jacobian() const { return A_; }
  const Eigen::VectorXd& residualAtLinearization() const { return e0_; }

  /// The same prior in a world frame rotated by a yaw and shifted (x_new = T_new_old · x_old):
  /// on every `nav/<kf>/pose` block p₀ → R p₀ + t, q₀ → R q₀, and on every `nav/<kf>/speed_bias`
  /// v₀ → R v₀; the columns of A for δp, δθ and δv are multiplied by Rᵀ, since x ⊖ x₀ rotates by
  /// R for them. The cost of the transformed state under the new prior equals the cost of the old
  /// state under the old one.
  std::shared_ptr<MarginalizationPrior> transformed(const Pose& T_new_old) const;

 private:
  static std::vector<std::string> names(const std::vector<Block>& blocks);
  std::vector<Block> blocks_;
  std::vector<int> offsets_;
  Eigen::MatrixXd A_;
  Eigen::VectorXd e0_;
};

/// Whether `name` is a keyframe's pose block (`nav/<kf>/pose`) or speed-bias block.
bool isNavPoseBlock(const std::string& name);
bool isNavSpeedBiasBlock(const std::string& name);

}  // namespace vilog::kernel
