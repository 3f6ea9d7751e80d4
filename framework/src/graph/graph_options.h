#pragma once
#include <yaml-cpp/yaml.h>

#include "vilog/time.h"

namespace vilog::kernel {

/// When the graph manager makes a keyframe on its own (estimator protocol, item 3): once
/// `max_interval` passed since the newest keyframe, or — never closer than `min_interval` —
/// once the IMU propagation shows `min_translation_m` of translation or `min_rotation_rad` of
/// rotation since the newest keyframe's current estimate. The motion is looked at no more often
/// than every `motion_check_interval` of stream time (not a config key: the propagation is not
/// free, and asking it at every IMU sample would cost more than the solve).
struct KeyframeOptions {
  Timestamp min_interval = 50'000'000;
  Timestamp max_interval = 500'000'000;
  double min_translation_m = 0.5;
  double min_rotation_rad = 10.0 * 3.14159265358979323846 / 180.0;
  Timestamp motion_check_interval = 20'000'000;
};

/// The graph manager's options (config `estimator:`), with the solver's tolerances beside them
/// (not in the config: tests tighten them).
///   window            keyframes kept in the sliding window (the oldest beyond it leaves).
///   lm_iterations     N1, N2 of Algorithm 1 (0 skips that stage).
///   marginalize       true: the leaving keyframe goes into the prior; false: it is dropped.
///   threads           solver threads.
///   function/gradient/parameter_tolerance   ceres::Solver::Options' stopping tolerances.
///   initial_trust_region_radius   ceres::Solver::Options' first LM radius (1/μ); see runSolver.
///   lm_iterations_after_world_change  N1 of the first window after transformWorld: the
///                     estimate has just been moved by metres, and N1 = 4 steps from there leave
///                     the newly consistent factors (GNSS) looking inconsistent to the policy,
///                     which would cull them all (sticky) and lock the estimator out.
///   first_stage_huber   δ of the Huber loss (on the whitened residual norm) of the factors the
///                     policy judges (not I, not P), in the first stage only; 0 turns it off.
///                     Without it one gross outlier (a 10 m multipath fix against 5 cm fixes)
///                     drags the stage-1 estimate so far that the policy finds the window's clean
///                     fixes inconsistent too and culls them, for good (measured, urban IG 600 s:
///                     72 of 565 clean fixes culled without, 2 with δ = 3; a Cauchy loss of the
///                     same scale culled 9 and was 3.5x slower). D and the second stage stay as
///                     Algorithm 1 has them: no loss.
///   eigen_threshold   eigenvalues of the Schur complement below it are dropped (as VINS-Mono).
///   calibration_hold_below  scaled eigenvalues of a sensor's Λ_θ (eq. 18, scaled by the
///                     calibration prior's σ) below it are held in that window, and the rank
///                     counts those at or above it (`estimator.calibration.hold_below`): 1 holds
///                     what the window's data tells less about than the prior does.
struct GraphOptions {
  int window = 20;
  int lm_iterations_first = 4;
  int lm_iterations_second = 6;
  int lm_iterations_after_world_change = 50;
  bool marginalize = true;
  double first_stage_huber = 3.0;
  int threads = 1;
  KeyframeOptions keyframe;
  double initial_trust_region_radius = 1e9;
  double function_tolerance = 1e-6;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  double eigen_threshold = 1e-8;
  double calibration_hold_below = 1.0;
};

/// Reads the validated `estimator:` node (validateRunConfig filled the defaults); absent keys
/// keep the defaults above.
GraphOptions graphOptionsFromConfig(const YAML::Node& estimator);

}  // namespace vilog::kernel
