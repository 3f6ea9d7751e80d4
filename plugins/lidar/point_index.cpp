#include "point_index.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace vilog::lidar {

struct PointIndex::Impl {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree{/*sorted=*/true};
};

PointIndex::PointIndex(const PointCloud& cloud) : impl_(std::make_unique<Impl>()), size_(cloud.points.size()) {
  if (cloud.points.empty()) return;
  auto points = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  points->resize(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const LidarPoint& p = cloud.points[i];
    (*points)[i] = pcl::PointXYZ(p.x, p.y, p.z);
  }
  impl_->tree.setInputCloud(points);
}

PointIndex::~PointIndex() = default;

int PointIndex::nearest(const Eigen::Vector3f& query, int k, float max_distance_m,
                        std::vector<int>& indices, std::vector<float>& squared_distances) const {
  indices.clear();
  squared_distances.clear();
  if (size_ == 0 || k <= 0) return 0;
  const pcl::PointXYZ q(query.x(), query.y(), query.z());
  const int found = impl_->tree.nearestKSearch(q, k, indices, squared_distances);
  const float max_sq = max_distance_m * max_distance_m;
  int kept = 0;
  while (kept < found && squared_distances[static_cast<std::size_t>(kept)] <= max_sq) ++kept;
  indices.resize(static_cast<std::size_t>(kept));
  squared_distances.resize(static_cast<std::size_t>(kept));
  return kept;
}

}  // namespace vilog::lidar
