#include "state/problem_options.h"

namespace vilog::kernel {

ceres::Problem::Options windowProblemOptions() {
  ceres::Problem::Options options;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  // The graph manager shares one loss wrapper between residual blocks and owns it.
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.enable_fast_removal = true;
  return options;
}

}  // namespace vilog::kernel
