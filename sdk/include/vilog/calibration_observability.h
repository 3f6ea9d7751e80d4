#pragma once
#include <string>
#include <vector>

namespace vilog {

/// What one window's measurements tell about one sensor's calibration states (eq. 18), as the
/// kernel computed it after emit() and before the first solve stage (DESIGN.md, calibration
/// observability): Λ_θ = H_θθ − H_θη H_ηη⁻ H_ηθ over the window's measurement factors only (no
/// calibration prior, no marginalisation prior), the navigation states' gauge eliminated, scaled
/// by the calibration prior's standard deviations, σ₀ Λ_θ σ₀, so that one threshold compares
/// seconds, metres and radians: a scaled eigenvalue of 1 means the window's data says as much
/// along that direction as the prior does.
///   blocks        the calibration blocks θ of the sensor, in order (per-keyframe offsets
///                 `calib/<cam>/dt/<kf>` are not among them: their random walk carries them).
///   tangent_size  the total tangent size n of those blocks (the coordinates below run over
///                 them in that order).
///   eigenvalues   the n scaled eigenvalues, ascending.
///   directions    the n unit eigen-directions in scaled coordinates, column by column
///                 (directions[i * n + k] is coordinate k of direction i).
///   held          per direction: 1 when its eigenvalue is below estimator.calibration.hold_below,
///                 so the kernel holds it in this window (no update along it), else 0.
///   rank          the number of eigenvalues at or above hold_below.
struct CalibrationObservability {
  std::string sensor;
  std::vector<std::string> blocks;
  int tangent_size = 0;
  std::vector<double> eigenvalues;
  std::vector<double> directions;
  std::vector<int> held;
  int rank = 0;
};

}  // namespace vilog
