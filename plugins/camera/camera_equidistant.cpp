#include "camera_equidistant.h"

#include <cmath>

namespace vilog::camera {
namespace {

// θ_d(θ) and its derivative.
double thetaD(const PinholeEquidistant& K, double theta, double* d_theta_d = nullptr) {
  const double t2 = theta * theta;
  const double poly = 1.0 + t2 * (K.k1 + t2 * (K.k2 + t2 * (K.k3 + t2 * K.k4)));
  if (d_theta_d != nullptr) {
    // d/dθ [θ + k1 θ³ + k2 θ⁵ + k3 θ⁷ + k4 θ⁹]
    *d_theta_d = 1.0 + t2 * (3.0 * K.k1 + t2 * (5.0 * K.k2 + t2 * (7.0 * K.k3 + t2 * 9.0 * K.k4)));
  }
  return theta * poly;
}

}  // namespace

Eigen::Vector2d PinholeEquidistant::distort(const Eigen::Vector2d& x, Eigen::Matrix2d* J) const {
  const double r = x.norm();
  Eigen::Vector2d xd;
  Eigen::Matrix2d d_xd_d_x;
  if (r < 1e-9) {
    // θ_d / r → 1 (θ ≈ r, θ_d ≈ θ): the map is the identity to first order.
    xd = x;
    d_xd_d_x.setIdentity();
  } else {
    const double theta = std::atan(r);
    double d_theta_d = 0.0;
    const double theta_d = thetaD(*this, theta, &d_theta_d);
    const double s = theta_d / r;  // x_d = s(r) x
    xd = s * x;
    // ds/dr = (θ_d'(θ) dθ/dr · r − θ_d) / r², dθ/dr = 1 / (1 + r²).
    const double ds_dr = (d_theta_d / (1.0 + r * r) * r - theta_d) / (r * r);
    d_xd_d_x = s * Eigen::Matrix2d::Identity() + ds_dr * x * x.transpose() / r;
  }
  if (J != nullptr) {
    *J = Eigen::Vector2d(fx, fy).asDiagonal() * d_xd_d_x;
  }
  return Eigen::Vector2d(fx * xd.x() + cx, fy * xd.y() + cy);
}

std::optional<Eigen::Vector2d> PinholeEquidistant::undistort(const Eigen::Vector2d& pixel) const {
  if (!pixel.allFinite()) return std::nullopt;
  const Eigen::Vector2d xd((pixel.x() - cx) / fx, (pixel.y() - cy) / fy);
  const double theta_d = xd.norm();
  if (theta_d < 1e-12) return Eigen::Vector2d(xd);
  double theta = theta_d;
  bool converged = false;
  for (int iteration = 0; iteration < 30; ++iteration) {
    double derivative = 0.0;
    const double f = thetaD(*this, theta, &derivative) - theta_d;
    if (!(derivative > 1e-9)) return std::nullopt;  // not monotonic here
    const double step = f / derivative;
    theta -= step;
    if (!std::isfinite(theta)) return std::nullopt;
    if (std::fabs(step) < 1e-14) {
      converged = true;
      break;
    }
  }
  if (!converged || !(theta >= 0.0) || theta > max_theta_rad) return std::nullopt;
  // Monotonic on [0, θ]: the root is the unique one (the derivative is checked at the root; the
  // range limit keeps θ where the datasets' polynomials increase).
  double derivative = 0.0;
  thetaD(*this, theta, &derivative);
  if (!(derivative > 0.0)) return std::nullopt;
  const Eigen::Vector2d x = (std::tan(theta) / theta_d) * xd;
  if ((distort(x) - pixel).norm() > 1e-6) return std::nullopt;
  return x;
}

}  // namespace vilog::camera
