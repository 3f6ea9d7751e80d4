#pragma once
#include <cstdint>
#include <vector>
#include "vilog/measurements/point_cloud.h"

namespace vilog::lidar {

/// Voxel down-sampling that keeps measured points: of the points in one cubic voxel of edge
/// leaf_m, the one nearest the voxel's centroid stays, with its ring, time and intensity (a
/// centroid would mix rings and times). Points nearer the origin than min_range_m (no return,
/// the vehicle itself) or non-finite are dropped first. The result is ordered by voxel.
/// Throws std::invalid_argument when leaf_m is not positive, or the cloud spans more than
/// 2^20 voxels along an axis.
struct VoxelFilterOptions {
  double leaf_m = 0.2;
  double min_range_m = 1.0;
};

/// `source`, when not null, is set to each output point's index in `cloud`.
PointCloud voxelFilter(const PointCloud& cloud, const VoxelFilterOptions& options = {},
                       std::vector<std::uint32_t>* source = nullptr);

}  // namespace vilog::lidar
