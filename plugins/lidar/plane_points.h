#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "vilog/measurements/point_cloud.h"

namespace vilog::lidar {

class PointIndex;

/// A point of a sweep that lies on a local plane, in the sweep's LiDAR frame l.
///   p_l             the measured point.
///   n_l, d          the plane of its neighbours: n·x + d = 0, n towards the sensor.
///   planarity       (√λ1 − √λ0) / √λ2 of the neighbours' scatter.
///   sigma_m         √λ0: the neighbours' spread off the plane.
///   ring, time_offset_s, index   of the point (index into the cloud it was found in).
struct PlanePoint {
  Eigen::Vector3d p_l = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_l = Eigen::Vector3d::UnitZ();
  double d = 0;
  double planarity = 0;
  double sigma_m = 0;
  std::uint16_t ring = 0;
  float time_offset_s = 0.f;
  std::uint32_t index = 0;
};

/// Which points are plane points.
///   neighbours                 k of the k nearest neighbours (the point itself included).
///   min_neighbours             fewer found within max_neighbour_distance_m: not a plane point.
///   max_neighbour_distance_m   neighbours farther away are not used.
///   min_rings                  the neighbours must come from at least this many rings: one
///                              ring's neighbours are collinear (a scan line), their "plane" is
///                              any plane through the line.
///   widen_for_rings            when the `neighbours` nearest come from fewer than min_rings
///                              rings, search again for this many times as many (within the same
///                              distance): a far facade's rings are metres apart and its nearest
///                              points all lie on one ring; 1 turns the second search off.
///   max_sigma_m                largest spread off the plane (√λ0).
///   min_planarity              smallest (√λ1 − √λ0) / √λ2.
///   stride                     test every stride-th point only.
///   threads                    threads testing the points (0: one a core); the result is the
///                              same for any number.
struct PlanePointOptions {
  int neighbours = 10;
  int min_neighbours = 6;
  double max_neighbour_distance_m = 1.0;
  int min_rings = 2;
  int widen_for_rings = 2;
  double max_sigma_m = 0.03;
  double min_planarity = 0.5;
  int stride = 1;
  int threads = 1;
};

/// The plane points and why the others were not.
struct PlanePointResult {
  std::vector<PlanePoint> points;
  int tested = 0;
  int too_few_neighbours = 0;
  int one_ring = 0;      // neighbours from fewer than min_rings rings
  int not_planar = 0;    // spread or planarity outside the bounds
};

/// Plane points of `cloud` (rings set) by PCA of each tested point's nearest neighbours found
/// with `index` (built on the same cloud). Throws std::invalid_argument on options that are
/// not positive or an index of another size.
PlanePointResult extractPlanePoints(const PointCloud& cloud, const PointIndex& index,
                                    const PlanePointOptions& options = {});
/// The same with an index built here.
PlanePointResult extractPlanePoints(const PointCloud& cloud, const PlanePointOptions& options = {});

/// Whether a plane point's surface is flat over a wider patch than its own fit: its `neighbours`
/// nearest points of the cloud within max_neighbour_distance_m (fewer than min_neighbours: not
/// flat; a far facade's sparse rings give fewer, over metres) with a spread
/// off their plane √λ0 ≤ max_sigma_m (the RMS: the largest distance of many noisy points grows
/// with their number) and none farther than max_distance_m, planarity ≥ min_planarity, and that
/// plane's normal within max_normal_angle_deg of the point's own. A few neighbours of a curved surface fit a plane
/// within the noise (a tree's crown, r ≈ 2 m, over its 8 nearest 0.4 m voxels bends by ~3 cm),
/// and a point of frame i compared with such a chord plane of frame j is off by about that,
/// always to the same side: a bias, not noise. Over 16 neighbours the crown bends by decimetres;
/// a facade or the ground stays flat.
struct FlatPatchOptions {
  int neighbours = 16;
  int min_neighbours = 10;
  double max_neighbour_distance_m = 4.0;
  double max_sigma_m = 0.03;
  double max_distance_m = 0.1;
  double min_planarity = 0.3;
  double max_normal_angle_deg = 10.0;
};
bool isFlatPatch(const PointCloud& cloud, const PointIndex& index, const PlanePoint& point,
                 const FlatPatchOptions& options = {});

}  // namespace vilog::lidar
