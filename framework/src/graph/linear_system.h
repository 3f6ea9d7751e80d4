#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vilog/factor.h"

namespace vilog::kernel {

class StateRegistryImpl;

/// A dense Gauss-Newton system in the tangent space of an ordered list of blocks:
/// H = Σ Jᵀ J, g = Σ Jᵀ e over the factors, with e the whitened residual and J = ∂e/∂δ the
/// tangent Jacobian (the ambient Jacobian times the block's PlusJacobian). Block i occupies
/// rows/columns [offsets[i], offsets[i] + tangent_sizes[i]).
struct LinearSystem {
  std::vector<std::string> blocks;
  std::vector<int> offsets;
  std::vector<int> tangent_sizes;
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  int dim() const { return static_cast<int>(g.size()); }
};

/// Linearises `factors` at the registry's current values over the blocks `order`. Blocks a
/// factor touches that are not in `order` are held fixed (their columns are dropped). A factor
/// whose evaluation fails is skipped and counted in the return value (0: all linearised).
/// Exceptions of a factor propagate.
int linearize(const std::vector<const Factor*>& factors, const StateRegistryImpl& registry,
              const std::vector<std::string>& order, LinearSystem& out);

/// The inverse of a symmetric positive semi-definite matrix through its eigen-decomposition,
/// eigenvalues at or below `threshold` treated as zero (a pseudo-inverse, as VINS-Mono does).
Eigen::MatrixXd pseudoInverseSymmetric(const Eigen::MatrixXd& H, double threshold);

/// Eliminates the first `m` dimensions of (H, g): H* = H_rr − H_rm H_mm⁺ H_mr and
/// g* = g_r − H_rm H_mm⁺ g_m (the Schur complement, the marginal information of the rest).
void schurComplement(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, int m, double threshold,
                     Eigen::MatrixXd& H_reduced, Eigen::VectorXd& g_reduced);

/// The square-root form of the quadratic ½ δᵀ H δ + gᵀ δ: A = Λ^½ Uᵀ and e₀ = Λ^-½ Uᵀ g over the
/// eigenpairs (Λ, U) of H whose eigenvalue exceeds `threshold`, so that ½‖A δ + e₀‖² equals the
/// quadratic up to a constant (in the range of H). A has as many rows as eigenvalues kept.
void squareRootForm(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, double threshold,
                    Eigen::MatrixXd& A, Eigen::VectorXd& e0);

}  // namespace vilog::kernel

namespace vilog::kernel {

/// Eliminates the first `count` blocks of `system` when no two of them are coupled (their
/// off-diagonal blocks of H are zero, e.g. visual features: each one touches keyframes and
/// calibration, never another feature), at the cost of one small pseudo-inverse per block:
/// H* = H_rr − Σ_i H_ri H_ii⁺ H_ir, g* = g_r − Σ_i H_ri H_ii⁺ g_i over the remaining blocks.
/// Returns false (outputs untouched) when two of them are coupled.
bool eliminateUncoupledBlocks(const LinearSystem& system, int count, double threshold,
                              Eigen::MatrixXd& H_reduced, Eigen::VectorXd& g_reduced);

}  // namespace vilog::kernel
