#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "vilog/measurements/point_cloud.h"

namespace vilog::lidar {

/// A plane fitted to a few points of a cloud by PCA of their scatter (eigenvalues λ0 ≤ λ1 ≤ λ2).
///   normal, d          n·x + d = 0, |n| = 1, n turned towards the cloud's origin (the sensor).
///   centroid           the points' mean.
///   eigenvalues        λ0, λ1, λ2 of the scatter (covariance, m²).
///   axes               the scatter's unit eigenvectors, by column in that order (col 0 = ±normal).
///   sigma_m            √λ0: the spread of the points off the plane.
///   planarity          (√λ1 − √λ0) / √λ2 ∈ [0, 1]: 1 for a flat patch, 0 for a line or a blob.
///   max_distance_m     the largest |n·x + d| of the points.
struct LocalPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double d = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  double sigma_m = 0;
  double planarity = 0;
  double max_distance_m = 0;
};

/// How many rings cloud.points[indices] come from (`scratch` is reused between calls). One ring's
/// points lie on a scan line: the "plane" through them is any plane containing it.
int distinctRings(const PointCloud& cloud, const std::vector<int>& indices, std::vector<std::uint16_t>& scratch);

/// Fits the plane of cloud.points[indices] (at least 3 indices; std::invalid_argument otherwise).
LocalPlane fitLocalPlane(const PointCloud& cloud, const std::vector<int>& indices);

}  // namespace vilog::lidar
