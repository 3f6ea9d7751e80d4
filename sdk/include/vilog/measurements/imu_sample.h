#pragma once
#include <Eigen/Core>

#include "vilog/time.h"

namespace vilog {

/// One IMU reading in the body (IMU) frame b, at the IMU clock.
///   gyro_b  angular rate ω_w_b expressed in b, rad/s.
///   accel_b specific force f_b = R_w_bᵀ (a_w + g^w), m/s² (gravity included).
struct ImuSample {
  Timestamp stamp = 0;
  Eigen::Vector3d gyro_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_b = Eigen::Vector3d::Zero();
};

}  // namespace vilog
