#include "eval/accuracy.h"

#include "eval/ape.h"
#include "eval/association.h"
#include "eval/statistics.h"
#include "eval/umeyama.h"

namespace vilog::eval {

AccuracyMetrics computeAccuracy(const Trajectory& estimate, const Trajectory& groundtruth) {
  const Association association = associateByTime(estimate, groundtruth, kEvoMaxTimeDiff);
  Trajectory est = selectPoses(estimate, association.estimate_ids);
  const Trajectory ref = selectPoses(groundtruth, association.groundtruth_ids);
  AccuracyMetrics metrics;
  metrics.matched = association.size();
  metrics.ate_m_noalign =
      computeStatistics(computeApe(est, ref, PoseRelation::kTranslation)).rmse;
  alignTrajectory(est, ref, Alignment::kSe3);
  metrics.alignment_axis_sigma_deg = alignmentAxisSigmaDeg(toPoseMatrices(est), toPoseMatrices(ref));
  metrics.ate_m = computeStatistics(computeApe(est, ref, PoseRelation::kTranslation)).rmse;
  metrics.are_deg =
      computeStatistics(computeApe(est, ref, PoseRelation::kRotationAngleDeg)).rmse;
  return metrics;
}

}  // namespace vilog::eval
