#include "voxel_filter.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace vilog::lidar {

PointCloud voxelFilter(const PointCloud& cloud, const VoxelFilterOptions& options, std::vector<std::uint32_t>* source) {
  if (!(options.leaf_m > 0)) throw std::invalid_argument("voxelFilter: leaf_m must be > 0");
  const double min_range_sq = options.min_range_m * options.min_range_m;
  const double inv_leaf = 1.0 / options.leaf_m;
  constexpr std::int64_t kSpan = std::int64_t{1} << 20;  // voxels per axis in a key
  // (voxel key, point index) of every kept point, sorted by key: one run a voxel. The scratch
  // buffers keep their capacity from sweep to sweep (fresh pages each sweep were ~15 % of the
  // front end's time, in page faults).
  thread_local std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;
  thread_local std::vector<std::uint32_t> kept;
  keyed.clear();
  kept.clear();
  std::int64_t lo[3] = {0, 0, 0};
  bool first = true;
  const auto cellOf = [inv_leaf](float v) { return static_cast<std::int64_t>(std::floor(v * inv_leaf)); };
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const LidarPoint& p = cloud.points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const double r2 = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    if (r2 < min_range_sq) continue;
    const std::int64_t c[3] = {cellOf(p.x), cellOf(p.y), cellOf(p.z)};
    for (int a = 0; a < 3; ++a) lo[a] = first ? c[a] : std::min(lo[a], c[a]);
    first = false;
    kept.push_back(static_cast<std::uint32_t>(i));
  }
  for (const std::uint32_t i : kept) {
    const LidarPoint& p = cloud.points[i];
    const std::int64_t c[3] = {cellOf(p.x), cellOf(p.y), cellOf(p.z)};
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t offset = c[a] - lo[a];
      if (offset >= kSpan)
        throw std::invalid_argument("voxelFilter: the cloud spans more than 2^20 voxels of " +
                                    std::to_string(options.leaf_m) + " m along an axis");
      key = (key << 20) | static_cast<std::uint64_t>(offset);
    }
    keyed.emplace_back(key, i);
  }
  std::sort(keyed.begin(), keyed.end());

  PointCloud out;
  out.stamp = cloud.stamp;
  std::size_t voxels = 0;
  for (std::size_t k = 0; k < keyed.size(); ++k) voxels += (k == 0 || keyed[k].first != keyed[k - 1].first) ? 1 : 0;
  out.points.reserve(voxels);
  if (source != nullptr) {
    source->clear();
    source->reserve(voxels);
  }
  for (std::size_t begin = 0; begin < keyed.size();) {
    std::size_t end = begin;
    double cx = 0, cy = 0, cz = 0;
    while (end < keyed.size() && keyed[end].first == keyed[begin].first) {
      const LidarPoint& p = cloud.points[keyed[end].second];
      cx += p.x;
      cy += p.y;
      cz += p.z;
      ++end;
    }
    const double n = static_cast<double>(end - begin);
    cx /= n;
    cy /= n;
    cz /= n;
    std::uint32_t best = keyed[begin].second;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t k = begin; k < end; ++k) {
      const LidarPoint& p = cloud.points[keyed[k].second];
      const double d = (p.x - cx) * (p.x - cx) + (p.y - cy) * (p.y - cy) + (p.z - cz) * (p.z - cz);
      if (d < best_d) {
        best_d = d;
        best = keyed[k].second;
      }
    }
    out.points.push_back(cloud.points[best]);
    if (source != nullptr) source->push_back(best);
    begin = end;
  }
  return out;
}

}  // namespace vilog::lidar
