#include "ray_depth.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "local_plane.h"

namespace vilog::lidar {

RayDepthResult depthAlongRay(const PointCloud& map_l, const Pose& T_b_l, const Eigen::Vector3d& o_b,
                             const Eigen::Vector3d& d_b, double max_range_m, const RayDepthOptions& options) {
  if (options.min_support < 4) throw std::invalid_argument("depthAlongRay: min_support must be >= 4");
  RayDepthResult result;
  if (!o_b.allFinite() || !d_b.allFinite() || !std::isfinite(max_range_m) || !(max_range_m > 0.0)) {
    return result;  // kBadInput
  }
  // The ray in l: cheaper than taking every map point into b.
  const Pose T_l_b = T_b_l.inverse();
  const Eigen::Vector3d o = T_l_b * o_b;
  const Eigen::Vector3d d = (T_l_b.q * d_b).normalized();
  const auto radius = [&](double t) { return options.radius_m + options.radius_per_m * t; };

  // The points near the ray: (t along it, index).
  const double t_limit = max_range_m + radius(max_range_m);
  std::vector<std::pair<double, int>> near;
  for (std::size_t i = 0; i < map_l.points.size(); ++i) {
    const LidarPoint& p = map_l.points[i];
    const Eigen::Vector3d v(double(p.x) - o.x(), double(p.y) - o.y(), double(p.z) - o.z());
    const double t = v.dot(d);
    if (t <= 0.0 || t > t_limit) continue;
    const double r = radius(t);
    if (v.squaredNorm() - t * t <= r * r) near.emplace_back(t, static_cast<int>(i));
  }
  result.near_ray = static_cast<int>(near.size());
  std::sort(near.begin(), near.end());

  // The nearest surface along the ray: the points up to the first gap.
  std::size_t end = near.empty() ? 0 : 1;
  while (end < near.size() &&
         near[end].first - near[end - 1].first <= options.gap_m + options.gap_per_m * near[end - 1].first) {
    ++end;
  }
  const int support = static_cast<int>(end);
  std::set<std::uint16_t> rings;
  for (std::size_t k = 0; k < end; ++k) rings.insert(map_l.points[static_cast<std::size_t>(near[k].second)].ring);
  result.support = support;
  if (support < options.min_support || static_cast<int>(rings.size()) < options.min_rings) {
    result.outcome = RayDepthOutcome::kTooFewPoints;
    return result;
  }
  std::vector<int> indices;
  indices.reserve(static_cast<std::size_t>(support));
  for (std::size_t k = 0; k < end; ++k) indices.push_back(near[k].second);

  const LocalPlane plane = fitLocalPlane(map_l, indices);
  // λ1 of zero: collinear points (any plane through their line fits them).
  const bool line = !(plane.eigenvalues(1) > 1e-12);
  if (line || plane.sigma_m > options.max_sigma_m ||
      plane.eigenvalues(0) > options.max_eigen_ratio * plane.eigenvalues(1)) {
    result.outcome = RayDepthOutcome::kNotPlanar;
    return result;
  }
  // The normal towards the ray's origin: against the ray.
  Eigen::Vector3d n = plane.normal;
  if (n.dot(d) > 0.0) n = -n;
  const double cos_incidence = -n.dot(d);
  if (cos_incidence < std::cos(options.max_incidence_deg * M_PI / 180.0)) {
    result.outcome = RayDepthOutcome::kGrazing;
    return result;
  }
  const double t_hit = n.dot(plane.centroid - o) / n.dot(d);
  if (!(t_hit > 0.0) || t_hit > max_range_m) {
    result.outcome = RayDepthOutcome::kOutOfRange;
    return result;
  }
  // The hit within the points' extent along the plane's in-plane axes.
  const Eigen::Vector3d u = o + t_hit * d - plane.centroid;
  for (int axis = 1; axis < 3; ++axis) {
    const Eigen::Vector3d e = plane.axes.col(axis);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i : indices) {
      const LidarPoint& p = map_l.points[static_cast<std::size_t>(i)];
      const double a = e.dot(Eigen::Vector3d(p.x, p.y, p.z) - plane.centroid);
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
    const double along = e.dot(u);
    if (along < lo || along > hi) {
      result.outcome = RayDepthOutcome::kOutOfRange;
      return result;
    }
  }

  // σ of the plane's offset at the hit (offset and tilt of the fit), then along the ray.
  const double count = static_cast<double>(support);
  const double s2 = count * plane.eigenvalues(0) / (count - 3.0);
  double var = 1.0 / count;
  for (int axis = 1; axis < 3; ++axis) {
    const double along = plane.axes.col(axis).dot(u);
    const double lambda = std::max(plane.eigenvalues(axis), 1e-12);
    var += along * along / (count * lambda);
  }
  double var_m2 = s2 * var;
  // T_b_l's uncertainty: δθ · (p × n) and n · δp, per-axis σ each.
  const double sigma_rad = options.extrinsic_sigma_deg * M_PI / 180.0;
  const Eigen::Vector3d p_hit = o + t_hit * d;
  var_m2 += sigma_rad * sigma_rad * p_hit.cross(n).squaredNorm() +
            options.extrinsic_sigma_m * options.extrinsic_sigma_m;
  result.outcome = RayDepthOutcome::kAnswered;
  result.depth_m = t_hit;
  result.sigma_m = std::sqrt(var_m2) / cos_incidence;
  result.normal = T_b_l.q * n;
  return result;
}

}  // namespace vilog::lidar
