#pragma once
#include <optional>

#include <Eigen/Core>

#include "camera_equidistant.h"
#include "camera_intrinsics.h"

namespace vilog::camera {

/// Which lens model a camera's distorted pixels follow (intrinsics.model).
enum class DistortionModel { kRadtan, kEquidistant };

/// A camera's intrinsics: pinhole-radtan (camera_intrinsics.h) or pinhole-equidistant
/// (camera_equidistant.h), the one `model` names; the other member is unused. Both map
/// normalised coordinates (X/Z, Y/Z) to distorted pixels and back; the plugin and the tracker
/// only go through this interface.
struct CameraModel {
  DistortionModel model = DistortionModel::kRadtan;
  PinholeRadtan radtan;
  PinholeEquidistant equidistant;

  /// Distorted pixels of normalised coordinates x, and (when given) ∂pixel/∂x.
  Eigen::Vector2d distort(const Eigen::Vector2d& x, Eigen::Matrix2d* d_pixel_d_x = nullptr) const;
  /// The normalised coordinates of a distorted pixel, or nothing outside the model's domain.
  std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& pixel) const;
  /// Whether a pixel lies inside the image ([0, width) × [0, height)).
  bool inImage(const Eigen::Vector2d& pixel) const;
  int width() const;
  int height() const;
  /// (fx + fy) / 2, px: the focal length of the undistorted pinhole the tracker's RANSAC works in.
  double meanFocal() const;
};

/// A pinhole-radtan CameraModel.
CameraModel radtanCamera(const PinholeRadtan& K);
/// A pinhole-equidistant CameraModel.
CameraModel equidistantCamera(const PinholeEquidistant& K);

}  // namespace vilog::camera
