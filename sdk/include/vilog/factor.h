#pragma once
#include <string>
#include <vector>

#include "vilog/export.h"
#include "vilog/ids.h"

namespace vilog {

/// One factor of the window's graph. A plugin derives from it and implements evaluate().
///
/// The blocks it touches are named (vilog/state_names.h); evaluate() gets their values in that
/// order. The residual it returns is WHITENED, e = S·r with S the square-root information, so
/// that the kernel's D = ‖e‖² (Algorithm 1, line 5) is a χ² variable of `residualDim()` degrees
/// of freedom when the factor is consistent. No robust loss is applied by the factor.
///
/// evaluate() follows ceres::CostFunction::Evaluate: `parameters[i]` points at block i's
/// ambient values; `residuals` has residualDim() entries; `jacobians` is null or has one entry
/// per block, each null or a row-major residualDim() × ambient-size array of ∂e/∂x (with
/// respect to the ambient parameters; an analytic tangent Jacobian is mapped through the
/// manifold's plusJacobian). Returns false on numerical failure (then nothing is used).
/// It must be thread-compatible: const, and giving the same output for the same input.
class VILOG_API Factor {
 public:
  Factor(Modality modality, KeyframeId keyframe, int residual_dim, std::vector<std::string> blocks);
  virtual ~Factor();

  Modality modality() const { return modality_; }
  /// The keyframe the factor belongs to (a frame's factors are judged together by policies).
  KeyframeId keyframe() const { return keyframe_; }
  int residualDim() const { return residual_dim_; }
  const std::vector<std::string>& blocks() const { return blocks_; }

  virtual bool evaluate(const double* const* parameters, double* residuals,
                        double** jacobians) const = 0;

 private:
  Modality modality_;
  KeyframeId keyframe_;
  int residual_dim_;
  std::vector<std::string> blocks_;
};

}  // namespace vilog
