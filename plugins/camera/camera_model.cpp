#include "camera_model.h"

namespace vilog::camera {

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& x, Eigen::Matrix2d* J) const {
  return model == DistortionModel::kRadtan ? radtan.distort(x, J) : equidistant.distort(x, J);
}

std::optional<Eigen::Vector2d> CameraModel::undistort(const Eigen::Vector2d& pixel) const {
  return model == DistortionModel::kRadtan ? radtan.undistort(pixel) : equidistant.undistort(pixel);
}

bool CameraModel::inImage(const Eigen::Vector2d& pixel) const {
  return model == DistortionModel::kRadtan ? radtan.inImage(pixel) : equidistant.inImage(pixel);
}

int CameraModel::width() const {
  return model == DistortionModel::kRadtan ? radtan.width : equidistant.width;
}

int CameraModel::height() const {
  return model == DistortionModel::kRadtan ? radtan.height : equidistant.height;
}

double CameraModel::meanFocal() const {
  return model == DistortionModel::kRadtan ? 0.5 * (radtan.fx + radtan.fy)
                                           : 0.5 * (equidistant.fx + equidistant.fy);
}

CameraModel radtanCamera(const PinholeRadtan& K) {
  CameraModel m;
  m.model = DistortionModel::kRadtan;
  m.radtan = K;
  return m;
}

CameraModel equidistantCamera(const PinholeEquidistant& K) {
  CameraModel m;
  m.model = DistortionModel::kEquidistant;
  m.equidistant = K;
  return m;
}

}  // namespace vilog::camera
