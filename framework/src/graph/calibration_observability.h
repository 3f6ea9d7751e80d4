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
/// eliminated first (below), then the navigation states block by block through column-pivoted
/// Householder QR, a block's columns of rank below 1e-8 of their (unit) norm taken as null: the
/// gauge of the navigation states (position and yaw in VI/LI, whatever no measurement fixes)
/// drops out, Λ_θ being the same as with any gauge fixing (e.g.
/// the oldest pose held), while a direction only a weak factor observes (a GNSS-pinned position
/// beside the IMU: ~1e-15 of the largest information in H, ~3e-8 in the square root) is kept.
/// Then the other sensors' calibration eliminated, scaled by σ₀ and eigen-decomposed.
struct SensorObservability {
  CalibrationObservability result;  // what the SDK shows (GraphAccess::calibrationObservability)
  Eigen::VectorXd sigma;            // σ₀ per stacked tangent coordinate
  std::vector<int> offsets;         // each block's first coordinate in the stacked tangent
  std::vector<int> sizes;           // each block's tangent size
};

/// Features (issue 9: ~10 000 feature rows in a window against a few hundred others) enter
/// through their information: each 1-D feature's factors accumulate JᵀJ, its inverse depth is
/// eliminated by a rank-one downdate (the same as projecting its rows), and the window's feature
/// information over the navigation states and Θ is turned back into square-root rows, ≤ a block's
/// tangent size per navigation block, by a block Cholesky with diagonal pivoting within each
/// block (a pivot keeping less than kFeaturePivotRelative of its coordinate's own feature
/// information is the features' gauge and dropped). A group of features coupled by a factor, or
/// a feature of more than one dimension, is projected out of its rows (the orthogonal complement
/// of its columns, a column-pivoted QR) and adds those rows' JᵀJ. Everything else — the IMU
/// chain, GNSS, LiDAR, the weakly pinned directions — stays in square-root form as above.
std::vector<SensorObservability> computeCalibrationObservability(
    const ObservabilityProblem& problem, const StateRegistryImpl& registry);

/// The window's measurement factors evaluated once: whitened Jacobians on the tangent spaces of
/// the blocks computeCalibrationObservability keeps or eliminates (columns of blocks held fixed
/// dropped), and the calibration priors' information diagonal. Blocks are numbered navigation
/// states η first (`variables` order, features left out), then Θ (sensor by sensor, block by
/// block), then the features. Split from the elimination so that each can be measured alone
/// (tests/graph_benchmark/observability_benchmark.cpp).
struct ObservabilityJacobians {
  struct Entry {
    int block;       // index into `tangent`
    std::size_t at;  // its rows × tangent row-major Jacobian: values[at, at + rows · tangent)
  };
  struct FactorRows {
    int rows;
    int first;  // its entries: entries[first, first + count), blocks in the factor's order
    int count;
  };
  int eta_blocks = 0;    // blocks [0, eta_blocks): η
  int theta_blocks = 0;  // then [eta_blocks, eta_blocks + theta_blocks): Θ; then features
  std::vector<int> tangent;
  std::vector<int> first;  // η: first coordinate in η; Θ: first coordinate in Θ; feature: 0
  int eta_dim = 0;
  int theta_dim = 0;
  std::vector<FactorRows> factors;
  std::vector<Entry> entries;
  std::vector<double> values;
  std::map<std::string, std::vector<std::string>> calibration;
  Eigen::VectorXd prior_information;  // over Θ: the priors' information diagonal
  double hold_below = 1.0;
};
ObservabilityJacobians linearizeObservability(const ObservabilityProblem& problem,
                                              const StateRegistryImpl& registry);
std::vector<SensorObservability> computeCalibrationObservability(
    const ObservabilityJacobians& jacobians);

/// Relative to a coordinate's own feature information (the diagonal of the features' JᵀJ), the
/// pivot below which the block Cholesky of the features' information takes a direction for the
/// features' gauge (global pose, scale, the camera extrinsic against the poses). Forming JᵀJ
/// squares the condition number: the gauge's pivots come out as rounding amplified by the
/// elimination, ~1e-17 to 1e-11 on mav_vi, while directions the features do observe weakly keep
/// 1e-10 to 1e-7 (dropping those changes Λ_θ: 3e-4 of its largest eigenvalue with 1e-8). Against
/// the square-root reference on the same windows (mav_vi 30 s, 144 windows), the largest
/// eigenvalue difference relative to the largest eigenvalue is 1.2e-9 with 1e-11, 3e-11, 3e-10
/// or 1e-9, 1.7e-8 with 1e-10, 5e-7 with 1e-12: no wide gap, hence the note in docs/benchmarks.md.
inline constexpr double kFeaturePivotRelative = 3e-11;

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
