#pragma once
#include "vilog/measurements/point_cloud.h"

namespace vilog::lidar {

/// Rings of a sweep stored ring after ring, each ring one turn of azimuth starting at the same
/// azimuth (KITTI's velodyne files: the top laser first, each turn starting at azimuth 0 and
/// turning counter-clockwise). A new ring starts where the azimuth crosses the start again
/// (from below it to above it within `max_step_deg`); rings are then numbered so that 0 is the
/// lowest (by median elevation). Returns the ring count. Used as the reference for rings from
/// elevation on such data; not a general method (a cloud in another order gets nonsense).
int assignRingsFromScanOrder(PointCloud& cloud, double start_azimuth_deg = 0.0, double max_step_deg = 30.0);

}  // namespace vilog::lidar
