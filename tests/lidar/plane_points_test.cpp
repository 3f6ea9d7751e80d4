#include "plane_points.h"

#include <cmath>

#include <gtest/gtest.h>

#include "lidar_test_scene.h"
#include "ring_from_elevation.h"
#include "scan_files.h"
#include "voxel_filter.h"

namespace vilog::lidar {
namespace {

// Which wall of the room a point (in the world frame) is on: the face it is nearest.
Eigen::Vector3d wallNormalTowardsInside(const test::BoxRoom& room, const Eigen::Vector3d& p_w) {
  double best = 1e9;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(p_w(a) - room.lo(a)) < best) { best = std::abs(p_w(a) - room.lo(a)); n = Eigen::Vector3d::Unit(a); }
    if (std::abs(p_w(a) - room.hi(a)) < best) { best = std::abs(p_w(a) - room.hi(a)); n = -Eigen::Vector3d::Unit(a); }
  }
  return n;
}

TEST(PlanePoints, SyntheticWallsGiveTheirNormalsAndOffsets) {
  const test::BoxRoom room;
  const Pose T_w_l(Eigen::Vector3d(0.5, -0.3, 0.2), Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())));
  const PointCloud cloud = test::scanRoom(room, T_w_l, test::beams(16, -15, 15), 1024, 0.005);
  VoxelFilterOptions voxel;
  voxel.leaf_m = 0.2;
  const PointCloud filtered = voxelFilter(cloud, voxel);
  const PlanePointResult result = extractPlanePoints(filtered);
  ASSERT_GT(result.points.size(), filtered.points.size() / 2);
  int checked = 0;
  for (const PlanePoint& pp : result.points) {
    const Eigen::Vector3d p_w = T_w_l * pp.p_l;
    // Points near an edge of the room have neighbours on two walls: not planar, skip them.
    const Eigen::Vector3d n_w = wallNormalTowardsInside(room, p_w);
    double edge = 1e9;
    for (int a = 0; a < 3; ++a)
      if (n_w(a) == 0) edge = std::min({edge, std::abs(p_w(a) - room.lo(a)), std::abs(p_w(a) - room.hi(a))});
    if (edge < 1.0) continue;
    ++checked;
    const Eigen::Vector3d n_l_true = T_w_l.q.inverse() * n_w;  // the inside normal faces the sensor
    EXPECT_GT(pp.n_l.dot(n_l_true), std::cos(2.0 * M_PI / 180)) << "point " << pp.index;
    EXPECT_NEAR(pp.n_l.dot(pp.p_l) + pp.d, 0.0, 0.02);
    EXPECT_LT(pp.sigma_m, 0.03);
    EXPECT_GE(pp.planarity, 0.5);
  }
  EXPECT_GT(checked, 1000);
}

TEST(PlanePoints, OneRingsNeighboursAreRejected) {
  // A single scan line on a wall: its neighbours are collinear, the "plane" is not determined.
  const PointCloud cloud = test::scanRoom(test::BoxRoom{}, Pose{}, {-5.0}, 4096, 0.0);
  const PlanePointResult result = extractPlanePoints(cloud);
  EXPECT_TRUE(result.points.empty());
  EXPECT_GT(result.one_ring, result.tested / 2);
  // The same line with two rings' labels alternating does get past the ring rule, and then fails
  // on planarity (λ1 ≈ 0) almost everywhere: the rings rule is not the only guard.
  PointCloud relabelled = cloud;
  for (std::size_t i = 0; i < relabelled.points.size(); ++i) relabelled.points[i].ring = static_cast<std::uint16_t>(i % 2);
  const PlanePointResult relabelled_result = extractPlanePoints(relabelled);
  // (Only where the line bends at a corner of the room do two segments span a plane.)
  EXPECT_LT(relabelled_result.points.size(), static_cast<std::size_t>(relabelled_result.tested / 50));
  EXPECT_EQ(relabelled_result.one_ring, 0);
}

TEST(PlanePoints, ScatteredPointsAreNotPlanar) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  PointCloud cloud;
  for (int i = 0; i < 2000; ++i) {
    LidarPoint p;
    // 2000 points in a 3 m cube: neighbourhoods ~0.5 m across, as thick as they are wide.
    p.x = static_cast<float>(5 + 3 * u(rng));
    p.y = static_cast<float>(3 * u(rng));
    p.z = static_cast<float>(3 * u(rng));
    p.ring = static_cast<std::uint16_t>(i % 8);
    cloud.points.push_back(p);
  }
  const PlanePointResult result = extractPlanePoints(cloud);
  EXPECT_LT(result.points.size(), cloud.points.size() / 50);
}

TEST(PlanePoints, KittiGroundPointsHaveUpwardNormals) {
  PointCloud cloud = readKittiBin(test::sharedData("lidar/kitti_hdl64_patchworkpp/000000.bin"));
  assignRingsFromElevation(cloud, test::kittiRingOptions());
  const PointCloud filtered = voxelFilter(cloud, VoxelFilterOptions{});
  const PlanePointResult result = extractPlanePoints(filtered);
  ASSERT_GT(result.points.size(), filtered.points.size() / 5);
  // The road within 15 m, about 1.73 m below the sensor (KITTI's mounting height).
  int ground = 0;
  int upward = 0;  // within 10° of the sensor's z (the association's normal gate is 15°)
  for (const PlanePoint& pp : result.points) {
    if (pp.p_l.head<2>().norm() > 15 || std::abs(pp.p_l.z() + 1.73) > 0.15) continue;
    ++ground;
    if (pp.n_l.z() > std::cos(10.0 * M_PI / 180)) ++upward;
  }
  ASSERT_GT(ground, 500);
  EXPECT_GT(upward, 0.9 * ground);
}

}  // namespace
}  // namespace vilog::lidar
