#pragma once
#include <optional>
#include <vector>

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

/// The filtered sweep (the cloud a later frame's points are associated against) and its plane
/// points (indices into `filtered`).
struct FrontEndSweep {
  PointCloud filtered;
  std::vector<PlanePoint> plane_points;
};

FrontEndSweep runFrontEnd(PointCloud sweep, const FrontEndOptions& options);

}  // namespace vilog::lidar
