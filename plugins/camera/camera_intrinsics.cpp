#include "camera_intrinsics.h"

#include <Eigen/LU>
#include <cmath>

namespace vilog::camera {

Eigen::Vector2d PinholeRadtan::distort(const Eigen::Vector2d& xy, Eigen::Matrix2d* J) const {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  if (J != nullptr) {
    // ∂radial/∂r² = k1 + 2 k2 r² + 3 k3 r⁴; ∂r²/∂x = 2x, ∂r²/∂y = 2y.
    const double dradial = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2);
    const double dxd_dx = radial + x * dradial * 2.0 * x + 2.0 * p1 * y + p2 * 6.0 * x;
    const double dxd_dy = x * dradial * 2.0 * y + 2.0 * p1 * x + p2 * 2.0 * y;
    const double dyd_dx = y * dradial * 2.0 * x + p1 * 2.0 * x + 2.0 * p2 * y;
    const double dyd_dy = radial + y * dradial * 2.0 * y + p1 * 6.0 * y + 2.0 * p2 * x;
    *J << fx * dxd_dx, fx * dxd_dy, fy * dyd_dx, fy * dyd_dy;
  }
  return Eigen::Vector2d(fx * xd + cx, fy * yd + cy);
}

std::optional<Eigen::Vector2d> PinholeRadtan::undistort(const Eigen::Vector2d& pixel) const {
  if (!pixel.allFinite()) return std::nullopt;
  Eigen::Vector2d x((pixel.x() - cx) / fx, (pixel.y() - cy) / fy);
  for (int iteration = 0; iteration < 30; ++iteration) {
    Eigen::Matrix2d J;
    const Eigen::Vector2d r = distort(x, &J) - pixel;
    const double det = J.determinant();
    if (!std::isfinite(det) || std::fabs(det) < 1e-12) return std::nullopt;
    const Eigen::Vector2d step = J.inverse() * r;
    x -= step;
    if (!x.allFinite()) return std::nullopt;
    if (step.norm() < 1e-12) break;
  }
  if (x.squaredNorm() > max_r2) return std::nullopt;
  // Converged: the distorted point reproduces the pixel.
  if ((distort(x) - pixel).norm() > 1e-6) return std::nullopt;
  return x;
}

}  // namespace vilog::camera
