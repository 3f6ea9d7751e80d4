#include "plane_points.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "local_plane.h"
#include "parallel_chunks.h"
#include "point_index.h"

namespace vilog::lidar {

PlanePointResult extractPlanePoints(const PointCloud& cloud, const PointIndex& index,
                                    const PlanePointOptions& options) {
  if (options.neighbours < 3 || options.min_neighbours < 3 || options.stride < 1 || options.widen_for_rings < 1 ||
      options.min_rings < 1 || options.threads < 0 || !(options.max_neighbour_distance_m > 0))
    throw std::invalid_argument("extractPlanePoints: neighbours and min_neighbours must be >= 3, "
                                "stride and min_rings >= 1, threads >= 0, max_neighbour_distance_m > 0");
  if (index.size() != cloud.points.size())
    throw std::invalid_argument("extractPlanePoints: the index holds " + std::to_string(index.size()) +
                                " points, the cloud " + std::to_string(cloud.points.size()));
  // The tested points in contiguous chunks, in parallel; each chunk's plane points and counts
  // joined in chunk order: the serial result.
  const std::size_t stride = static_cast<std::size_t>(options.stride);
  const std::size_t tested = (cloud.points.size() + stride - 1) / stride;
  constexpr std::size_t kPerChunk = 1024;
  std::vector<PlanePointResult> parts((tested + kPerChunk - 1) / kPerChunk);
  forEachChunk(tested, kPerChunk, options.threads, [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    PlanePointResult& part = parts[chunk];
    part.points.reserve(end - begin);
    std::vector<int> neighbours;
    std::vector<float> squared;
    std::vector<std::uint16_t> rings;
    for (std::size_t t = begin; t < end; ++t) {
      const std::size_t i = t * stride;
      ++part.tested;
      const LidarPoint& p = cloud.points[i];
      const int found = index.nearest(Eigen::Vector3f(p.x, p.y, p.z), options.neighbours,
                                      static_cast<float>(options.max_neighbour_distance_m), neighbours, squared);
      if (found < options.min_neighbours) {
        ++part.too_few_neighbours;
        continue;
      }
      if (distinctRings(cloud, neighbours, rings) < options.min_rings) {
        if (options.widen_for_rings > 1 && found == options.neighbours) {
          index.nearest(Eigen::Vector3f(p.x, p.y, p.z), options.neighbours * options.widen_for_rings,
                        static_cast<float>(options.max_neighbour_distance_m), neighbours, squared);
        }
        if (distinctRings(cloud, neighbours, rings) < options.min_rings) {
          ++part.one_ring;
          continue;
        }
      }
      const LocalPlane plane = fitLocalPlane(cloud, neighbours);
      if (plane.sigma_m > options.max_sigma_m || plane.planarity < options.min_planarity) {
        ++part.not_planar;
        continue;
      }
      PlanePoint out;
      out.p_l = Eigen::Vector3d(p.x, p.y, p.z);
      out.n_l = plane.normal;
      out.d = plane.d;
      out.planarity = plane.planarity;
      out.sigma_m = plane.sigma_m;
      out.ring = p.ring;
      out.time_offset_s = p.time_offset_s;
      out.index = static_cast<std::uint32_t>(i);
      part.points.push_back(out);
    }
  });
  PlanePointResult result;
  std::size_t total = 0;
  for (const PlanePointResult& part : parts) total += part.points.size();
  result.points.reserve(total);
  for (const PlanePointResult& part : parts) {
    result.points.insert(result.points.end(), part.points.begin(), part.points.end());
    result.tested += part.tested;
    result.too_few_neighbours += part.too_few_neighbours;
    result.one_ring += part.one_ring;
    result.not_planar += part.not_planar;
  }
  return result;
}

bool isFlatPatch(const PointCloud& cloud, const PointIndex& index, const PlanePoint& point,
                 const FlatPatchOptions& options) {
  if (options.min_neighbours < 3 || options.neighbours < options.min_neighbours) {
    throw std::invalid_argument("isFlatPatch: need 3 <= min_neighbours <= neighbours");
  }
  std::vector<int> neighbours;
  std::vector<float> squared;
  const int found = index.nearest(point.p_l.cast<float>(), options.neighbours,
                                  static_cast<float>(options.max_neighbour_distance_m), neighbours, squared);
  if (found < options.min_neighbours) return false;
  LocalPlane plane = fitLocalPlane(cloud, neighbours);
  if (plane.planarity < options.min_planarity && found == options.neighbours) {  // one ring of a far facade
    index.nearest(point.p_l.cast<float>(), 2 * options.neighbours, static_cast<float>(options.max_neighbour_distance_m),
                  neighbours, squared);
    plane = fitLocalPlane(cloud, neighbours);
  }
  const double min_cos = std::cos(options.max_normal_angle_deg * 3.14159265358979323846 / 180.0);
  return plane.sigma_m <= options.max_sigma_m && plane.max_distance_m <= options.max_distance_m &&
         plane.planarity >= options.min_planarity &&
         std::abs(plane.normal.dot(point.n_l)) >= min_cos;
}

PlanePointResult extractPlanePoints(const PointCloud& cloud, const PlanePointOptions& options) {
  const PointIndex index(cloud);
  return extractPlanePoints(cloud, index, options);
}

}  // namespace vilog::lidar
