#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "vilog/pose.h"

namespace vilog::gnss {

/// One correspondence of the heading alignment: the antenna position the estimator has in its
/// current (gravity-aligned, arbitrary-yaw) world frame, and the GNSS fix's ENU position.
struct AlignmentPair {
  Eigen::Vector3d p_old = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_enu = Eigen::Vector3d::Zero();
};

/// What the closed-form alignment found.
///   T_enu_old   a rotation about z by `yaw_rad` and a translation: p_enu ≈ T_enu_old · p_old.
///   rms_m       root mean square of the 3-D residuals |T_enu_old · p_old − p_enu| over the
///               pairs kept.
///   used        indices (into the input) of the pairs kept; `rejected` those dropped as outliers.
struct AlignmentResult {
  Pose T_enu_old;
  double yaw_rad = 0.0;
  double rms_m = 0.0;
  std::vector<std::size_t> used;
  std::vector<std::size_t> rejected;
};

/// The options of alignHeading().
///   min_pairs      fewest pairs a fit may use (after dropping outliers).
///   max_rms_m      a fit whose RMS exceeds it drops its worst pair and is redone.
///   min_span_m     the kept ENU positions must span at least this horizontally (largest
///                  distance from their first point), or the yaw is not observable enough.
///   outlier_factor, outlier_floor_m   a fit whose largest residual exceeds both
///                  outlier_factor × the median residual and outlier_floor_m drops that pair and
///                  is redone, whatever its RMS: a 2 m multipath fix among 5 cm ones barely
///                  moves the RMS of 48 pairs but turns the yaw by degrees. (Residual norms of
///                  clean 3-D Gaussian fixes stay within ~3x their median.)
struct AlignmentOptions {
  std::size_t min_pairs = 5;
  double max_rms_m = 1.0;
  double min_span_m = 20.0;
  double outlier_factor = 5.0;
  double outlier_floor_m = 0.2;
};

/// Horizontal extent of ENU positions: the largest horizontal distance from the first (0 when
/// there are fewer than two).
double horizontalSpan(const std::vector<AlignmentPair>& pairs);

/// The yaw-and-translation transform from the estimator's frame to ENU in closed form: the 2-D
/// (horizontal) Kabsch/Umeyama fit without scale, yaw = atan2(Σ a×b, Σ a·b) over the centred
/// horizontal coordinates, translation = centroid(b) − R·centroid(a) horizontally and the mean
/// height difference vertically. While the RMS exceeds `max_rms_m`, or the largest residual is
/// an outlier against the median (AlignmentOptions), the pair of the largest residual is dropped
/// and the fit redone (robust to multipath fixes at alignment time).
/// Nothing when fewer than `min_pairs` pairs remain, the span is below `min_span_m`, or the
/// geometry is degenerate.
std::optional<AlignmentResult> alignHeading(const std::vector<AlignmentPair>& pairs,
                                            const AlignmentOptions& options);

}  // namespace vilog::gnss
