#include "vilog/pose.h"

namespace vilog {

Pose Pose::operator*(const Pose& other) const {
  return Pose(p + q * other.p, (q * other.q).normalized());
}

Eigen::Vector3d Pose::operator*(const Eigen::Vector3d& x) const { return q * x + p; }

Pose Pose::inverse() const {
  const Eigen::Quaterniond q_inv = q.conjugate();
  return Pose(-(q_inv * p), q_inv);
}

Eigen::Matrix4d Pose::matrix() const {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = q.toRotationMatrix();
  T.topRightCorner<3, 1>() = p;
  return T;
}

Pose Pose::fromMatrix(const Eigen::Matrix4d& T) {
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  return Pose(T.topRightCorner<3, 1>(), Eigen::Quaterniond(R).normalized());
}

void Pose::toArray(double* x) const {
  x[0] = p.x();
  x[1] = p.y();
  x[2] = p.z();
  x[3] = q.x();
  x[4] = q.y();
  x[5] = q.z();
  x[6] = q.w();
}

Pose Pose::fromArray(const double* x) {
  return Pose(Eigen::Vector3d(x[0], x[1], x[2]), Eigen::Quaterniond(x[6], x[3], x[4], x[5]));
}

}  // namespace vilog
