#include "trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vilog::sim {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

Eigen::Matrix3d rotationFromYpr(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

Trajectory::Trajectory(const std::vector<TrajectorySample>& samples, const Eigen::Matrix3d& R_v_b)
    : R_v_b_(R_v_b) {
  if (samples.size() < 2) throw std::invalid_argument("a trajectory needs two samples");
  t0_ = samples.front().t;
  dt_ = samples[1].t - samples[0].t;
  if (!(dt_ > 0.0)) throw std::invalid_argument("trajectory samples must increase in time");
  ctrl_.reserve(samples.size() + 2);
  auto pack = [](const TrajectorySample& s) {
    Vector6d c;
    c << s.p, s.ypr;
    return c;
  };
  ctrl_.push_back(pack(samples.front()));
  for (const auto& s : samples) ctrl_.push_back(pack(s));
  ctrl_.push_back(pack(samples.back()));
}

void Trajectory::basis(double t, int& i, double& s) const {
  const double u = std::clamp((t - t0_) / dt_, 0.0, static_cast<double>(ctrl_.size() - 3));
  i = std::min(static_cast<int>(std::floor(u)), static_cast<int>(ctrl_.size()) - 4);
  s = u - static_cast<double>(i);
}

KinematicState Trajectory::at(double t) const {
  int i = 0;
  double s = 0.0;
  basis(t, i, s);
  const double s2 = s * s, s3 = s2 * s, m = 1.0 - s;
  const double b[4] = {m * m * m / 6.0, (3 * s3 - 6 * s2 + 4) / 6.0, (-3 * s3 + 3 * s2 + 3 * s + 1) / 6.0,
                       s3 / 6.0};
  const double db[4] = {-0.5 * m * m, 1.5 * s2 - 2 * s, -1.5 * s2 + s + 0.5, 0.5 * s2};
  const double ddb[4] = {m, 3 * s - 2, -3 * s + 1, s};
  Vector6d x = Vector6d::Zero(), dx = Vector6d::Zero(), ddx = Vector6d::Zero();
  for (int j = 0; j < 4; ++j) {
    x += b[j] * ctrl_[i + j];
    dx += db[j] * ctrl_[i + j];
    ddx += ddb[j] * ctrl_[i + j];
  }
  dx /= dt_;
  ddx /= dt_ * dt_;
  KinematicState out;
  out.p_w_b = x.head<3>();
  out.v_w_b = dx.head<3>();
  out.a_w_b = ddx.head<3>();
  const double yaw = x[3], pitch = x[4], roll = x[5];
  const double dyaw = dx[3], dpitch = dx[4], droll = dx[5];
  const Eigen::Matrix3d R_w_v = rotationFromYpr(yaw, pitch, roll);
  // ZYX Euler rates to the angular rate in the rotated (vehicle) frame.
  const double sr = std::sin(roll), cr = std::cos(roll), sp = std::sin(pitch), cp = std::cos(pitch);
  const Eigen::Vector3d omega_v(droll - dyaw * sp, dpitch * cr + dyaw * sr * cp,
                                -dpitch * sr + dyaw * cr * cp);
  out.R_w_b = R_w_v * R_v_b_;
  out.omega_b = R_v_b_.transpose() * omega_v;
  return out;
}

Pose Trajectory::poseAt(double t) const {
  int i = 0;
  double s = 0.0;
  basis(t, i, s);
  const double s2 = s * s, s3 = s2 * s, m = 1.0 - s;
  const double b[4] = {m * m * m / 6.0, (3 * s3 - 6 * s2 + 4) / 6.0, (-3 * s3 + 3 * s2 + 3 * s + 1) / 6.0,
                       s3 / 6.0};
  Vector6d x = Vector6d::Zero();
  for (int j = 0; j < 4; ++j) x += b[j] * ctrl_[i + j];
  const Eigen::Matrix3d R = rotationFromYpr(x[3], x[4], x[5]) * R_v_b_;
  return Pose(x.head<3>(), Eigen::Quaterniond(R).normalized());
}

Trajectory Trajectory::rotatedAbout(const Eigen::Vector2d& pivot, double angle) const {
  Trajectory out = *this;
  const Eigen::Rotation2Dd R(angle);
  for (Vector6d& c : out.ctrl_) {
    const Eigen::Vector2d xy = pivot + R * (c.head<2>() - pivot);
    c[0] = xy.x();
    c[1] = xy.y();
    c[3] += angle;
  }
  return out;
}

}  // namespace vilog::sim
