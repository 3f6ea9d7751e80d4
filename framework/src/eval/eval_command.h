#pragma once
#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "eval/error_series.h"
#include "eval/pose_relation.h"
#include "eval/rpe.h"
#include "eval/statistics.h"
#include "eval/trajectory.h"
#include "eval/umeyama.h"

namespace vilog::eval {

/// What `vilog eval ESTIMATE GROUNDTRUTH ...` was asked (the CLI's values, as strings so that
/// the command line maps onto it one to one). Note the order: estimate first, then ground truth
/// (evo takes the reference first).
struct EvalOptions {
  std::string estimate;             ///< the estimate: TUM, or KITTI with format kitti
  std::string groundtruth;          ///< the reference: TUM, KITTI or EuRoC CSV per `format`
  std::string format = "tum";       ///< tum | kitti | euroc (euroc: ground truth CSV, estimate TUM)
  std::string align = "se3";        ///< se3 | sim3 | none: how the estimate is aligned first
  std::string relation = "trans";   ///< trans | angle_deg | full
  bool rpe = false;                 ///< RPE instead of APE
  double delta = 1;                 ///< RPE step, in `unit`
  std::string unit = "frames";      ///< frames | m
  bool all_pairs = false;           ///< RPE over all pairs with the step, not back-to-back ones
  bool json = false;                ///< print JSON instead of the table
  std::string series;               ///< APE: also write the per-pose errors here (ErrorSeries CSV)
};

/// Everything one evaluation produced.
struct EvalResult {
  bool rpe = false;
  std::string title;                ///< evo's title, e.g. "APE w.r.t. translation part (m)\n..."
  TrajectoryFormat format = TrajectoryFormat::kTum;
  Alignment alignment = Alignment::kSe3;
  PoseRelation relation = PoseRelation::kTranslation;
  RpeOptions rpe_options;           ///< meaningful when rpe
  std::size_t estimate_poses = 0;   ///< poses in the estimate file
  std::size_t groundtruth_poses = 0;
  std::size_t matched_poses = 0;    ///< associated pairs (by stamp, or by index for KITTI)
  Sim3Transform alignment_transform;  ///< estimate → ground truth (identity when not aligned)
  /// How well the positions fix the alignment's rotation about their principal line (deg;
  /// alignmentAxisSigmaDeg), when aligned; 0 otherwise.
  double alignment_axis_sigma_deg = 0.0;
  bool alignment_rotation_weak = false;  ///< alignmentRotationIsWeak(): the table warns
  IdPairs rpe_pairs;                ///< the pairs compared, when rpe
  std::vector<double> errors;       ///< one error value per matched pose (APE) or pair (RPE)
  ErrorStatistics stats;
  ErrorSeries series;               ///< with options.series: both errors of every matched pose
};

/// Reads, associates, aligns and computes as evo_ape / evo_rpe do with the same settings.
/// Throws vilog::ConfigError for an option value out of range, vilog::InputError for bad input
/// (unreadable or malformed files, nothing associated, degenerate alignment, no RPE pair).
EvalResult evaluate(const EvalOptions& options);

/// The human-readable report: title, inputs, matching, alignment, then the statistics as evo
/// prints them (six decimals).
void printEvalTable(const EvalOptions& options, const EvalResult& result, std::ostream& out);
/// The same as one JSON object, full double precision.
void printEvalJson(const EvalOptions& options, const EvalResult& result, std::ostream& out);

/// `vilog eval`: evaluate() and print the table (or JSON with options.json) to `out`, and write
/// the error series to options.series when given. Returns the exit code (0); errors are thrown as
/// evaluate() throws them (a series with --rpe is a ConfigError: it is per pose, APE only).
int runEval(const EvalOptions& options, std::ostream& out);

}  // namespace vilog::eval
