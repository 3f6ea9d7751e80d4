#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "plane_points.h"
#include "vilog/measurements/point_cloud.h"
#include "vilog/pose.h"

namespace vilog::lidar {

class PointIndex;

/// When a plane fitted in frame j's cloud is valid.
///   neighbours                 how many nearest points of the cloud it is fitted to.
///   max_neighbour_distance_m   all of them must be this near the query point.
///   max_point_distance_m       every one within this distance of the fitted plane.
///   max_eigen_ratio            λ0 / λ1 of their scatter at most this (a patch, not a blob).
///   min_planarity              (√λ1 − √λ0) / √λ2 at least this (a patch, not a line: the
///                              neighbours of a pole or a trunk lie along a vertical line, and
///                              the "plane" through them is any plane containing it).
///   min_rings                  the neighbours must come from at least this many rings (a
///                              cloud without rings, all 0, never passes 2: set 1).
///   widen_for_rings            when they do not, search again for this many times as many: a
///                              far facade's nearest points lie on one ring, metres from the
///                              next (1: no second search).
struct PlaneFitOptions {
  int neighbours = 8;
  double max_neighbour_distance_m = 1.0;
  double max_point_distance_m = 0.05;
  double max_eigen_ratio = 0.05;
  double min_planarity = 0.0;
  int min_rings = 2;
  int widen_for_rings = 2;
};

/// A plane of frame j: n_j·x_j + d_j = 0, |n_j| = 1.
struct FittedPlane {
  Eigen::Vector3d n_j = Eigen::Vector3d::UnitZ();
  double d_j = 0;
  double max_distance_m = 0;
  double eigen_ratio = 0;
  int support = 0;
};

/// Frame j's cloud (a sweep or a local map, in j's LiDAR frame) with its k-d tree.
class PlaneMap {
 public:
  explicit PlaneMap(PointCloud cloud_j);
  ~PlaneMap();
  PlaneMap(const PlaneMap&) = delete;
  PlaneMap& operator=(const PlaneMap&) = delete;

  /// The plane through the nearest points of p_j, when it is valid.
  std::optional<FittedPlane> fitPlane(const Eigen::Vector3d& p_j, const PlaneFitOptions& options) const;
  const PointCloud& cloud() const { return cloud_; }
  /// Its k-d tree (over cloud()): the plane points of the same cloud are found with it too.
  const PointIndex& index() const { return *index_; }

 private:
  PointCloud cloud_;
  std::unique_ptr<PointIndex> index_;
};

/// A plane point of frame i (p_i, in i's LiDAR frame) and the plane of frame j it lies on.
struct PlaneCorrespondence {
  std::uint32_t point = 0;  // index into the plane points of frame i
  Eigen::Vector3d p_i = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_j = Eigen::Vector3d::UnitZ();
  double d_j = 0;
};

///   fit             the plane's validity.
///   max_pairs       at most this many correspondences (N of a frame pair), spread evenly over
///                   frame i's plane points.
///   max_residual_m  |n_j·(T_j_i p_i) + d_j| at most this, else no correspondence.
///   max_normal_angle_deg  the angle between the plane point's own normal, turned into j, and
///                   the fitted one (either sign) at most this.
struct AssociationOptions {
  PlaneFitOptions fit;
  int max_pairs = 2000;
  double max_residual_m = 0.3;
  double max_normal_angle_deg = 15.0;
};

/// Frame i's plane points taken through T_j_i into frame j, each against the plane fitted there.
std::vector<PlaneCorrespondence> associatePlanes(const std::vector<PlanePoint>& points_i, const Pose& T_j_i,
                                                 const PlaneMap& map_j, const AssociationOptions& options = {});

}  // namespace vilog::lidar
