#pragma once
#include <vector>

#include "eval/pose_relation.h"
#include "eval/trajectory.h"

namespace vilog::eval {

/// The absolute pose error of each associated pose pair, as evo's metrics.APE computes it:
/// estimate[i] against groundtruth[i] (associate and align first).
///  kTranslation: ‖p_est − p_ref‖ (evo compares positions directly);
///  otherwise the relation of the error pose E = T_est⁻¹·T_ref (evo's ape_base).
/// Throws vilog::InputError when the trajectories differ in length or are empty.
std::vector<double> computeApe(const PoseMatrices& estimate, const PoseMatrices& groundtruth,
                               PoseRelation relation);
/// The same on trajectories (their poses as matrices).
std::vector<double> computeApe(const Trajectory& estimate, const Trajectory& groundtruth,
                               PoseRelation relation);

}  // namespace vilog::eval
