#include "motion_onset.h"

#include <algorithm>
#include <cmath>

namespace vilog::imu {

MotionOnsetDetector::MotionOnsetDetector(Options options, const Eigen::Vector3d& mean_accel_b,
                                         const Eigen::Vector3d& mean_gyro_b, Timestamp rest_from)
    : options_(options),
      mean_accel_b_(mean_accel_b),
      mean_gyro_b_(mean_gyro_b),
      rest_from_(rest_from),
      quiet_until_(rest_from) {}

void MotionOnsetDetector::add(const ImuSample& sample) {
  if (onset_ || sample.stamp <= rest_from_) return;
  window_.push_back(sample);
  sum_a_ += sample.accel_b;
  sum_g_ += sample.gyro_b;
  sum_a2_ += sample.accel_b.cwiseAbs2();
  sum_g2_ += sample.gyro_b.cwiseAbs2();
  const Timestamp span = fromSeconds(options_.window_s);
  while (window_.size() > 2 && window_.back().stamp - window_[1].stamp >= span) {
    const ImuSample& old = window_.front();
    sum_a_ -= old.accel_b;
    sum_g_ -= old.gyro_b;
    sum_a2_ -= old.accel_b.cwiseAbs2();
    sum_g2_ -= old.gyro_b.cwiseAbs2();
    window_.pop_front();
  }
  if (window_.back().stamp - window_.front().stamp < span) return;  // not a full window yet

  const double n = static_cast<double>(window_.size());
  const Eigen::Vector3d mean_a = sum_a_ / n;
  const Eigen::Vector3d mean_g = sum_g_ / n;
  // Running sums lose a few digits of the variance: clamp at zero.
  const double std_a = std::sqrt(std::max(0.0, (sum_a2_ / n - mean_a.cwiseAbs2()).maxCoeff()));
  const double std_g = std::sqrt(std::max(0.0, (sum_g2_ / n - mean_g.cwiseAbs2()).maxCoeff()));
  const bool still = (mean_a - mean_accel_b_).norm() <= options_.max_accel_change &&
                     (mean_g - mean_gyro_b_).norm() <= options_.max_gyro_change &&
                     std_a <= options_.max_accel_std && std_g <= options_.max_gyro_std;
  if (still) {
    // Conservative: motion that began inside this window may show only in a later one, so
    // rest is certain up to the window's start.
    quiet_until_ = std::max(quiet_until_, window_.front().stamp);
    return;
  }
  onset_ = window_.front().stamp;
  window_.clear();
}

}  // namespace vilog::imu
