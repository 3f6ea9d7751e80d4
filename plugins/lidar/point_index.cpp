#include "point_index.h"

#include <cmath>
#include <limits>

#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>
#include <flann/util/result_set.h>

namespace vilog::lidar {

namespace {

// The k nearest within a radius, written into the caller's buffers: FLANN's KNNSimpleResultSet
// (the same insertion, the same ties) without its allocation per query, and with the radius as
// the first worst distance, so that the search prunes by it.
class NearestWithin final : public flann::ResultSet<float> {
 public:
  NearestWithin(std::size_t capacity, float max_squared, int* indices, float* squared)
      : capacity_(capacity), indices_(indices), squared_(squared),
        // a point exactly at the radius is kept, as the filter after the search kept it
        worst_(std::nextafter(max_squared, std::numeric_limits<float>::infinity())) {}
  bool full() const override { return count_ == capacity_; }
  float worstDist() const override { return worst_; }
  void addPoint(float dist, std::size_t index) override {
    if (dist >= worst_) return;
    if (count_ < capacity_) ++count_;
    std::size_t i = count_ - 1;
    for (; i > 0 && squared_[i - 1] > dist; --i) {
      squared_[i] = squared_[i - 1];
      indices_[i] = indices_[i - 1];
    }
    squared_[i] = dist;
    indices_[i] = static_cast<int>(index);
    if (count_ == capacity_) worst_ = squared_[capacity_ - 1];
  }
  std::size_t size() const { return count_; }

 private:
  std::size_t capacity_;
  std::size_t count_ = 0;
  int* indices_;
  float* squared_;
  float worst_;
};

}  // namespace

// FLANN's single k-d tree (the index pcl::KdTreeFLANN builds, with its 15 points a leaf),
// searched one query at a time through findNeighbors. pcl::KdTreeFLANN::nearestKSearch goes
// through FLANN's batch knnSearch, which opens an OpenMP parallel region for every call: with one
// query a point that was about a third of the LiDAR front end's time (futex calls and the thread
// team's set-up), for the same tree and the same neighbours.
struct PointIndex::Impl {
  using Tree = flann::KDTreeSingleIndex<flann::L2_Simple<float>>;
  std::vector<float> xyz;      // the finite points, x0 y0 z0 x1 ...: the tree's dataset (it points into it)
  std::vector<int> to_cloud;   // tree index -> cloud index (empty: the identity)
  std::unique_ptr<Tree> tree;
  flann::SearchParams params{/*checks=*/-1, /*eps=*/0.0f, /*sorted=*/true};
};

PointIndex::PointIndex(const PointCloud& cloud) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.xyz.reserve(3 * cloud.points.size());
  bool all_finite = true;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const LidarPoint& p = cloud.points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      if (all_finite) {  // from here on, the tree's indices are not the cloud's
        all_finite = false;
        m.to_cloud.resize(i);
        for (std::size_t k = 0; k < i; ++k) m.to_cloud[k] = static_cast<int>(k);
      }
      continue;
    }
    m.xyz.insert(m.xyz.end(), {p.x, p.y, p.z});
    if (!all_finite) m.to_cloud.push_back(static_cast<int>(i));
  }
  size_ = m.xyz.size() / 3;
  if (size_ == 0) return;
  const flann::Matrix<float> points(m.xyz.data(), size_, 3);
  m.tree = std::make_unique<Impl::Tree>(points, flann::KDTreeSingleIndexParams(15));
  m.tree->buildIndex();
}

PointIndex::~PointIndex() = default;

int PointIndex::nearest(const Eigen::Vector3f& query, int k, float max_distance_m,
                        std::vector<int>& indices, std::vector<float>& squared_distances) const {
  indices.clear();
  squared_distances.clear();
  if (size_ == 0 || k <= 0) return 0;
  const Impl& m = *impl_;
  const std::size_t capacity = std::min(static_cast<std::size_t>(k), size_);
  indices.resize(capacity);
  squared_distances.resize(capacity);
  NearestWithin result(capacity, max_distance_m * max_distance_m, indices.data(), squared_distances.data());
  m.tree->findNeighbors(result, query.data(), m.params);
  const std::size_t kept = result.size();
  indices.resize(kept);
  squared_distances.resize(kept);
  if (!m.to_cloud.empty()) {
    for (int& i : indices) i = m.to_cloud[static_cast<std::size_t>(i)];
  }
  return static_cast<int>(kept);
}

}  // namespace vilog::lidar
