#pragma once
#include <Eigen/Core>

#include "vilog/time.h"

namespace vilog {

/// A GNSS position fix of the antenna phase centre, at the receiver clock.
///   lat_deg, lon_deg  WGS-84 geodetic latitude and longitude, degrees.
///   h_m               ellipsoidal height, m.
///   cov_enu           3×3 position covariance in local east-north-up, m².
///   status            receiver solution type as reported (e.g. 0 none, 1 single, 4 RTK fixed); a
///                     fix with status 0 carries no position.
struct GnssFix {
  Timestamp stamp = 0;
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double h_m = 0.0;
  Eigen::Matrix3d cov_enu = Eigen::Matrix3d::Identity();
  int status = 1;
};

}  // namespace vilog
