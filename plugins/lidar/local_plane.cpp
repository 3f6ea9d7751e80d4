#include "local_plane.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace vilog::lidar {

int distinctRings(const PointCloud& cloud, const std::vector<int>& indices, std::vector<std::uint16_t>& scratch) {
  scratch.clear();
  for (int k : indices) scratch.push_back(cloud.points[static_cast<std::size_t>(k)].ring);
  std::sort(scratch.begin(), scratch.end());
  return static_cast<int>(std::unique(scratch.begin(), scratch.end()) - scratch.begin());
}

LocalPlane fitLocalPlane(const PointCloud& cloud, const std::vector<int>& indices) {
  if (indices.size() < 3) throw std::invalid_argument("fitLocalPlane: fewer than 3 points");
  auto point = [&](int i) {
    const LidarPoint& p = cloud.points[static_cast<std::size_t>(i)];
    return Eigen::Vector3d(p.x, p.y, p.z);
  };
  LocalPlane plane;
  for (int i : indices) plane.centroid += point(i);
  plane.centroid /= static_cast<double>(indices.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i : indices) {
    const Eigen::Vector3d e = point(i) - plane.centroid;
    scatter.noalias() += e * e.transpose();
  }
  scatter /= static_cast<double>(indices.size());
  // Closed form for 3 × 3 (ascending eigenvalues): several times cheaper than the iterative
  // solver, and accurate enough in double for a plane's normal.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(scatter);
  plane.eigenvalues = eig.eigenvalues().cwiseMax(0.0);
  plane.axes = eig.eigenvectors();
  plane.normal = plane.axes.col(0).normalized();
  if (plane.normal.dot(plane.centroid) > 0) plane.normal = -plane.normal;
  plane.d = -plane.normal.dot(plane.centroid);
  const Eigen::Vector3d s = plane.eigenvalues.cwiseSqrt();
  plane.sigma_m = s(0);
  plane.planarity = s(2) > 0 ? (s(1) - s(0)) / s(2) : 0.0;
  for (int i : indices) plane.max_distance_m = std::max(plane.max_distance_m, std::abs(plane.normal.dot(point(i)) + plane.d));
  return plane;
}

}  // namespace vilog::lidar
