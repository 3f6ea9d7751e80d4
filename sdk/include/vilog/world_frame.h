#pragma once

namespace vilog {

/// A point on the WGS-84 ellipsoid: latitude and longitude in degrees, ellipsoidal height in m.
struct GeodeticPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double h_m = 0.0;
};

/// What the estimator's world frame w is. It starts gravity-aligned with an arbitrary yaw and
/// origin (the IMU's static start: `enu == false`). Once a GNSS receiver has aligned it (or
/// declared it aligned) it is local ENU at `origin` for the rest of the run: the world is
/// aligned once, and every later receiver joins that frame (converts its fixes to ENU at that
/// origin) instead of aligning it again.
struct WorldFrame {
  bool enu = false;
  GeodeticPoint origin;
};

}  // namespace vilog
