#include "camera_model.h"

#include <Eigen/LU>

namespace vilog::sim {

bool projectRadtan(const CameraSetup& c, const Eigen::Vector3d& p_c, Eigen::Vector2d& uv) {
  if (p_c.z() <= 1e-6) return false;
  const double x = p_c.x() / p_c.z(), y = p_c.y() / p_c.z();
  const double r2 = x * x + y * y;
  if (r2 > 1.3) return false;
  const double radial = 1.0 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
  const double xd = x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y;
  uv = Eigen::Vector2d(c.fx * xd + c.cx, c.fy * yd + c.cy);
  return true;
}

bool unprojectRadtan(const CameraSetup& c, const Eigen::Vector2d& uv, Eigen::Vector2d& xy) {
  const Eigen::Vector2d target((uv.x() - c.cx) / c.fx, (uv.y() - c.cy) / c.fy);
  Eigen::Vector2d p = target;
  for (int it = 0; it < 50; ++it) {
    const double x = p.x(), y = p.y();
    const double r2 = x * x + y * y;
    if (r2 > 10.0) return false;
    const double radial = 1.0 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
    const double dradial = c.k1 + r2 * (2.0 * c.k2 + 3.0 * r2 * c.k3);  // d radial / d r²
    const Eigen::Vector2d f(x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x) - target.x(),
                            y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y - target.y());
    Eigen::Matrix2d J;
    J(0, 0) = radial + 2.0 * x * x * dradial + 2.0 * c.p1 * y + 6.0 * c.p2 * x;
    J(0, 1) = 2.0 * x * y * dradial + 2.0 * c.p1 * x + 2.0 * c.p2 * y;
    J(1, 0) = 2.0 * x * y * dradial + 2.0 * c.p1 * x + 2.0 * c.p2 * y;
    J(1, 1) = radial + 2.0 * y * y * dradial + 6.0 * c.p1 * y + 2.0 * c.p2 * x;
    if (f.squaredNorm() < 1e-24) {
      // Past the fold (or mirrored through the centre): not the ray the model means.
      if (radial <= 0.0 || J.determinant() <= 0.0 || J.trace() <= 0.0) return false;
      xy = p;
      return true;
    }
    p -= J.partialPivLu().solve(f);
  }
  return false;
}

}  // namespace vilog::sim
