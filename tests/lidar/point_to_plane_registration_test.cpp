#include "point_to_plane_registration.h"

#include <cmath>
#include <algorithm>
#include <fstream>

#include <gtest/gtest.h>

#include "lidar_test_scene.h"
#include "front_end.h"
#include "plane_points.h"
#include "point_to_plane_residual.h"
#include "ring_from_elevation.h"
#include "scan_files.h"
#include "vilog/so3.h"
#include "voxel_filter.h"

namespace vilog::lidar {
namespace {

constexpr double kDeg = M_PI / 180.0;

double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return so3::log(a.inverse() * b).norm(); }

// The front end of one real sweep: rings from elevation, 0.2 m voxels, plane points.
FrontEndSweep frontEnd(PointCloud cloud, const RingFromElevationOptions& rings) {
  FrontEndOptions options;
  options.rings_from_elevation = rings;
  return runFrontEnd(std::move(cloud), options);
}

TEST(PointToPlaneRegistration, ResidualVanishesAtTheTruthOnASyntheticScene) {
  // Beams from −25° to 15° (a 16-beam head tilted down): floor and ceiling are seen well enough
  // that z is observed as firmly as x and y.
  const test::BoxRoom room;
  const Pose T_w_target(Eigen::Vector3d(0.2, 0.1, 0.0), Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ())));
  const Pose T_w_source(Eigen::Vector3d(1.0, -0.3, 0.1),
                        Eigen::Quaterniond(Eigen::AngleAxisd(0.12, Eigen::Vector3d(0.1, -0.2, 1).normalized())));
  const std::vector<double> elevations = test::beams(16, -25, 15);
  const PointCloud source = voxelFilter(test::scanRoom(room, T_w_source, elevations, 1024), VoxelFilterOptions{});
  const PlaneMap target(voxelFilter(test::scanRoom(room, T_w_target, elevations, 1024), VoxelFilterOptions{}));
  const std::vector<PlanePoint> planes = extractPlanePoints(source).points;
  const Pose T_target_source = T_w_target.inverse() * T_w_source;

  // With the room's own walls, taken into the target frame, the residual vanishes at the truth.
  int on_walls = 0;
  for (const PlanePoint& pp : planes) {
    const Eigen::Vector3d p_w = T_w_source * pp.p_l;
    for (int a = 0; a < 3; ++a)
      for (double face : {room.lo(a), room.hi(a)}) {
        if (std::abs(p_w(a) - face) > 1e-5 * std::max(1.0, std::abs(face))) continue;
        const Eigen::Vector3d n_w = Eigen::Vector3d::Unit(a);  // n_w·x − face = 0
        const Eigen::Vector3d n_t = T_w_target.q.inverse() * n_w;
        const double d_t = n_w.dot(T_w_target.p) - face;
        EXPECT_NEAR(pointToPlaneResidual(T_target_source, pp.p_l, n_t, d_t), 0.0, 1e-5);
        ++on_walls;
      }
  }
  EXPECT_GT(on_walls, 1000);
  // With the planes fitted in the target's sweep: the same, bar the few fitted across an edge.
  const std::vector<PlaneCorrespondence> pairs = associatePlanes(planes, T_target_source, target);
  ASSERT_GT(pairs.size(), 1000u);
  std::vector<double> abs_residuals;
  for (const auto& c : pairs) abs_residuals.push_back(std::abs(pointToPlaneResidual(T_target_source, c.p_i, c.n_j, c.d_j)));
  std::sort(abs_residuals.begin(), abs_residuals.end());
  std::printf("synthetic: %zu pairs, |r| median %.2e, 99%% %.2e, max %.2e\n", abs_residuals.size(), abs_residuals[abs_residuals.size() / 2],
              abs_residuals[abs_residuals.size() * 99 / 100], abs_residuals.back());
  // Exact planes but for the few fitted across an edge of the room (floor and wall).
  EXPECT_LT(abs_residuals[abs_residuals.size() / 2], 1e-5);
  EXPECT_LT(abs_residuals[abs_residuals.size() * 95 / 100], 1e-4);

  // From 0.3 m and 3° off, registration returns to the truth.
  Pose guess = T_target_source;
  guess.p += Eigen::Vector3d(0.2, -0.2, 0.1);
  guess.q = so3::exp(Eigen::Vector3d(0.01, -0.02, 0.04)) * guess.q;
  const RegistrationResult result = registerPointToPlane(planes, target, guess);
  EXPECT_TRUE(result.converged);
  EXPECT_LT((result.T_target_source.p - T_target_source.p).norm(), 1e-3);
  EXPECT_LT(angleBetween(result.T_target_source.q, T_target_source.q), 0.01 * kDeg);
}

TEST(PointToPlaneRegistration, FastGicpPairWithinItsTolerances) {
  const std::string dir = test::sharedData("lidar/fast_gicp_pair/");
  const FrontEndSweep source = frontEnd(readPcd(dir + "251371071.pcd"), RingFromElevationOptions{});
  const FrontEndSweep target = frontEnd(readPcd(dir + "251370668.pcd"), RingFromElevationOptions{});
  std::ifstream in(dir + "relative.txt");
  ASSERT_TRUE(in) << dir << "relative.txt";
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) in >> M(r, c);
  const Pose T_target_source_ref = Pose::fromMatrix(M);

  const PlaneMap& map = *target.map;
  const RegistrationResult result = registerPointToPlane(source.plane_points, map, Pose{});
  const Pose error = T_target_source_ref.inverse() * result.T_target_source;
  std::printf("fast_gicp pair: p = (%.4f, %.4f, %.4f), error %.4f m, %.3f deg, %d pairs, %d rounds\n",
              result.T_target_source.p.x(), result.T_target_source.p.y(), result.T_target_source.p.z(),
              error.p.norm(), so3::log(error.q).norm() / kDeg, result.correspondences, result.outer_iterations);
  // fast_gicp's own test (src/test/gicp_test.cpp): 0.05 m and 1.0°.
  EXPECT_TRUE(result.converged);
  EXPECT_LT(error.p.norm(), 0.05);
  EXPECT_LT(so3::log(error.q).norm(), 1.0 * kDeg);

  // Backward, as fast_gicp's test also does: the target onto the source, inverted.
  const PlaneMap& source_map = *source.map;
  const RegistrationResult backward = registerPointToPlane(target.plane_points, source_map, Pose{});
  const Pose backward_error = T_target_source_ref.inverse() * backward.T_target_source.inverse();
  std::printf("fast_gicp pair backward: error %.4f m, %.3f deg\n", backward_error.p.norm(), so3::log(backward_error.q).norm() / kDeg);
  EXPECT_TRUE(backward.converged);
  EXPECT_LT(backward_error.p.norm(), 0.05);
  EXPECT_LT(so3::log(backward_error.q).norm(), 1.0 * kDeg);
}

TEST(PointToPlaneRegistration, KittiPairNearTheReferenceIcp) {
  const std::string dir = test::sharedData("lidar/kitti_hdl64_patchworkpp/");
  const FrontEndSweep source = frontEnd(readKittiBin(dir + "000001.bin"), test::kittiRingOptions());
  const FrontEndSweep target = frontEnd(readKittiBin(dir + "000000.bin"), test::kittiRingOptions());
  const PlaneMap& map = *target.map;
  const RegistrationResult result = registerPointToPlane(source.plane_points, map, Pose{});
  const Eigen::Vector3d yaw_pitch_roll = so3::yawPitchRoll(result.T_target_source.q.toRotationMatrix());
  std::printf("KITTI pair: p = (%.4f, %.4f, %.4f), ypr (%.3f, %.3f, %.3f) deg, %d pairs, %d rounds\n",
              result.T_target_source.p.x(), result.T_target_source.p.y(), result.T_target_source.p.z(),
              yaw_pitch_roll(0) / kDeg, yaw_pitch_roll(1) / kDeg, yaw_pitch_roll(2) / kDeg,
              result.correspondences, result.outer_iterations);
  // Another point-to-plane ICP's answer (../shared/data/lidar/README.md), not the truth.
  EXPECT_TRUE(result.converged);
  EXPECT_LT((result.T_target_source.p - Eigen::Vector3d(0.684, 0.002, 0.008)).norm(), 0.05);
  // The README gives that ICP's rotation only as "yaw about 0.2°".
  EXPECT_NEAR(yaw_pitch_roll(0) / kDeg, 0.2, 0.2);
}

}  // namespace
}  // namespace vilog::lidar
