#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>
#include <string>

#include "vilog/measurements/point_cloud.h"
#include "vilog/pose.h"
#include "vilog/services/imu_propagation.h"
#include "vilog/time.h"

namespace vilog::lidar {

/// What deskewSweep() did.
///   kDone           every point is in `cloud`, expressed in l at the sweep's start.
///   kNotReady       the IMU propagation does not reach the sweep's end yet (coveredUntil() <
///                   end): ask again once it does. A sweep is stamped at its start, so no IMU
///                   covers it when it arrives.
///   kNoPropagation  covered, but the propagation refused a stamp (before its initial state, or
///                   the IMU is not initialised): this sweep cannot be de-skewed.
enum class DeskewStatus { kDone, kNotReady, kNoPropagation };

/// The result of de-skewing one sweep.
///   start, end      the true times (LiDAR stamp + dt) of the sweep's start t_k and of its last
///                   point, ns; `end` is what coveredUntil() has to reach.
///   cloud           kDone: the sweep's points in the same order, (x, y, z) now p_l(t_k); stamp,
///                   intensity, ring and time_offset_s (the time the point was measured) kept.
///                   A point with a non-finite time_offset_s gets NaN coordinates.
///   columns         the number of distinct point times (one propagation stamp each).
///   T_bk_b, column_of_point   kDone: the body pose at each column's time in the body frame at
///                   t_k (the IMU's relative motion, which T_b_l does not enter), and each
///                   point's column (kNoColumn for a point without a time): what
///                   redeskewPoint() needs to de-skew a point again with another T_b_l.
///   invalid_points  points with a non-finite time_offset_s.
///   message         why not kDone, naming the sweep's stamp.
inline constexpr std::uint32_t kNoColumn = 0xffffffffu;
struct DeskewResult {
  DeskewStatus status = DeskewStatus::kNotReady;
  Timestamp start = 0;
  Timestamp end = 0;
  PointCloud cloud;
  std::size_t columns = 0;
  std::vector<Pose> T_bk_b;
  std::vector<std::uint32_t> column_of_point;
  std::size_t invalid_points = 0;
  std::string message;
};

/// The true time of a sweep's start, stamp + dt (t_true = t_stamp + dt, DESIGN.md's time-offset
/// convention), and of its last point: [start, end] is what the IMU has to cover.
struct SweepSpan {
  Timestamp start = 0;
  Timestamp end = 0;
};
SweepSpan sweepSpan(const PointCloud& sweep, double dt_s);

/// De-skews a sweep to its start t_k (eq. 9–10). Each point p_l(t) measured at the true time
/// t = stamp + dt_s + time_offset_s goes into the LiDAR frame at t_k through the body poses the
/// IMU propagation gives for t and t_k, with the extrinsic T_b_l (the current estimate):
///   p_l(t_k) = T_l_b · T_b(t_k)_w · T_w_b(t) · T_b_l · p_l(t).
/// The points are grouped by time (a spinning LiDAR's column: every ring fires at once), and the
/// poses of all column times, t_k included, come from one navStatesAt() call. The sweep's points
/// need not be sorted by time. Only the relative motion over the sweep enters, so an error of
/// the propagation's anchor (world position, yaw) does not. Throws std::invalid_argument
/// (naming the stamp) for a non-finite dt_s or T_b_l.
DeskewResult deskewSweep(const PointCloud& sweep, const ImuPropagation& propagation,
                         const Pose& T_b_l, double dt_s);

/// A point measured at time t, p_l(t), de-skewed to t_k through the body's relative motion
/// T_bk_b (DeskewResult::T_bk_b of its column) with the extrinsic T_b_l:
///   p_l(t_k) = T_b_l⁻¹ · T_bk_b · T_b_l · p_l(t),
/// which is deskewSweep()'s map for the same T_b_l. The LiDAR plugin de-skews a frame's plane
/// points again this way once T_b_l has moved (issue 11: re-de-skew when re-associating).
Eigen::Vector3d redeskewPoint(const Eigen::Vector3d& p_l_t, const Pose& T_bk_b, const Pose& T_b_l);

}  // namespace vilog::lidar
