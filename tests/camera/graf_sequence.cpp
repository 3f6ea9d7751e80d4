#include "graf_sequence.h"

#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace vilog::camera::testing {

cv::Mat loadGray(const std::string& name) {
  const std::string path = std::string(VILOG_SHARED_DATA_DIR) + "/images/" + name;
  cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error("cannot read " + path);
  return m;
}

cv::Matx33d loadH13() {
  const std::string path = std::string(VILOG_SHARED_DATA_DIR) + "/images/H1to3p.xml";
  cv::FileStorage fs(path, cv::FileStorage::READ);
  cv::Mat H;
  fs["H13"] >> H;
  if (H.empty() || H.rows != 3 || H.cols != 3) throw std::runtime_error("no 3x3 H13 in " + path);
  cv::Matx33d out;
  H.convertTo(cv::Mat(3, 3, CV_64F, out.val), CV_64F);
  return out * (1.0 / out(2, 2));
}

cv::Matx33d interpolate(const cv::Matx33d& H13, double s) {
  cv::Matx33d H = (1.0 - s) * cv::Matx33d::eye() + s * H13;
  return H * (1.0 / H(2, 2));
}

std::vector<cv::Matx33d> grafPath(int steps, double scale_u, double scale_v) {
  const cv::Matx33d H13 = loadH13();
  const cv::Matx33d S(scale_u, 0, 0, 0, scale_v, 0, 0, 0, 1);
  std::vector<cv::Matx33d> path;
  for (int k = 0; k <= steps; ++k) path.push_back(S * interpolate(H13, double(k) / steps) * S.inv());
  return path;
}

cv::Mat warp(const cv::Mat& src, const cv::Matx33d& H, cv::Size size) {
  cv::Mat dst;
  cv::warpPerspective(src, dst, cv::Mat(H), size, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return dst;
}

cv::Point2d apply(const cv::Matx33d& H, const cv::Point2d& x) {
  const cv::Vec3d y = H * cv::Vec3d(x.x, x.y, 1.0);
  return {y[0] / y[2], y[1] / y[2]};
}

Image toImage(const cv::Mat& gray, Timestamp stamp) {
  Image image;
  image.stamp = stamp;
  image.width = gray.cols;
  image.height = gray.rows;
  image.channels = 1;
  image.step = gray.cols;
  image.data.resize(static_cast<std::size_t>(gray.cols) * gray.rows);
  for (int r = 0; r < gray.rows; ++r) {
    std::copy(gray.ptr<std::uint8_t>(r), gray.ptr<std::uint8_t>(r) + gray.cols,
              image.data.begin() + static_cast<std::ptrdiff_t>(r) * gray.cols);
  }
  return image;
}

CameraModel pinholeCamera(int width, int height, double f) {
  PinholeRadtan K;
  K.fx = K.fy = f;
  K.cx = 0.5 * width;
  K.cy = 0.5 * height;
  K.width = width;
  K.height = height;
  return radtanCamera(K);
}

}  // namespace vilog::camera::testing
