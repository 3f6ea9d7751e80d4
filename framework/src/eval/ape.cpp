#include "eval/ape.h"

#include <string>

#include "vilog/errors.h"

namespace vilog::eval {

std::vector<double> computeApe(const PoseMatrices& estimate, const PoseMatrices& groundtruth,
                               PoseRelation relation) {
  if (estimate.size() != groundtruth.size() || estimate.empty()) {
    throw InputError("APE needs associated, non-empty trajectories of the same length (" +
                     std::to_string(estimate.size()) + " vs " +
                     std::to_string(groundtruth.size()) + " poses)");
  }
  std::vector<double> errors;
  errors.reserve(estimate.size());
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    if (relation == PoseRelation::kTranslation) {
      errors.push_back(
          (estimate[i].topRightCorner<3, 1>() - groundtruth[i].topRightCorner<3, 1>()).norm());
    } else {
      errors.push_back(poseError(relativePose(estimate[i], groundtruth[i]), relation));
    }
  }
  return errors;
}

std::vector<double> computeApe(const Trajectory& estimate, const Trajectory& groundtruth,
                               PoseRelation relation) {
  return computeApe(toPoseMatrices(estimate), toPoseMatrices(groundtruth), relation);
}

}  // namespace vilog::eval
