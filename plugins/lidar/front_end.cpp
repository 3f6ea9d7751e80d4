#include "front_end.h"

#include <utility>

namespace vilog::lidar {

FrontEndSweep runFrontEnd(PointCloud sweep, const FrontEndOptions& options) {
  if (options.rings_from_elevation) assignRingsFromElevation(sweep, *options.rings_from_elevation);
  FrontEndSweep out;
  out.map = std::make_unique<PlaneMap>(voxelFilter(sweep, options.voxel, &out.map_source));
  out.plane_points = extractPlanePoints(out.map->cloud(), out.map->index(), options.planes).points;
  return out;
}

}  // namespace vilog::lidar
