#include "plane_points.h"

#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "lidar_test_scene.h"
#include "point_index.h"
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

// A tree's crown (a sphere of r = 2.2 m, 7 m ahead) in the room, scanned with 2 cm range noise
// and filtered to the plugin's 0.4 m map voxels: the plane-point fit (8 neighbours) takes much of
// the crown for a plane, the wider patch (16 neighbours) takes at most 1 in 20 of those (the urban
// scene's crowns otherwise bias the point-to-plane distances by ~3 cm, all to one side), and
// keeps most of the walls, floor and ceiling away from their edges.
TEST(PlanePoints, ACurvedSurfaceFailsTheWiderPatchAndWallsPassIt) {
  const test::BoxRoom room;
  const Eigen::Vector3d centre(7.0, 0.5, 0.5);
  const double radius = 2.2;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.02);
  PointCloud cloud;
  const std::vector<double> elevations = test::beams(16, -15, 15);
  for (int c = 0; c < 1024; ++c) {
    const double azimuth = 2 * M_PI * c / 1024;
    for (std::size_t r = 0; r < elevations.size(); ++r) {
      const double e = elevations[r] * M_PI / 180;
      const Eigen::Vector3d dir(std::cos(e) * std::cos(azimuth), std::cos(e) * std::sin(azimuth), std::sin(e));
      double t = room.hit(Eigen::Vector3d::Zero(), dir);
      const double b = dir.dot(centre), disc = b * b - (centre.squaredNorm() - radius * radius);
      if (disc > 0 && b - std::sqrt(disc) > 0) t = std::min(t, b - std::sqrt(disc));
      t += noise(rng);
      LidarPoint p;
      p.x = static_cast<float>(t * dir.x());
      p.y = static_cast<float>(t * dir.y());
      p.z = static_cast<float>(t * dir.z());
      p.ring = static_cast<std::uint16_t>(r);
      cloud.points.push_back(p);
    }
  }
  VoxelFilterOptions voxel;
  voxel.leaf_m = 0.4;
  const PointCloud map = voxelFilter(cloud, voxel);
  const PointIndex index(map);
  PlanePointOptions narrow;
  narrow.neighbours = 8;
  narrow.min_neighbours = 5;
  narrow.max_neighbour_distance_m = 4.0;
  const PlanePointResult result = extractPlanePoints(map, index, narrow);
  FlatPatchOptions wide;  // the plugin's defaults: 16 neighbours within 4 m, 5 cm
  int crown = 0, crown_flat = 0, wall = 0, wall_flat = 0;
  for (const PlanePoint& pp : result.points) {
    const bool flat = isFlatPatch(map, index, pp, wide);
    if ((pp.p_l - centre).norm() < radius + 0.2) {
      ++crown;
      crown_flat += flat;
      continue;
    }
    const Eigen::Vector3d n = wallNormalTowardsInside(room, pp.p_l);
    double edge = 1e9;
    for (int a = 0; a < 3; ++a)
      if (n(a) == 0) edge = std::min({edge, std::abs(pp.p_l(a) - room.lo(a)), std::abs(pp.p_l(a) - room.hi(a))});
    if (edge < 2.0 || (pp.p_l - centre).norm() < radius + 2.0) continue;  // edges, and the crown's shadow
    ++wall;
    wall_flat += flat;
  }
  std::cout << "[ flat patch ] crown " << crown_flat << "/" << crown << " walls " << wall_flat << "/" << wall << "\n";
  ASSERT_GT(crown, 20) << "the narrow fit passes part of the crown: nothing to reject otherwise";
  EXPECT_LE(crown_flat, crown / 20);
  ASSERT_GT(wall, 300);
  EXPECT_GT(wall_flat, 0.8 * wall);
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

// The points are tested in chunks on several threads: the result must not depend on how many.
TEST(PlanePoints, TheSameOnAnyNumberOfThreads) {
  PointCloud cloud = readKittiBin(test::sharedData("lidar/kitti_hdl64_patchworkpp/000000.bin"));
  assignRingsFromElevation(cloud, test::kittiRingOptions());
  const PointCloud filtered = voxelFilter(cloud, VoxelFilterOptions{});
  const PointIndex index(filtered);
  PlanePointOptions options;
  options.threads = 1;
  const PlanePointResult serial = extractPlanePoints(filtered, index, options);
  ASSERT_GT(serial.tested, 4 * 1024);  // several chunks
  for (int threads : {2, 3, 0}) {
    options.threads = threads;
    const PlanePointResult parallel = extractPlanePoints(filtered, index, options);
    EXPECT_EQ(parallel.tested, serial.tested);
    EXPECT_EQ(parallel.too_few_neighbours, serial.too_few_neighbours);
    EXPECT_EQ(parallel.one_ring, serial.one_ring);
    EXPECT_EQ(parallel.not_planar, serial.not_planar);
    ASSERT_EQ(parallel.points.size(), serial.points.size()) << threads << " threads";
    for (std::size_t k = 0; k < serial.points.size(); ++k) {
      ASSERT_EQ(parallel.points[k].index, serial.points[k].index) << threads << " threads, point " << k;
      ASSERT_EQ(parallel.points[k].n_l, serial.points[k].n_l);
      ASSERT_EQ(parallel.points[k].d, serial.points[k].d);
    }
  }
  options.threads = -1;
  EXPECT_THROW(extractPlanePoints(filtered, index, options), std::invalid_argument);
}

}  // namespace
}  // namespace vilog::lidar
