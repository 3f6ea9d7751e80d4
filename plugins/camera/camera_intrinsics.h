#pragma once
#include <optional>

#include <Eigen/Core>

namespace vilog::camera {

/// The pinhole + radial-tangential camera model (OpenCV's k1 k2 p1 p2 k3 order), the model the
/// simulator's feature frames are made with. Normalised coordinates x = (X/Z, Y/Z) of a point
/// in the camera frame (z forward) go to distorted pixels
///   r² = x² + y²,  radial = 1 + k1 r² + k2 r⁴ + k3 r⁶
///   x_d = x·radial + 2 p1 x y + p2 (r² + 2x²),   y_d = y·radial + p1 (r² + 2y²) + 2 p2 x y
///   u = fx x_d + cx,   v = fy y_d + cy.
/// The model is used where the distortion polynomial is monotonic: r² ≤ max_r2 (1.3, the
/// simulator's limit), and there the undistortion (Newton on the map above) is unique.
struct PinholeRadtan {
  double fx = 1.0, fy = 1.0, cx = 0.0, cy = 0.0;
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  int width = 0, height = 0;
  double max_r2 = 1.3;

  /// Distorted pixels of normalised coordinates x, and (when given) the 2 × 2 Jacobian
  /// ∂pixel/∂x there.
  Eigen::Vector2d distort(const Eigen::Vector2d& x, Eigen::Matrix2d* d_pixel_d_x = nullptr) const;

  /// The normalised coordinates whose distorted pixels are `pixel` (Newton iterations to 1e-12
  /// in normalised units), or nothing when they do not converge or fall outside r² ≤ max_r2.
  std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& pixel) const;

  /// Whether a pixel lies inside the image ([0, width) × [0, height)).
  bool inImage(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= 0.0 && pixel.y() >= 0.0 && pixel.x() < width && pixel.y() < height;
  }
};

}  // namespace vilog::camera
