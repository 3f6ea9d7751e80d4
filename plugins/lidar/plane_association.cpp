#include "plane_association.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "local_plane.h"
#include "point_index.h"

namespace vilog::lidar {

PlaneMap::PlaneMap(PointCloud cloud_j) : cloud_(std::move(cloud_j)), index_(std::make_unique<PointIndex>(cloud_)) {}

PlaneMap::~PlaneMap() = default;

std::optional<FittedPlane> PlaneMap::fitPlane(const Eigen::Vector3d& p_j, const PlaneFitOptions& options) const {
  if (options.neighbours < 3) throw std::invalid_argument("PlaneMap::fitPlane: neighbours must be >= 3");
  // Local buffers, not thread_local ones: a plugin library with thread_local destructors cannot
  // be unloaded while the thread lives.
  std::vector<int> indices;
  std::vector<float> squared;
  const int found = index_->nearest(p_j.cast<float>(), options.neighbours,
                                    static_cast<float>(options.max_neighbour_distance_m), indices, squared);
  if (found < options.neighbours) return std::nullopt;
  // The nearest points of a far facade lie on one ring, metres from the next: a line, or across
  // a building's corner a bent line whose "plane" is the ring's cone (normal ~90° off the
  // facade's). Once more with more of them, which reach the next ring; else no plane.
  std::vector<std::uint16_t> rings;
  if (distinctRings(cloud_, indices, rings) < options.min_rings) {
    if (options.widen_for_rings <= 1) return std::nullopt;
    index_->nearest(p_j.cast<float>(), options.neighbours * options.widen_for_rings,
                    static_cast<float>(options.max_neighbour_distance_m), indices, squared);
    if (distinctRings(cloud_, indices, rings) < options.min_rings) return std::nullopt;
  }
  const LocalPlane plane = fitLocalPlane(cloud_, indices);
  const double ratio = plane.eigenvalues(1) > 0 ? plane.eigenvalues(0) / plane.eigenvalues(1) : 1.0;
  if (plane.max_distance_m > options.max_point_distance_m || ratio > options.max_eigen_ratio ||
      plane.planarity < options.min_planarity) {
    return std::nullopt;
  }
  FittedPlane out;
  out.n_j = plane.normal;
  out.d_j = plane.d;
  out.max_distance_m = plane.max_distance_m;
  out.eigen_ratio = ratio;
  out.support = static_cast<int>(indices.size());
  return out;
}

std::vector<PlaneCorrespondence> associatePlanes(const std::vector<PlanePoint>& points_i, const Pose& T_j_i,
                                                 const PlaneMap& map_j, const AssociationOptions& options) {
  if (options.max_pairs < 1) throw std::invalid_argument("associatePlanes: max_pairs must be >= 1");
  std::vector<PlaneCorrespondence> out;
  const std::size_t n = points_i.size();
  if (n == 0) return out;
  const Eigen::Matrix3d R_j_i = T_j_i.q.toRotationMatrix();
  const double min_cos = std::cos(options.max_normal_angle_deg * 3.14159265358979323846 / 180.0);
  // Visit the points in `step` interleaved passes so that a cap of N spreads over the sweep.
  const std::size_t step = std::max<std::size_t>(1, n / static_cast<std::size_t>(options.max_pairs));
  for (std::size_t offset = 0; offset < step; ++offset) {
    for (std::size_t k = offset; k < n; k += step) {
      const PlanePoint& pp = points_i[k];
      const Eigen::Vector3d p_j = R_j_i * pp.p_l + T_j_i.p;
      const std::optional<FittedPlane> plane = map_j.fitPlane(p_j, options.fit);
      if (!plane) continue;
      if (std::abs(plane->n_j.dot(p_j) + plane->d_j) > options.max_residual_m) continue;
      if (std::abs(plane->n_j.dot(R_j_i * pp.n_l)) < min_cos) continue;
      out.push_back(PlaneCorrespondence{static_cast<std::uint32_t>(k), pp.p_l, plane->n_j, plane->d_j});
      if (out.size() == static_cast<std::size_t>(options.max_pairs)) return out;
    }
  }
  return out;
}

}  // namespace vilog::lidar
