#include "voxel_filter.h"

#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "lidar_test_scene.h"

namespace vilog::lidar {
namespace {

LidarPoint point(float x, float y, float z, std::uint16_t ring, float t) {
  LidarPoint p;
  p.x = x;
  p.y = y;
  p.z = z;
  p.ring = ring;
  p.time_offset_s = t;
  return p;
}

TEST(VoxelFilter, KeepsTheMeasuredPointNearestEachCentroidWithItsRingAndTime) {
  PointCloud cloud;
  // Voxel [2, 2.5) × [0, 0.5) × [0, 0.5): centroid (2.2, 0.2, 0.2); the middle point is nearest.
  cloud.points.push_back(point(2.05f, 0.05f, 0.05f, 3, 0.01f));
  cloud.points.push_back(point(2.21f, 0.19f, 0.22f, 4, 0.02f));
  cloud.points.push_back(point(2.34f, 0.36f, 0.33f, 5, 0.03f));
  // Another voxel, alone.
  cloud.points.push_back(point(-3.1f, 1.2f, 0.7f, 7, 0.07f));
  // No return (origin) and a non-finite point: dropped.
  cloud.points.push_back(point(0.f, 0.f, 0.f, 1, 0.f));
  cloud.points.push_back(point(std::nanf(""), 1.f, 1.f, 1, 0.f));
  VoxelFilterOptions options;
  options.leaf_m = 0.5;
  const PointCloud out = voxelFilter(cloud, options);
  ASSERT_EQ(out.points.size(), 2u);
  std::set<std::tuple<float, std::uint16_t, float>> kept;
  for (const auto& p : out.points) kept.insert({p.x, p.ring, p.time_offset_s});
  EXPECT_TRUE(kept.count({2.21f, 4, 0.02f}));
  EXPECT_TRUE(kept.count({-3.1f, 7, 0.07f}));
}

TEST(VoxelFilter, LeavesOnePointPerOccupiedVoxel) {
  const PointCloud cloud = test::scanRoom(test::BoxRoom{}, Pose{}, test::beams(16, -15, 15), 1024);
  VoxelFilterOptions options;
  options.leaf_m = 0.4;
  const PointCloud out = voxelFilter(cloud, options);
  std::set<std::tuple<long, long, long>> occupied;
  for (const auto& p : cloud.points)
    occupied.insert({std::lround(std::floor(p.x / 0.4)), std::lround(std::floor(p.y / 0.4)), std::lround(std::floor(p.z / 0.4))});
  EXPECT_EQ(out.points.size(), occupied.size());
  std::set<std::tuple<long, long, long>> seen;
  for (const auto& p : out.points)
    EXPECT_TRUE(seen.insert({std::lround(std::floor(p.x / 0.4)), std::lround(std::floor(p.y / 0.4)), std::lround(std::floor(p.z / 0.4))}).second);
  EXPECT_LT(out.points.size(), cloud.points.size());
}

TEST(VoxelFilter, RefusesANonPositiveLeaf) {
  VoxelFilterOptions options;
  options.leaf_m = 0.0;
  EXPECT_THROW(voxelFilter(PointCloud{}, options), std::invalid_argument);
}

// Each kept point's index in the input (what the LiDAR plugin's factor_log names): the input's
// point itself, the same points as without the indices.
TEST(VoxelFilter, NamesEachKeptPointsIndexInTheInput) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-3.f, 3.f);
  PointCloud cloud;
  for (int i = 0; i < 2000; ++i) {
    LidarPoint p;
    p.x = u(rng);
    p.y = u(rng);
    p.z = u(rng);
    p.time_offset_s = 1e-4f * static_cast<float>(i);
    cloud.points.push_back(p);
  }
  cloud.points[7].x = std::numeric_limits<float>::quiet_NaN();  // dropped, not renumbered
  VoxelFilterOptions options;
  options.leaf_m = 0.5;
  std::vector<std::uint32_t> source;
  const PointCloud out = voxelFilter(cloud, options, &source);
  ASSERT_EQ(source.size(), out.points.size());
  ASSERT_GT(out.points.size(), 100u);
  for (std::size_t k = 0; k < out.points.size(); ++k) {
    ASSERT_LT(source[k], cloud.points.size());
    EXPECT_NE(source[k], 7u);
    EXPECT_EQ(out.points[k].time_offset_s, cloud.points[source[k]].time_offset_s) << k;
    EXPECT_EQ(out.points[k].x, cloud.points[source[k]].x) << k;
  }
  EXPECT_EQ(voxelFilter(cloud, options).points.size(), out.points.size());
}

}  // namespace
}  // namespace vilog::lidar
