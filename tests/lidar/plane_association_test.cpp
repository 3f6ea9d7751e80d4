#include "plane_association.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "lidar_test_scene.h"
#include "plane_points.h"
#include "voxel_filter.h"

namespace vilog::lidar {
namespace {

PointCloud planeGrid(const Eigen::Vector3d& n, double d, double noise_m, unsigned seed) {
  // Points of n·x + d = 0 on a 0.1 m grid over 6 m × 6 m around the foot of the origin.
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m > 0 ? noise_m : 1.0);
  const Eigen::Vector3d u = n.unitOrthogonal();
  const Eigen::Vector3d v = n.cross(u);
  PointCloud cloud;
  for (int a = -30; a <= 30; ++a)
    for (int b = -30; b <= 30; ++b) {
      Eigen::Vector3d p = -d * n + 0.1 * a * u + 0.1 * b * v;
      if (noise_m > 0) p += noise(rng) * n;
      LidarPoint lp;
      lp.x = static_cast<float>(p.x());
      lp.y = static_cast<float>(p.y());
      lp.z = static_cast<float>(p.z());
      lp.ring = static_cast<std::uint16_t>(b + 30);  // a row of the grid a ring
      cloud.points.push_back(lp);
    }
  return cloud;
}

TEST(PlaneAssociation, FitsThePlaneNearAPoint) {
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  const PlaneMap map(planeGrid(n, 1.5, 0.0, 1));
  const auto plane = map.fitPlane(-1.5 * n + Eigen::Vector3d(0.3, 0.2, 0.0).cross(n) + 0.04 * n, PlaneFitOptions{});
  ASSERT_TRUE(plane.has_value());
  // n is turned towards the origin: the origin is on the +n side (n·0 + d > 0).
  EXPECT_GT(plane->d_j, 0);
  EXPECT_NEAR(std::abs(plane->n_j.dot(n)), 1.0, 1e-9);
  EXPECT_NEAR(plane->d_j, 1.5, 1e-6);
  EXPECT_EQ(plane->support, PlaneFitOptions{}.neighbours);
  EXPECT_LT(plane->max_distance_m, 1e-6);
}

// One ring of a far building's corner: two facades meet at (20, 30), the ring runs along both at
// one height, the next ring is 3 m higher (a 16-beam LiDAR's spacing at ~90 m). The nearest
// points near the corner lie on a bent line, which spans a horizontal "plane" with no point off
// it — the ring's cone, ~90° from either facade. It is no plane: the neighbours must come from
// two rings, and with the next ring's points the corner is not flat.
TEST(PlaneAssociation, ARingAcrossACornerIsNoPlane) {
  PointCloud cloud;
  for (int ring = 0; ring < 2; ++ring) {
    const float z = 3.0f * static_cast<float>(ring);
    for (int k = 0; k <= 20; ++k) {
      LidarPoint a;  // the facade y = 30, x from 12 to 20
      a.x = 12.0f + 0.4f * static_cast<float>(k);
      a.y = 30.0f;
      a.z = z;
      a.ring = static_cast<std::uint16_t>(ring);
      cloud.points.push_back(a);
      LidarPoint b;  // the facade x = 20, y from 30 to 38
      b.x = 20.0f;
      b.y = 30.0f + 0.4f * static_cast<float>(k);
      b.z = z;
      b.ring = static_cast<std::uint16_t>(ring);
      cloud.points.push_back(b);
    }
  }
  const PlaneMap map(std::move(cloud));
  PlaneFitOptions options;
  options.max_neighbour_distance_m = 4.0;
  EXPECT_FALSE(map.fitPlane(Eigen::Vector3d(20.0, 30.0, 0.0), options).has_value());
  // Along one facade, away from the corner, the two rings span the facade's plane.
  const auto facade = map.fitPlane(Eigen::Vector3d(14.0, 30.0, 1.5), options);
  ASSERT_TRUE(facade.has_value());
  EXPECT_NEAR(std::abs(facade->n_j.y()), 1.0, 1e-6);
}

TEST(PlaneAssociation, RejectsAPlaneWhosePointsSpreadOffIt) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  const PlaneMap map(planeGrid(n, 1.5, 0.08, 2));
  int valid = 0;
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d query(0.05 * (k % 10) - 0.25, 0.05 * (k / 10) - 0.25, -1.5);
    if (map.fitPlane(query, PlaneFitOptions{})) ++valid;
  }
  EXPECT_LT(valid, 10);
  // Nothing near: no plane.
  EXPECT_FALSE(map.fitPlane(Eigen::Vector3d(0, 0, 5), PlaneFitOptions{}).has_value());
}

TEST(PlaneAssociation, CapsThePairsAndSpreadsThemOverTheSweep) {
  const test::BoxRoom room;
  const PointCloud cloud_i = voxelFilter(test::scanRoom(room, Pose{}, test::beams(16, -15, 15), 1024), VoxelFilterOptions{});
  const Pose T_w_j(Eigen::Vector3d(0.3, 0.1, 0.0), Eigen::Quaterniond(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ())));
  const PlaneMap map_j(voxelFilter(test::scanRoom(room, T_w_j, test::beams(16, -15, 15), 1024), VoxelFilterOptions{}));
  const std::vector<PlanePoint> points_i = extractPlanePoints(cloud_i).points;
  const Pose T_j_i = T_w_j.inverse();  // T_w_i = identity
  AssociationOptions options;
  options.max_pairs = 200;
  const std::vector<PlaneCorrespondence> pairs = associatePlanes(points_i, T_j_i, map_j, options);
  ASSERT_EQ(pairs.size(), 200u);
  // Spread: the pairs' points come from all over frame i's plane points, not its first 200.
  std::uint32_t max_index = 0;
  for (const auto& c : pairs) max_index = std::max(max_index, c.point);
  EXPECT_GT(max_index, points_i.size() * 9 / 10);
  // At the true pose every pair's point lies on its plane (the room's walls).
  int on_plane = 0;
  for (const auto& c : pairs)
    if (std::abs(c.n_j.dot(T_j_i * c.p_i) + c.d_j) < 0.02) ++on_plane;
  EXPECT_GT(on_plane, 190);
}

}  // namespace
}  // namespace vilog::lidar
