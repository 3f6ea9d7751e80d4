#pragma once
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "vilog/measurements/point_cloud.h"

namespace vilog::lidar {

/// A k-d tree over a cloud's points (FLANN's, as under pcl::KdTreeFLANN; kept out of this header).
/// Non-finite points are left out; indices are the cloud's.
/// Built once, queried many times; const queries are thread-compatible.
class PointIndex {
 public:
  explicit PointIndex(const PointCloud& cloud);
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  /// The (at most) k nearest points to `query` no farther than max_distance_m, nearest first:
  /// their indices into the cloud and squared distances. Returns how many were found.
  int nearest(const Eigen::Vector3f& query, int k, float max_distance_m, std::vector<int>& indices,
              std::vector<float>& squared_distances) const;

  std::size_t size() const { return size_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t size_ = 0;
};

}  // namespace vilog::lidar
