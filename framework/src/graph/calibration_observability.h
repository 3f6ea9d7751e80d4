#pragma once
#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vilog/calibration_observability.h"
#include "vilog/factor.h"

namespace vilog::kernel {

class StateRegistryImpl;

/// What computeCalibrationObservability works on (one window).
///   measurement_factors  the window's active factors that are measurements (not modality P:
///                        no calibration prior, no marginalisation prior).
///   prior_factors        the active priors that touch only calibration blocks: they give the
///                        scale σ₀ (1/√ of the prior information's diagonal; 1 where a
///                        coordinate has no prior) and nothing else.
///   calibration          sensor → its calibration blocks θ (in order).
///   variables            every other active block of the window (η: navigation states,
///                        features `feat/...`, per-keyframe offsets); blocks a factor touches that
///                        are in neither list are held fixed.
///   hold_below           scaled eigenvalues below it are held (and not counted in the rank).
struct ObservabilityProblem {
  std::vector<const Factor*> measurement_factors;
  std::vector<const Factor*> prior_factors;
  std::map<std::string, std::vector<std::string>> calibration;
  std::vector<std::string> variables;
  double hold_below = 1.0;
};

/// Calibration observability (eq. 18), per sensor: Λ_θ of its calibration blocks with every other
/// variable eliminated, in square-root form: the window's whitened Jacobian row by row, features
/// projected out of their own factors' rows (each feature, or group of features coupled by a
/// factor, through the orthogonal complement of its columns), then the navigation states block
/// by block through column-pivoted Householder QR, a block's columns of rank below 1e-8 of their
/// (unit) norm taken as null: the gauge of the navigation states (position and yaw in VI/LI,
/// whatever no measurement fixes) drops out, Λ_θ being the same as with any gauge fixing (e.g.
/// the oldest pose held), while a direction only a weak factor observes (a GNSS-pinned position
/// beside the IMU: ~1e-15 of the largest information in H, ~3e-8 in the square root) is kept.
/// Then the other sensors' calibration eliminated, scaled by σ₀ and eigen-decomposed.
struct SensorObservability {
  CalibrationObservability result;  // what the SDK shows (GraphAccess::calibrationObservability)
  Eigen::VectorXd sigma;            // σ₀ per stacked tangent coordinate
  std::vector<int> offsets;         // each block's first coordinate in the stacked tangent
  std::vector<int> sizes;           // each block's tangent size
};
std::vector<SensorObservability> computeCalibrationObservability(
    const ObservabilityProblem& problem, const StateRegistryImpl& registry);

/// The directions block `index` of a sensor may move along while the sensor's held directions are
/// held: a basis (tangent × free, columns) of the block's tangent space. Ceres' manifolds are per
/// block, so a held direction that spans several blocks is held in each block it touches (its
/// part there): B = S_b · (orthogonal complement of the held directions' parts in the block's
/// scaled coordinates), S_b = diag(σ₀) of the block. Has `size` columns when nothing touching the
/// block is held, none when everything is. A held direction counts in a block only when its part
/// there has a norm of at least kHeldPartMin (≥ 9 % of its squared length): moving such a block
/// alone along a part below that changes the held direction by less than kHeldPartMin of the
/// step, the rest of the step lying along directions the window observes.
inline constexpr double kHeldPartMin = 0.3;
Eigen::MatrixXd freeBasisOfBlock(const SensorObservability& observability, std::size_t index);

}  // namespace vilog::kernel
