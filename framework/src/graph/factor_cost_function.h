#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <ceres/cost_function.h>

#include "vilog/factor.h"
#include "vilog/state_registry.h"

namespace vilog::kernel {

/// The adapter from a plugin's vilog::Factor to a ceres::CostFunction. The ceres::Problem owns
/// this adapter (the default cost_function_ownership); the adapter holds the factor by
/// shared_ptr, so a plugin object is never deleted by Ceres and lives as long as any Problem
/// that uses it (the shared_ptr's deleter keeps the plugin's library loaded).
///
/// Residual dimension = factor.residualDim(); parameter block sizes = the ambient sizes of the
/// factor's named blocks as the registry has them at construction. Evaluate() forwards to
/// Factor::evaluate() and returns false when the factor does, when it throws (the first
/// message is kept, see evaluationError(): an exception must not cross Ceres), or when any
/// residual or requested Jacobian entry is not finite, including entries the factor left
/// unwritten (outputs are filled with NaN before the call).
class FactorCostFunction final : public ceres::CostFunction {
 public:
  /// Throws std::invalid_argument when `factor` is null, has residualDim() < 1, no blocks, a
  /// block named twice, or a block the registry does not know.
  FactorCostFunction(std::shared_ptr<const Factor> factor, const StateRegistry& registry);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  const std::shared_ptr<const Factor>& factor() const { return factor_; }

  /// The message of the first exception the factor threw during Evaluate(), if any.
  std::optional<std::string> evaluationError() const;
  /// How many Evaluate() calls returned false (factor failure, exception or non-finite output).
  std::uint64_t failedEvaluations() const { return failed_evaluations_.load(); }

 private:
  std::shared_ptr<const Factor> factor_;
  mutable std::atomic<std::uint64_t> failed_evaluations_{0};
  mutable std::mutex error_mutex_;
  mutable std::optional<std::string> evaluation_error_;
};

/// The storage of the factor's blocks in its order, for Problem::AddResidualBlock. Throws
/// std::invalid_argument naming the factor's first block the registry does not know.
std::vector<double*> gatherParameterBlocks(const Factor& factor, StateRegistry& registry);

/// Evaluates `factor` at the registry's current values: residuals (residualDim() entries) and,
/// when `jacobians` is not null, the requested row-major residualDim() × ambient Jacobians.
/// Returns false when the factor returns false or any requested output is not finite or was
/// left unwritten. Throws std::invalid_argument for an unknown block; exceptions of the factor
/// itself propagate (the caller knows which plugin to blame).
bool evaluateFactor(const Factor& factor, const StateRegistry& registry, double* residuals,
                    double** jacobians = nullptr);

/// As above with the factor's blocks already looked up: `parameters` and `ambient_sizes` in the
/// factor's block order (for callers that evaluate many factors over the same blocks).
bool evaluateFactor(const Factor& factor, const double* const* parameters,
                    const int* ambient_sizes, double* residuals, double** jacobians);

/// D = ‖e‖² of the whitened residual at the registry's current values (Algorithm 1, line 5),
/// with no robust loss. +infinity when the evaluation fails (so every policy rejects it).
/// Throws as evaluateFactor().
double squaredWhitenedResidual(const Factor& factor, const StateRegistry& registry);

}  // namespace vilog::kernel
