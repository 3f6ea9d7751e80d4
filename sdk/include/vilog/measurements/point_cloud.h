#pragma once
#include <cstdint>
#include <vector>

#include "vilog/time.h"

namespace vilog {

/// One LiDAR return in the sensor frame l.
///   x, y, z        position in l at the time the point was measured, m.
///   intensity      as the sensor reports it.
///   time_offset_s  time of the point relative to the cloud's stamp, s (so motion can be undone).
///   ring           beam (laser) index, 0 = lowest.
struct LidarPoint {
  float x = 0.f;
  float y = 0.f;
  float z = 0.f;
  float intensity = 0.f;
  float time_offset_s = 0.f;
  std::uint16_t ring = 0;
};

/// One LiDAR sweep at the LiDAR clock: `stamp` is the start of the sweep, each point's time is
/// stamp + time_offset_s.
struct PointCloud {
  Timestamp stamp = 0;
  std::vector<LidarPoint> points;
};

}  // namespace vilog
