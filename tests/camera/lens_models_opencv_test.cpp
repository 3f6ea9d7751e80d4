// The two lens models against OpenCV's own implementations of them: PinholeRadtan::distort
// against cv::projectPoints (k1 k2 p1 p2 k3), PinholeEquidistant::distort against
// cv::fisheye::distortPoints, and both undistort() against cv::undistortPoints /
// cv::fisheye::undistortPoints. Two independent codes of one published model.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "camera_equidistant.h"
#include "camera_intrinsics.h"

namespace vilog::camera {
namespace {

std::vector<cv::Point2d> normalisedGrid(double extent) {
  std::vector<cv::Point2d> x;
  for (double a = -extent; a <= extent + 1e-9; a += extent / 6) {
    for (double b = -extent; b <= extent + 1e-9; b += extent / 5) x.emplace_back(a, 0.8 * b);
  }
  return x;
}

TEST(LensModelsAgainstOpenCV, RadtanDistortsAsProjectPoints) {
  PinholeRadtan K;
  K.fx = 458.654, K.fy = 457.296, K.cx = 367.215, K.cy = 248.375;  // EuRoC cam0
  K.k1 = -0.28340811, K.k2 = 0.07395907, K.p1 = 0.00019359, K.p2 = 1.76187114e-05, K.k3 = 0.0;
  K.width = 752, K.height = 480;
  const cv::Matx33d camera(K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  const std::vector<double> d{K.k1, K.k2, K.p1, K.p2, K.k3};
  const std::vector<cv::Point2d> x = normalisedGrid(0.75);
  std::vector<cv::Point3d> X;
  for (const auto& p : x) X.emplace_back(p.x, p.y, 1.0);
  std::vector<cv::Point2d> uv;
  cv::projectPoints(X, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera, d, uv);
  std::vector<cv::Point2d> back;
  cv::undistortPoints(uv, back, camera, d, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Eigen::Vector2d ours = K.distort({x[i].x, x[i].y});
    EXPECT_LT((ours - Eigen::Vector2d(uv[i].x, uv[i].y)).norm(), 1e-9) << x[i];
    const auto xy = K.undistort(ours);
    ASSERT_TRUE(xy.has_value()) << x[i];
    // OpenCV's iteration stops earlier than ours: agreement to its tolerance.
    EXPECT_LT((*xy - Eigen::Vector2d(back[i].x, back[i].y)).norm(), 1e-5) << x[i];
  }
}

TEST(LensModelsAgainstOpenCV, EquidistantDistortsAsFisheye) {
  PinholeEquidistant K;  // TUM-VI cam0
  K.fx = 190.97847715128717, K.fy = 190.9733070521226, K.cx = 254.93170605935475, K.cy = 256.8974428996504;
  K.k1 = 0.0034823894022493434, K.k2 = 0.0007150348452162257, K.k3 = -0.0020532361418706202,
  K.k4 = 0.00020293673591811182;
  K.width = K.height = 512;
  const cv::Matx33d camera(K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
  const cv::Vec4d d(K.k1, K.k2, K.k3, K.k4);
  const std::vector<cv::Point2d> x = normalisedGrid(3.0);  // out to ~75°
  std::vector<cv::Point2d> uv;
  cv::fisheye::distortPoints(x, uv, camera, d);
  std::vector<cv::Point2d> back;
  cv::fisheye::undistortPoints(uv, back, camera, d, cv::noArray(), cv::noArray(),
                               cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Eigen::Vector2d ours = K.distort({x[i].x, x[i].y});
    EXPECT_LT((ours - Eigen::Vector2d(uv[i].x, uv[i].y)).norm(), 1e-9) << x[i];
    const auto xy = K.undistort(ours);
    ASSERT_TRUE(xy.has_value()) << x[i];
    EXPECT_LT((*xy - Eigen::Vector2d(back[i].x, back[i].y)).norm(), 1e-6 * (1.0 + cv::norm(x[i]))) << x[i];
  }
}

}  // namespace
}  // namespace vilog::camera
