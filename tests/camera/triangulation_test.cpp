// triangulate(): the point of noise-free rays from three camera poses; the parallax it reports;
// a point behind a camera and a single ray refused.
#include "triangulation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace vilog::camera {
namespace {

Ray rayOf(const Pose& T_w_c, const Eigen::Vector3d& p_w) {
  const Eigen::Vector3d p_c = T_w_c.inverse() * p_w;
  return Ray{T_w_c, Eigen::Vector2d(p_c.x() / p_c.z(), p_c.y() / p_c.z())};
}

// Cameras looking along +x of w (z_c = x_w), moving along y.
Pose cameraAt(double y) {
  Eigen::Matrix3d R_w_c;
  R_w_c << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return Pose(Eigen::Vector3d(0.0, y, 1.5), Eigen::Quaterniond(R_w_c));
}

TEST(Triangulation, RecoversThePointOfNoiseFreeRays) {
  const Eigen::Vector3d p_w(20.0, 3.0, 2.5);
  const std::vector<Ray> rays{rayOf(cameraAt(0.0), p_w), rayOf(cameraAt(0.5), p_w),
                              rayOf(cameraAt(1.2), p_w)};
  const auto t = triangulate(rays, 0.5);
  ASSERT_TRUE(t.has_value());
  EXPECT_LT((t->p_w - p_w).norm(), 1e-6);
  // The widest angle from the first ray: cameras 1.2 m apart, the point ~20 m away.
  const Eigen::Vector3d a = p_w - cameraAt(0.0).p, b = p_w - cameraAt(1.2).p;
  EXPECT_NEAR(t->parallax_rad, std::acos(a.normalized().dot(b.normalized())), 1e-9);
  EXPECT_GT(t->parallax_rad, 0.05);
}

TEST(Triangulation, RefusesOneRayAndPointsBehindACamera) {
  const Eigen::Vector3d p_w(20.0, 3.0, 2.5);
  EXPECT_FALSE(triangulate({rayOf(cameraAt(0.0), p_w)}, 0.5).has_value());
  // Nearer than min_depth in front of the cameras.
  EXPECT_FALSE(triangulate({rayOf(cameraAt(0.0), p_w), rayOf(cameraAt(1.0), p_w)}, 25.0).has_value());
  // Rays that meet behind the cameras: the ray of a point behind, as its projection gives it.
  const Eigen::Vector3d behind(-20.0, 3.0, 2.5);
  EXPECT_FALSE(triangulate({rayOf(cameraAt(0.0), behind), rayOf(cameraAt(1.0), behind)}, 0.5).has_value());
}

// Five rays of one point, 0.7 px noise (fx 1065); ray `wrong` (if any) shows a pixel
// `offset_px` away instead.
std::vector<Ray> fiveRays(const Eigen::Vector3d& p_w, int wrong, double offset_px) {
  std::vector<Ray> rays;
  const double noise[5][2] = {{0.3, -0.5}, {-0.7, 0.2}, {0.1, 0.9}, {-0.4, -0.6}, {0.8, 0.1}};
  for (int k = 0; k < 5; ++k) {
    Ray r = rayOf(cameraAt(0.4 * k), p_w);
    r.xy += Eigen::Vector2d(noise[k][0], noise[k][1]) * 0.7 / 1065.0;
    if (k == wrong) r.xy += Eigen::Vector2d(offset_px, 0.5 * offset_px) / 1065.0;
    rays.push_back(r);
  }
  return rays;
}

TEST(TriangulateConsistent, KeepsEveryConsistentRay) {
  const Eigen::Vector3d p_w(20.0, 3.0, 2.5);
  const std::vector<Eigen::Matrix2d> S(5, Eigen::Matrix2d::Identity() * 1065.0 / 0.7);
  const auto t = triangulateConsistent(fiveRays(p_w, -1, 0.0), S, 0.5, 13.8155);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->inlier, std::vector<bool>(5, true));
  EXPECT_LT((t->point.p_w - p_w).norm(), 0.5);
}

TEST(TriangulateConsistent, DropsAWrongRayAnywhere) {
  const Eigen::Vector3d p_w(20.0, 3.0, 2.5);
  const std::vector<Eigen::Matrix2d> S(5, Eigen::Matrix2d::Identity() * 1065.0 / 0.7);
  for (int wrong = 0; wrong < 5; ++wrong) {
    for (double offset_px : {8.0, 60.0, 400.0}) {
      const std::vector<Ray> rays = fiveRays(p_w, wrong, offset_px);
      // All five together miss the point (or cannot be triangulated at all).
      const auto all = triangulate(rays, 0.5);
      const auto t = triangulateConsistent(rays, S, 0.5, 13.8155);
      ASSERT_TRUE(t.has_value()) << "wrong ray " << wrong << ", " << offset_px << " px";
      std::vector<bool> expected(5, true);
      expected[static_cast<std::size_t>(wrong)] = false;
      EXPECT_EQ(t->inlier, expected) << "wrong ray " << wrong << ", " << offset_px << " px";
      EXPECT_LT((t->point.p_w - p_w).norm(), 0.5) << "wrong ray " << wrong << ", " << offset_px << " px";
      if (all) EXPECT_GT((all->p_w - p_w).norm(), (t->point.p_w - p_w).norm());
    }
  }
}

TEST(TriangulateConsistent, TwoDisagreeingRaysGiveNothing) {
  const Eigen::Vector3d p_w(20.0, 3.0, 2.5);
  std::vector<Ray> rays{rayOf(cameraAt(0.0), p_w), rayOf(cameraAt(0.8), p_w)};
  rays[1].xy.y() += 30.0 / 1065.0;  // off the epipolar line: no point fits both
  const std::vector<Eigen::Matrix2d> S(2, Eigen::Matrix2d::Identity() * 1065.0 / 0.7);
  EXPECT_FALSE(triangulateConsistent(rays, S, 0.5, 13.8155).has_value());
  EXPECT_FALSE(triangulateConsistent(rays, {S[0]}, 0.5, 13.8155).has_value());  // one S for two rays
}

}  // namespace
}  // namespace vilog::camera
