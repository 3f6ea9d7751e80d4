#pragma once
#include <ceres/problem.h>

namespace vilog::kernel {

/// The options every window's ceres::Problem is built with:
///   manifold_ownership = DO_NOT_TAKE_OWNERSHIP  the manifolds are the ManifoldSet's, shared by
///                                               every block (the default would free them once
///                                               per block);
///   enable_fast_removal = true                  culling and marginalisation remove residual
///                                               and parameter blocks in O(1);
///   cost_function_ownership = TAKE_OWNERSHIP    the Problem owns only the kernel's
///                                               FactorCostFunction adapters, which hold the
///                                               plugins' factors by shared_ptr.
/// Loss functions keep Ceres' default (owned); the graph manager decides whether to use any.
ceres::Problem::Options windowProblemOptions();

}  // namespace vilog::kernel
