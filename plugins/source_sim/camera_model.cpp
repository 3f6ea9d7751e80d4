#include "camera_model.h"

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

}  // namespace vilog::sim
