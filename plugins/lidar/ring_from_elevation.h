#pragma once
#include <cstdint>
#include <vector>

#include "vilog/measurements/point_cloud.h"

namespace vilog::lidar {

/// How beams are found in a sweep's elevation histogram (for data that carry no ring).
///   bin_deg             histogram bin width.
///   smoothing_deg       σ of the Gaussian that smooths the histogram before peaks are sought.
///   min_range_m         points nearer than this do not build the histogram: a multi-laser
///                       head's lasers sit off its origin, which smears a near point's apparent
///                       elevation (by offset / range). They still get a ring.
///   max_valley_ratio    two neighbouring peaks are two beams when the smoothed histogram between
///                       them dips below this share of the lower peak; otherwise one beam.
///   origin_height_m     elevations are seen from (0, 0, origin_height_m) rather than the origin:
///                       the height of the lasers' common origin above the sensor origin where
///                       the head has one (the upper block of KITTI's HDL-64E sweeps: 0.21 m).
///   min_beam_share      a beam holds at least this share of the histogram's points (else it
///                       merges into the neighbour it is least separated from).
struct RingFromElevationOptions {
  double bin_deg = 0.02;
  double smoothing_deg = 0.04;
  double min_range_m = 2.0;
  double max_valley_ratio = 0.6;
  double min_beam_share = 0.001;
  double origin_height_m = 0.0;
};

/// The beams found: ring r (0 = lowest) has its histogram peak at elevation_deg[r] and covers
/// [upper_bound_deg[r − 1], upper_bound_deg[r]) (open ends below ring 0 and above the last).
struct BeamModel {
  std::vector<double> elevation_deg;
  std::vector<double> upper_bound_deg;  // size elevation_deg.size() − 1
  int ringCount() const { return static_cast<int>(elevation_deg.size()); }
  /// The ring of a direction of elevation `elevation_deg` (0 when there are no beams).
  std::uint16_t ringOf(double elevation_deg) const;
  /// The origin height the elevations were measured from (options.origin_height_m).
  double origin_height_m = 0.0;
};

/// Elevation of a point seen from (0, 0, origin_height_m), degrees (0 for that point itself).
double elevationDeg(const LidarPoint& p, double origin_height_m = 0.0);

/// Clusters the elevation histogram of `cloud` into beams. Throws std::invalid_argument when the
/// options are not positive or no point is farther than min_range_m.
BeamModel findBeams(const PointCloud& cloud, const RingFromElevationOptions& options = {});

/// Sets every point's ring from its elevation. Returns the model used.
BeamModel assignRingsFromElevation(PointCloud& cloud, const RingFromElevationOptions& options = {});

}  // namespace vilog::lidar
