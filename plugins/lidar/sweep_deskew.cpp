#include "sweep_deskew.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace vilog::lidar {
namespace {

Timestamp pointTime(Timestamp start, float time_offset_s) {
  return start + static_cast<Timestamp>(std::llround(static_cast<double>(time_offset_s) * 1e9));
}

std::string stampText(Timestamp stamp) { return std::to_string(toSeconds(stamp)) + " s"; }

}  // namespace

SweepSpan sweepSpan(const PointCloud& sweep, double dt_s) {
  SweepSpan span;
  span.start = sweep.stamp + fromSeconds(dt_s);
  span.end = span.start;
  for (const auto& p : sweep.points) {
    if (std::isfinite(p.time_offset_s)) span.end = std::max(span.end, pointTime(span.start, p.time_offset_s));
  }
  return span;
}

DeskewResult deskewSweep(const PointCloud& sweep, const ImuPropagation& propagation,
                         const Pose& T_b_l_in, double dt_s) {
  if (!std::isfinite(dt_s) || !T_b_l_in.p.allFinite() || !T_b_l_in.q.coeffs().allFinite() ||
      !(T_b_l_in.q.norm() > 0.5)) {
    throw std::invalid_argument("lidar sweep at stamp " + stampText(sweep.stamp) +
                                ": non-finite time offset or extrinsic T_b_l");
  }
  const Pose T_b_l(T_b_l_in.p, T_b_l_in.q.normalized());
  DeskewResult result;
  const SweepSpan span = sweepSpan(sweep, dt_s);
  result.start = span.start;
  result.end = span.end;
  const Timestamp covered = propagation.coveredUntil();
  if (covered < span.end) {
    result.status = DeskewStatus::kNotReady;
    result.message = "lidar sweep at stamp " + stampText(sweep.stamp) +
                     ": the IMU propagation covers up to " +
                     (covered == kTimestampMin ? std::string("nothing yet") : stampText(covered)) +
                     ", the sweep ends at " + stampText(span.end);
    return result;
  }

  // The points in time order (stable: equal times keep the sweep's order), and the distinct
  // times with t_k among them.
  const std::size_t n = sweep.points.size();
  std::vector<Timestamp> time(n, 0);
  std::vector<std::size_t> order;
  order.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float offset = sweep.points[i].time_offset_s;
    if (!std::isfinite(offset)) {
      ++result.invalid_points;
      continue;
    }
    time[i] = pointTime(span.start, offset);
    order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return time[a] < time[b]; });
  std::vector<Timestamp> stamps;
  stamps.reserve(order.size() / 8 + 2);
  bool start_listed = false;
  for (const std::size_t i : order) {
    if (!start_listed && time[i] >= span.start) {
      if (time[i] != span.start) stamps.push_back(span.start);
      start_listed = true;
    }
    if (stamps.empty() || stamps.back() != time[i]) stamps.push_back(time[i]);
  }
  if (!start_listed) stamps.push_back(span.start);
  result.columns = stamps.size();

  std::vector<NavSample> states(stamps.size());
  const std::size_t answered = propagation.navStatesAt(stamps.data(), stamps.size(), states.data());
  if (answered < stamps.size()) {
    result.status = DeskewStatus::kNoPropagation;
    result.message = "lidar sweep at stamp " + stampText(sweep.stamp) +
                     ": the IMU propagation refused the point time " + stampText(stamps[answered]);
    return result;
  }
  const auto start_at = std::lower_bound(stamps.begin(), stamps.end(), span.start);
  const Pose T_w_lk = states[static_cast<std::size_t>(start_at - stamps.begin())].T_w_b * T_b_l;
  const Pose T_lk_w = T_w_lk.inverse();

  result.cloud.stamp = sweep.stamp;
  result.cloud.points = sweep.points;
  const Pose T_bk_w = T_b_l * T_lk_w;
  result.T_bk_b.reserve(stamps.size());
  for (const NavSample& s : states) result.T_bk_b.push_back(T_bk_w * s.T_w_b);
  result.column_of_point.assign(n, kNoColumn);
  std::size_t column = 0;
  Eigen::Matrix3d R_lk_l = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_lk_l = Eigen::Vector3d::Zero();
  bool have_column = false;
  for (const std::size_t i : order) {
    if (!have_column || stamps[column] != time[i]) {
      while (stamps[column] != time[i]) ++column;
      const Pose T_lk_l = T_lk_w * states[column].T_w_b * T_b_l;
      R_lk_l = T_lk_l.q.normalized().toRotationMatrix();
      p_lk_l = T_lk_l.p;
      have_column = true;
    }
    result.column_of_point[i] = static_cast<std::uint32_t>(column);
    LidarPoint& out = result.cloud.points[i];
    const Eigen::Vector3d p_l(out.x, out.y, out.z);
    const Eigen::Vector3d p_lk = R_lk_l * p_l + p_lk_l;
    out.x = static_cast<float>(p_lk.x());
    out.y = static_cast<float>(p_lk.y());
    out.z = static_cast<float>(p_lk.z());
  }
  if (result.invalid_points > 0) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (auto& p : result.cloud.points) {
      if (!std::isfinite(p.time_offset_s)) p.x = p.y = p.z = nan;
    }
  }
  result.status = DeskewStatus::kDone;
  return result;
}

Eigen::Vector3d redeskewPoint(const Eigen::Vector3d& p_l_t, const Pose& T_bk_b, const Pose& T_b_l) {
  return T_b_l.inverse() * (T_bk_b * (T_b_l * p_l_t));
}

}  // namespace vilog::lidar
