#include "moving_object.h"

#include <cmath>
#include <limits>

namespace vilog::sim {

MovingBox::MovingBox(const MovingObject& o, const Trajectory& trajectory, double ground_z)
    : t_s_(o.t_s), speed_(o.speed_mps), half_time_(0.5 * o.crossing_m / o.speed_mps) {
  const KinematicState x = trajectory.at(o.t_s);
  Eigen::Vector3d forward = x.R_w_b * Eigen::Vector3d::UnitX();  // the body's front axis
  forward.z() = 0.0;
  f_ = forward.norm() > 1e-9 ? forward.normalized() : Eigen::Vector3d::UnitX();
  u_ = Eigen::Vector3d(-f_.y(), f_.x(), 0.0);
  half_ = 0.5 * o.size_m;
  centre0_ = Eigen::Vector3d(x.p_w_b.x(), x.p_w_b.y(), ground_z + half_.z()) + o.ahead_m * f_;
  reach_ = half_.norm();
}

bool MovingBox::present(double t) const { return std::fabs(t - t_s_) <= half_time_; }

bool MovingBox::cast(double t, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double s_max, double& s,
                     Eigen::Vector3d& normal) const {
  if (!present(t)) return false;
  const Eigen::Vector3d c = centre0_ + (t - t_s_) * speed_ * u_;
  const Eigen::Vector3d r = o - c;
  if (r.norm() > s_max + reach_) return false;
  // The ray in the box frame (u, f, z).
  const Eigen::Vector3d ob(r.dot(u_), r.dot(f_), r.z());
  const Eigen::Vector3d db(d.dot(u_), d.dot(f_), d.z());
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(db[k]) < 1e-12) {
      if (std::fabs(ob[k]) > half_[k]) return false;
      continue;
    }
    double a = (-half_[k] - ob[k]) / db[k], b = (half_[k] - ob[k]) / db[k];
    if (a > b) std::swap(a, b);
    if (a > t0) {
      t0 = a;
      axis = k;
    }
    t1 = std::min(t1, b);
  }
  if (axis < 0 || t0 > t1 || t0 <= 1e-9 || t0 > s_max) return false;
  s = t0;
  const double sign = db[axis] > 0 ? -1.0 : 1.0;
  normal = sign * (axis == 0 ? u_ : axis == 1 ? f_ : Eigen::Vector3d::UnitZ());
  return true;
}

}  // namespace vilog::sim
