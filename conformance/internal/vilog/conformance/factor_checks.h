#pragma once
#include <optional>
#include <string>

#include "state/state_registry.h"
#include "vilog/conformance/report.h"
#include "vilog/factor.h"

namespace vilog::conformance {

/// What checkFactor() expects.
///   expected_residual_dim       the dimension the factor must declare, when known.
///   expect_zero_residual        the registry's values are a consistent point (the caller built
///                               them from the truth the measurement was made of): the
///                               whitened residual must vanish there.
///   zero_residual_tolerance     max |e_i| at the consistent point (e is whitened: in σ).
///   jacobian_relative_precision GradientChecker's relative precision.
///   relative_step_size          of the central differences (ceres::NumericDiffOptions).
///   ridders_relative_initial_step_size  where GradientChecker's Ridders differences start.
///   same_residual_tolerance     max |e_i(with J) − e_i(without J)| / max(1, |e_i|).
///   name_prefix                 the check names are `<prefix>.<check>` ("factor", "gnss0.factor").
struct FactorCheckOptions {
  std::optional<int> expected_residual_dim;
  bool expect_zero_residual = true;
  double zero_residual_tolerance = 1e-8;
  double jacobian_relative_precision = 1e-5;
  double relative_step_size = 1e-6;
  /// Ridders' initial step over |x| of GradientChecker's central differences (Ceres' default
  /// 1e-2 is too far out for a reprojection: see factor_checks.cpp).
  double ridders_relative_initial_step_size = 1e-3;
  double same_residual_tolerance = 1e-12;
  std::string name_prefix = "factor";
};

/// The factor checks at the registry's current values (the caller provides the point):
///   <p>.blocks            the factor names at least one block, each once, each live in
///                         `registry` and not marginalised; residualDim() >= 1 (else the other
///                         checks are skipped);
///   <p>.residual_dim      residualDim() is the expected one (when given), and evaluate() writes
///                         nothing beyond residualDim() residuals and residualDim() × ambient
///                         Jacobian entries (guard entries after each buffer stay untouched);
///   <p>.outputs_written   with residual and Jacobian buffers poisoned (a NaN of a payload of
///                         the kit's own), evaluate() returns true and overwrites every entry;
///   <p>.finite            every entry it wrote is finite (no NaN, no infinity);
///   <p>.same_residual     the residual is the same without Jacobians, and with each block's
///                         Jacobian requested alone (the others null, as Ceres does for
///                         constant blocks), whose Jacobian is then the same as in the full call;
///   <p>.zero_residual     max |e_i| <= tolerance (SKIP when not expected);
///   <p>.jacobians         ceres::GradientChecker with the registry's manifolds: the Jacobians,
///                         projected on each block's tangent space (PlusJacobian), agree with
///                         central differences.
/// Exceptions of the factor are caught and reported as failures.
Report checkFactor(const Factor& factor, kernel::StateRegistryImpl& registry,
                   const FactorCheckOptions& options = {});

}  // namespace vilog::conformance
