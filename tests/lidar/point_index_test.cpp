// PointIndex (plugins/lidar/point_index.h): the k nearest points within a distance, nearest
// first, against a brute-force search over random clouds; non-finite points left out with the
// cloud's indices kept; fewer points than k; an empty cloud.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "point_index.h"

namespace vilog::lidar {
namespace {

PointCloud randomCloud(std::size_t n, std::mt19937& rng, double nan_share) {
  std::uniform_real_distribution<float> u(-20.f, 20.f);
  std::bernoulli_distribution nan(nan_share);
  PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i) {
    LidarPoint p;
    p.x = u(rng);
    p.y = u(rng);
    p.z = u(rng) * 0.1f;
    if (nan(rng)) p.y = std::numeric_limits<float>::quiet_NaN();
    cloud.points.push_back(p);
  }
  return cloud;
}

// The brute-force answer: (squared distance, index) of the finite points within max_distance,
// nearest first, at most k.
std::vector<std::pair<float, int>> bruteForce(const PointCloud& cloud, const Eigen::Vector3f& q, int k,
                                              float max_distance) {
  std::vector<std::pair<float, int>> all;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const LidarPoint& p = cloud.points[i];
    const Eigen::Vector3f d = Eigen::Vector3f(p.x, p.y, p.z) - q;
    if (!d.allFinite()) continue;
    if (d.squaredNorm() <= max_distance * max_distance) all.emplace_back(d.squaredNorm(), static_cast<int>(i));
  }
  std::sort(all.begin(), all.end());
  if (all.size() > static_cast<std::size_t>(k)) all.resize(static_cast<std::size_t>(k));
  return all;
}

void expectSameAsBruteForce(const PointCloud& cloud, std::mt19937& rng) {
  const PointIndex index(cloud);
  std::uniform_real_distribution<float> u(-22.f, 22.f);
  std::vector<int> indices;
  std::vector<float> squared;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3f q(u(rng), u(rng), u(rng) * 0.1f);
    const int k = 1 + trial % 12;
    const float max_distance = trial % 3 == 0 ? 1e9f : 1.0f + static_cast<float>(trial % 7);
    const int found = index.nearest(q, k, max_distance, indices, squared);
    const auto expected = bruteForce(cloud, q, k, max_distance);
    ASSERT_EQ(found, static_cast<int>(expected.size())) << "trial " << trial;
    ASSERT_EQ(indices.size(), expected.size());
    ASSERT_EQ(squared.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      EXPECT_NEAR(squared[i], expected[i].first, 1e-4f * (1.f + expected[i].first)) << "trial " << trial;
      // The same point, or one at the same distance (a tie).
      if (indices[i] != expected[i].second) {
        const LidarPoint& p = cloud.points[static_cast<std::size_t>(indices[i])];
        EXPECT_NEAR((Eigen::Vector3f(p.x, p.y, p.z) - q).squaredNorm(), expected[i].first, 1e-4f);
      }
      if (i > 0) {
        EXPECT_LE(squared[i - 1], squared[i]);
      }
    }
  }
}

TEST(PointIndex, KNearestWithinADistanceEqualTheBruteForceSearch) {
  std::mt19937 rng(3);
  expectSameAsBruteForce(randomCloud(2000, rng, 0.0), rng);
}

TEST(PointIndex, NonFinitePointsAreLeftOutAndIndicesStayTheClouds) {
  std::mt19937 rng(5);
  const PointCloud cloud = randomCloud(1500, rng, 0.2);
  expectSameAsBruteForce(cloud, rng);
  const PointIndex index(cloud);
  std::size_t finite = 0;
  for (const LidarPoint& p : cloud.points) finite += std::isfinite(p.y) ? 1 : 0;
  EXPECT_EQ(index.size(), finite);
}

TEST(PointIndex, FewerPointsThanKAndAnEmptyCloud) {
  PointCloud cloud;
  for (int i = 0; i < 3; ++i) {
    LidarPoint p;
    p.x = static_cast<float>(i);
    cloud.points.push_back(p);
  }
  std::vector<int> indices;
  std::vector<float> squared;
  const PointIndex index(cloud);
  EXPECT_EQ(index.nearest(Eigen::Vector3f(2.1f, 0.f, 0.f), 10, 100.f, indices, squared), 3);
  EXPECT_EQ(indices, (std::vector<int>{2, 1, 0}));
  EXPECT_EQ(index.nearest(Eigen::Vector3f(2.1f, 0.f, 0.f), 10, 0.5f, indices, squared), 1);
  EXPECT_EQ(indices, (std::vector<int>{2}));
  const PointIndex empty{PointCloud{}};
  EXPECT_EQ(empty.nearest(Eigen::Vector3f::Zero(), 5, 100.f, indices, squared), 0);
  EXPECT_TRUE(indices.empty());
  EXPECT_TRUE(squared.empty());
}

}  // namespace
}  // namespace vilog::lidar
