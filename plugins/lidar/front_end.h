#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include <memory>

#include "plane_association.h"
#include "plane_points.h"
#include "ring_from_elevation.h"
#include "vilog/measurements/point_cloud.h"
#include "voxel_filter.h"

namespace vilog::lidar {

/// One sweep through the front end: rings from elevation (only for data without rings), the
/// voxel filter, plane points.
///   rings_from_elevation   set: derive the rings (../shared/data/lidar); unset: keep the sweep's.
struct FrontEndOptions {
  std::optional<RingFromElevationOptions> rings_from_elevation;
  VoxelFilterOptions voxel;
  PlanePointOptions planes;
};

/// The filtered sweep as a map (the cloud a later frame's points are associated against, with
/// its k-d tree: built once, used for the plane points and for association) and its plane
/// points (indices into map->cloud()); map_source: each map point's index in the input sweep.
struct FrontEndSweep {
  std::unique_ptr<PlaneMap> map;
  std::vector<PlanePoint> plane_points;
  std::vector<std::uint32_t> map_source;
};

FrontEndSweep runFrontEnd(PointCloud sweep, const FrontEndOptions& options);

}  // namespace vilog::lidar
