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

}  // namespace
}  // namespace vilog::camera
