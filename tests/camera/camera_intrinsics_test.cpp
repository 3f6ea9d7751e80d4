// PinholeRadtan: undistort() inverts distort() over the image of the i2Nav-Robot camera (the
// simulator's model), its Jacobian agrees with central differences, and what it cannot invert
// (beyond the monotonic region, NaN) it refuses.
#include "camera_intrinsics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vilog::camera {
namespace {

PinholeRadtan i2navLeft() {
  PinholeRadtan K;
  K.fx = 1064.8950;
  K.fy = 1065.2546;
  K.cx = 801.4049;
  K.cy = 624.6878;
  K.k1 = -0.1516;
  K.k2 = 0.0942;
  K.p1 = 0.000169;
  K.p2 = -0.000142;
  K.k3 = -0.0229;
  K.width = 1600;
  K.height = 1200;
  return K;
}

TEST(CameraIntrinsics, UndistortInvertsDistortOverTheImage) {
  const PinholeRadtan K = i2navLeft();
  int checked = 0;
  for (double u = 0.5; u < K.width; u += 53.0) {
    for (double v = 0.5; v < K.height; v += 47.0) {
      const Eigen::Vector2d pixel(u, v);
      const auto x = K.undistort(pixel);
      ASSERT_TRUE(x.has_value()) << u << ", " << v;
      EXPECT_LT((K.distort(*x) - pixel).norm(), 1e-8) << u << ", " << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(CameraIntrinsics, DistortionJacobianMatchesCentralDifferences) {
  const PinholeRadtan K = i2navLeft();
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.6, -0.4),
                                  Eigen::Vector2d(-0.7, 0.5), Eigen::Vector2d(0.2, 0.55)}) {
    Eigen::Matrix2d J;
    K.distort(x, &J);
    const double h = 1e-6;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d d = Eigen::Vector2d::Zero();
      d[k] = h;
      const Eigen::Vector2d numeric = (K.distort(x + d) - K.distort(x - d)) / (2 * h);
      EXPECT_LT((J.col(k) - numeric).norm(), 1e-5 * numeric.norm()) << x.transpose() << " col " << k;
    }
  }
}

TEST(CameraIntrinsics, RefusesWhatItCannotInvert) {
  const PinholeRadtan K = i2navLeft();
  EXPECT_FALSE(K.undistort(Eigen::Vector2d(std::nan(""), 3.0)).has_value());
  // Far outside the monotonic region (r² ≤ 1.3).
  EXPECT_FALSE(K.undistort(Eigen::Vector2d(8000.0, 6000.0)).has_value());
  EXPECT_FALSE(K.inImage(Eigen::Vector2d(-0.1, 10.0)));
  EXPECT_FALSE(K.inImage(Eigen::Vector2d(10.0, 1200.0)));
  EXPECT_TRUE(K.inImage(Eigen::Vector2d(0.0, 1199.9)));
}

}  // namespace
}  // namespace vilog::camera
