#pragma once
#include <cstddef>

#include "eval/trajectory.h"

namespace vilog::eval {

/// The accuracy figures of a run's summary (`summary.json`).
struct AccuracyMetrics {
  double ate_m = 0.0;          ///< RMSE of the position error after SE(3) Umeyama alignment, m
  double are_deg = 0.0;        ///< RMSE of the rotation angle error after SE(3) alignment, deg
  double ate_m_noalign = 0.0;  ///< RMSE of the position error as estimated (no alignment), m
  std::size_t matched = 0;     ///< associated pose pairs
  /// How well the positions fix the alignment's rotation about their principal line, deg
  /// (alignmentAxisSigmaDeg); alignmentRotationIsWeak() says when are_deg measures the alignment.
  double alignment_axis_sigma_deg = 0.0;
};

/// Associates the estimate with the ground truth by time stamp (evo's rule, max. difference
/// 0.01 s), and computes what `vilog eval EST GT` (APE, trans and angle_deg, `--align se3` and
/// `--align none`) reports as rmse. Throws vilog::InputError when nothing matches or the
/// alignment is degenerate (fewer than three non-collinear matched positions).
AccuracyMetrics computeAccuracy(const Trajectory& estimate, const Trajectory& groundtruth);

}  // namespace vilog::eval
