#include "vilog/so3.h"

#include <algorithm>
#include <cmath>

namespace vilog::so3 {

Eigen::Matrix3d hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Quaterniond exp(const Eigen::Vector3d& theta) {
  const double angle_sq = theta.squaredNorm();
  if (angle_sq < 1e-16) {
    // sin(a/2)/a ≈ 1/2 − a²/48, cos(a/2) ≈ 1 − a²/8: exact to double precision below 1e-8 rad.
    Eigen::Quaterniond q(1.0 - angle_sq / 8.0, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z());
    return q.normalized();
  }
  const double angle = std::sqrt(angle_sq);
  const double s = std::sin(0.5 * angle) / angle;
  return Eigen::Quaterniond(std::cos(0.5 * angle), s * theta.x(), s * theta.y(), s * theta.z());
}

Eigen::Vector3d log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double sin_half = v.norm();
  if (sin_half < 1e-10) {
    // angle ≈ 2 sin(a/2), first order in the vector part; w ≈ 1.
    return 2.0 * v / q.w();
  }
  const double angle = 2.0 * std::atan2(sin_half, q.w());
  return angle * v / sin_half;
}

Eigen::Matrix3d rightJacobian(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  const Eigen::Matrix3d W = hat(theta);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 6.0;
  const double a2 = a * a;
  // (1 − cos a)/a² written as ½ (sin(a/2) / (a/2))²: 1 − cos a loses half the digits near 0.
  const double sinc_half = std::sin(0.5 * a) / (0.5 * a);
  return Eigen::Matrix3d::Identity() - 0.5 * sinc_half * sinc_half * W +
         (a - std::sin(a)) / (a2 * a) * W * W;
}

Eigen::Matrix3d rightJacobianInverse(const Eigen::Vector3d& theta) {
  const double a = theta.norm();
  const Eigen::Matrix3d W = hat(theta);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 12.0;
  const double a2 = a * a;
  // (1 + cos a)/(2a sin a) written as cos(a/2)/(2a sin(a/2)): 1 + cos a loses digits near π.
  const double half = 0.5 * a;
  return Eigen::Matrix3d::Identity() + 0.5 * W +
         (1.0 / a2 - std::cos(half) / (2.0 * a * std::sin(half))) * W * W;
}

Eigen::Matrix3d leftJacobian(const Eigen::Vector3d& theta) { return rightJacobian(-theta); }

Eigen::Matrix3d leftJacobianInverse(const Eigen::Vector3d& theta) {
  return rightJacobianInverse(-theta);
}

Eigen::Matrix3d rotZ(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Vector3d yawPitchRoll(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  return Eigen::Vector3d(yaw, pitch, roll);
}

}  // namespace vilog::so3
