#pragma once
#include <string>
#include <vector>

#include "eval/trajectory.h"

namespace vilog::eval {

/// The absolute error of each matched pose after the alignment, for ATE-over-time plots and
/// error distributions (`vilog eval --series FILE`):
///   stamps          the estimate's stamp of each pair (for KITTI, which has none: 0, 1, 2 … s,
///                   the pair's index);
///   translation_m   ‖p_est − p_ref‖, the APE `trans` values (their RMS is the ATE);
///   rotation_deg    the angle of R_estᵀ·R_ref in degrees, the APE `angle_deg` values (their
///                   RMS is the ARE).
struct ErrorSeries {
  std::vector<Timestamp> stamps;
  std::vector<double> translation_m;
  std::vector<double> rotation_deg;
};

/// The series of aligned, associated poses (`estimate` already aligned onto `groundtruth`).
/// Throws vilog::InputError as computeApe does.
ErrorSeries computeErrorSeries(const PoseMatrices& estimate, const PoseMatrices& groundtruth,
                               std::vector<Timestamp> stamps);

/// Writes `stamp_s,translation_error_m,rotation_error_deg` (`index,...` when `by_index`), one
/// row a pair: the stamp with nine decimals (vilog::formatSeconds), the errors with nine.
/// Throws vilog::InputError when the file cannot be written.
void writeErrorSeriesCsv(const ErrorSeries& series, const std::string& path, bool by_index);

}  // namespace vilog::eval
