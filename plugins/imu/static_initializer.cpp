#include "static_initializer.h"

#include <cmath>
#include <sstream>

#include "vilog/errors.h"

namespace vilog::imu {

Eigen::Quaterniond StaticInitializer::attitudeFromGravity(const Eigen::Vector3d& mean_accel_b) {
  // R = Ry(pitch) Rx(roll): its third row, Rᵀ e_z, is the up axis in b = f̄/|f̄|.
  const Eigen::Vector3d f = mean_accel_b.normalized();
  const double pitch = std::atan2(-f.x(), std::sqrt(f.y() * f.y() + f.z() * f.z()));
  const double roll = std::atan2(f.y(), f.z());
  const Eigen::Quaterniond q = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return q.normalized();
}

bool StaticInitializer::add(const ImuSample& sample) {
  if (done()) return true;
  if (!first_) first_ = sample.stamp;
  window_.push_back(sample);
  const Timestamp span = fromSeconds(options_.min_duration_s);
  while (window_.size() > 2 && window_.back().stamp - window_[1].stamp >= span) {
    window_.pop_front();
  }
  const Timestamp covered = window_.back().stamp - window_.front().stamp;
  if (covered < span) return false;

  const double n = static_cast<double>(window_.size());
  Eigen::Vector3d mean_g = Eigen::Vector3d::Zero(), mean_a = Eigen::Vector3d::Zero();
  for (const ImuSample& s : window_) {
    mean_g += s.gyro_b;
    mean_a += s.accel_b;
  }
  mean_g /= n;
  mean_a /= n;
  Eigen::Vector3d var_g = Eigen::Vector3d::Zero(), var_a = Eigen::Vector3d::Zero();
  for (const ImuSample& s : window_) {
    var_g += (s.gyro_b - mean_g).cwiseAbs2();
    var_a += (s.accel_b - mean_a).cwiseAbs2();
  }
  const double std_g = std::sqrt((var_g / n).maxCoeff());
  const double std_a = std::sqrt((var_a / n).maxCoeff());
  if (std_g <= options_.max_gyro_std && std_a <= options_.max_accel_std && mean_a.norm() > 1.0) {
    NavState state;
    state.q_w_b = attitudeFromGravity(mean_a);
    state.bias_gyro = mean_g;
    state_ = state;
    stamp_ = window_.back().stamp;
    mean_accel_ = mean_a;
    mean_gyro_ = mean_g;
    window_.clear();
    return true;
  }
  if (window_.back().stamp - *first_ > fromSeconds(options_.max_wait_s)) {
    std::ostringstream msg;
    msg << options_.config_path << ": no static start in the IMU data from t = "
        << formatSeconds(*first_) << " s to t = " << formatSeconds(window_.back().stamp)
        << " s (the last " << options_.min_duration_s << " s window has gyro std " << std_g
        << " rad/s, limit " << options_.max_gyro_std << "; accel std " << std_a
        << " m/s², limit " << options_.max_accel_std
        << "): keep the platform still for static_init.min_duration_s at the start, or give "
        << options_.config_path << ".initial_state";
    throw InputError(msg.str());
  }
  return false;
}

}  // namespace vilog::imu
