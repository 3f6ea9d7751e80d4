#pragma once
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "eval/pose_relation.h"
#include "eval/trajectory.h"

namespace vilog::eval {

/// The unit of the RPE step Δ: poses (evo `-u f`) or metres of travelled path (evo `-u m`).
enum class DeltaUnit { kFrames, kMeters };

/// "frames" (or "f") and "m" (or "meters"); throws std::invalid_argument otherwise.
DeltaUnit parseDeltaUnit(const std::string& name);
/// "frames" or "m", as evo's titles show it.
std::string deltaUnitName(DeltaUnit unit);

/// evo_rpe's settings (the CLI defaults).
struct RpeOptions {
  PoseRelation relation = PoseRelation::kTranslation;
  double delta = 1.0;                   ///< a positive integer for kFrames, > 0 for kMeters
  DeltaUnit unit = DeltaUnit::kFrames;
  double rel_delta_tol = 0.1;           ///< accepted |path − Δ| in all-pairs mode, relative to Δ
  bool all_pairs = false;               ///< every start pose instead of back-to-back pairs
};

/// Index pairs (i, j), i < j, of the poses compared.
using IdPairs = std::vector<std::pair<std::size_t, std::size_t>>;

/// evo's filters.filter_pairs_by_index: consecutive pairs (0, Δ), (Δ, 2Δ), …; with all_pairs
/// (i, i + Δ) for every i.
IdPairs pairsByIndex(std::size_t num_poses, std::size_t delta, bool all_pairs);

/// evo's filters.filter_pairs_by_path on the positions of `poses`:
///  - consecutive: walking along the path, an id is taken wherever the path length since the
///    previous id (or since the start) reaches Δ; the pairs are consecutive ids (so the first pair
///    starts at the first pose 1·Δ along, not at pose 0);
///  - all pairs: for each start i, the j > i whose path length from i is nearest to Δ (the first
///    on a tie), kept when |length − Δ| <= tol.
IdPairs pairsByPath(const PoseMatrices& poses, double delta, double tol, bool all_pairs);

/// The pairs evo's metrics.id_pairs_from_delta picks, from the *estimate* (evo's default,
/// pairs_from_reference = false). Throws vilog::InputError when Δ is invalid or no pair results.
IdPairs rpePairs(const PoseMatrices& estimate, const RpeOptions& options);

/// The pairs and the error value of each, as evo's metrics.RPE computes them: for a pair (i, j),
/// E = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j) with Q the ground truth and P the estimate (evo's rpe_base),
/// measured by the relation. Associate (and align, if wanted) first.
struct RpeResult {
  IdPairs pairs;
  std::vector<double> errors;
};
RpeResult computeRpe(const PoseMatrices& estimate, const PoseMatrices& groundtruth,
                     const RpeOptions& options);
/// The same on trajectories (their poses as matrices).
RpeResult computeRpe(const Trajectory& estimate, const Trajectory& groundtruth,
                     const RpeOptions& options);

}  // namespace vilog::eval
