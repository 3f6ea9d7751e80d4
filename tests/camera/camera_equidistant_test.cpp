// PinholeEquidistant (and CameraModel over both lens models): undistort() inverts distort() over
// the image of a real fisheye (TUM-VI's cam0, Kannala–Brandt calibration), the Jacobian agrees
// with central differences, what it cannot invert it refuses. The agreement with OpenCV's own
// cv::fisheye and cv::projectPoints is in tracker_lens_models_test.cpp (that program links OpenCV).
#include "camera_equidistant.h"

#include <gtest/gtest.h>

#include <cmath>

#include "camera_model.h"

namespace vilog::camera {
namespace {

// TUM-VI dataset-room cam0 (512 × 512, 190° lens), equidistant model from its calibration.
PinholeEquidistant tumviCam0() {
  PinholeEquidistant K;
  K.fx = 190.97847715128717;
  K.fy = 190.9733070521226;
  K.cx = 254.93170605935475;
  K.cy = 256.8974428996504;
  K.k1 = 0.0034823894022493434;
  K.k2 = 0.0007150348452162257;
  K.k3 = -0.0020532361418706202;
  K.k4 = 0.00020293673591811182;
  K.width = 512;
  K.height = 512;
  return K;
}

TEST(CameraEquidistant, UndistortInvertsDistortOverTheImage) {
  const PinholeEquidistant K = tumviCam0();
  int checked = 0, refused = 0;
  for (double u = 0.5; u < K.width; u += 13.0) {
    for (double v = 0.5; v < K.height; v += 11.0) {
      const Eigen::Vector2d pixel(u, v);
      const double theta_d = std::hypot((u - K.cx) / K.fx, (v - K.cy) / K.fy);
      const auto x = K.undistort(pixel);
      // The image corners lie beyond 80° (θ_d > 1.4): refused there, inverted everywhere else.
      if (theta_d > 1.45) {
        refused += !x.has_value();
        continue;
      }
      if (theta_d > 1.35) continue;  // the band around the limit: either is right
      ASSERT_TRUE(x.has_value()) << u << ", " << v;
      EXPECT_LT((K.distort(*x) - pixel).norm(), 1e-8) << u << ", " << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(refused, 10);
}

TEST(CameraEquidistant, RoundTripFromNormalisedCoordinates) {
  const PinholeEquidistant K = tumviCam0();
  for (double angle = 0.0; angle < 2.0 * M_PI; angle += 0.7) {
    for (double theta = 0.0; theta < 1.35; theta += 0.1) {
      const Eigen::Vector2d x = std::tan(theta) * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      const auto back = K.undistort(K.distort(x));
      ASSERT_TRUE(back.has_value()) << theta << " " << angle;
      // Relative: tan θ grows to ~4.5 at 77°.
      EXPECT_LT((*back - x).norm(), 1e-10 * (1.0 + x.norm())) << theta << " " << angle;
    }
  }
}

TEST(CameraEquidistant, DistortionJacobianMatchesCentralDifferences) {
  const PinholeEquidistant K = tumviCam0();
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1e-10, -2e-10),
                                  Eigen::Vector2d(0.6, -0.4), Eigen::Vector2d(-2.5, 1.5),
                                  Eigen::Vector2d(0.2, 0.55)}) {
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

TEST(CameraEquidistant, RefusesWhatItCannotInvert) {
  PinholeEquidistant K = tumviCam0();
  EXPECT_FALSE(K.undistort(Eigen::Vector2d(std::nan(""), 3.0)).has_value());
  EXPECT_FALSE(K.undistort(Eigen::Vector2d(K.cx + 2000.0, K.cy)).has_value());  // θ_d ≈ 10
  // A polynomial that turns over (k1 < 0 large): θ_d(θ) has a maximum; beyond it, refused.
  K.k1 = -0.4;
  K.k2 = K.k3 = K.k4 = 0.0;
  // θ_d = θ − 0.4 θ³ peaks at θ = 0.913, θ_d = 0.608.
  EXPECT_FALSE(K.undistort(Eigen::Vector2d(K.cx + 0.7 * K.fx, K.cy)).has_value());
  EXPECT_TRUE(K.undistort(Eigen::Vector2d(K.cx + 0.4 * K.fx, K.cy)).has_value());
}

TEST(CameraModel, DispatchesToTheNamedLensModel) {
  const CameraModel fisheye = equidistantCamera(tumviCam0());
  PinholeRadtan radtan;
  radtan.fx = radtan.fy = 460.0;
  radtan.cx = 376.0;
  radtan.cy = 240.0;
  radtan.k1 = -0.28;
  radtan.k2 = 0.07;
  radtan.width = 752;
  radtan.height = 480;
  const CameraModel pinhole = radtanCamera(radtan);
  const Eigen::Vector2d x(0.3, -0.2);
  EXPECT_LT((fisheye.distort(x) - tumviCam0().distort(x)).norm(), 1e-12);
  EXPECT_LT((pinhole.distort(x) - radtan.distort(x)).norm(), 1e-12);
  // The two lenses differ, so the dispatch is seen.
  EXPECT_GT((fisheye.distort(x) - pinhole.distort(x)).norm(), 10.0);
  for (const CameraModel* m : {&fisheye, &pinhole}) {
    const Eigen::Vector2d pixel = m->distort(x);
    const auto back = m->undistort(pixel);
    ASSERT_TRUE(back.has_value());
    EXPECT_LT((*back - x).norm(), 1e-10);
  }
  EXPECT_EQ(fisheye.width(), 512);
  EXPECT_EQ(pinhole.height(), 480);
  EXPECT_DOUBLE_EQ(pinhole.meanFocal(), 460.0);
}

}  // namespace
}  // namespace vilog::camera
