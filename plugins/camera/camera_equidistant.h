#pragma once
#include <optional>

#include <Eigen/Core>

namespace vilog::camera {

/// The pinhole + equidistant (Kannala–Brandt) fisheye model, OpenCV's cv::fisheye without skew
/// (k1 k2 k3 k4). Normalised coordinates x = (X/Z, Y/Z) of a point in the camera frame (z
/// forward) go to distorted pixels
///   r = |x|,  θ = atan(r),  θ_d = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸)
///   x_d = (θ_d / r) x   (x_d = x at r = 0),   u = fx x_d,u + cx,   v = fy x_d,v + cy.
/// The model is used where θ_d(θ) is monotonic: θ ≤ max_theta_rad (default 1.4 rad, 80°: Z > 0
/// in front of the camera, and the wide lenses of the datasets stay below it). There the
/// undistortion (Newton on θ_d(θ), then the direction) is unique.
struct PinholeEquidistant {
  double fx = 1.0, fy = 1.0, cx = 0.0, cy = 0.0;
  double k1 = 0.0, k2 = 0.0, k3 = 0.0, k4 = 0.0;
  int width = 0, height = 0;
  double max_theta_rad = 1.4;

  /// Distorted pixels of normalised coordinates x, and (when given) the 2 × 2 Jacobian
  /// ∂pixel/∂x there.
  Eigen::Vector2d distort(const Eigen::Vector2d& x, Eigen::Matrix2d* d_pixel_d_x = nullptr) const;

  /// The normalised coordinates whose distorted pixels are `pixel` (Newton on θ to 1e-14 rad),
  /// or nothing when it does not converge, θ_d is not monotonic there, or θ > max_theta_rad.
  std::optional<Eigen::Vector2d> undistort(const Eigen::Vector2d& pixel) const;

  /// Whether a pixel lies inside the image ([0, width) × [0, height)).
  bool inImage(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= 0.0 && pixel.y() >= 0.0 && pixel.x() < width && pixel.y() < height;
  }
};

}  // namespace vilog::camera
