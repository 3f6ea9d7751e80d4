#pragma once
// A synthetic multi-beam sweep of a box room, for the LiDAR front-end tests.
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ring_from_elevation.h"
#include "vilog/measurements/point_cloud.h"
#include "vilog/pose.h"

namespace vilog::lidar::test {

/// The inside of an axis-aligned box [lo, hi] (world frame w): floor, ceiling, four walls.
struct BoxRoom {
  Eigen::Vector3d lo{-12.0, -8.0, -2.0};
  Eigen::Vector3d hi{15.0, 9.0, 4.0};

  /// Distance along the unit ray o + t·dir (o inside) to the first wall.
  double hit(const Eigen::Vector3d& o, const Eigen::Vector3d& dir) const {
    double t_best = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (std::abs(dir(a)) < 1e-12) continue;
      const double face = dir(a) > 0 ? hi(a) : lo(a);
      t_best = std::min(t_best, (face - o(a)) / dir(a));
    }
    return t_best;
  }
};

/// Beams at `elevations_deg` (ring r = index, lowest first) × `columns` azimuths, seen from
/// T_w_l, range noise σ (m). Points are in the sensor frame l.
inline PointCloud scanRoom(const BoxRoom& room, const Pose& T_w_l, const std::vector<double>& elevations_deg,
                           int columns, double range_sigma_m = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, range_sigma_m > 0 ? range_sigma_m : 1.0);
  PointCloud cloud;
  const double deg = 3.14159265358979323846 / 180.0;
  for (int c = 0; c < columns; ++c) {
    const double azimuth = 2 * 3.14159265358979323846 * c / columns;
    for (std::size_t r = 0; r < elevations_deg.size(); ++r) {
      const double e = elevations_deg[r] * deg;
      const Eigen::Vector3d dir_l(std::cos(e) * std::cos(azimuth), std::cos(e) * std::sin(azimuth), std::sin(e));
      const Eigen::Vector3d dir_w = T_w_l.q * dir_l;
      double t = room.hit(T_w_l.p, dir_w);
      if (range_sigma_m > 0) t += noise(rng);
      const Eigen::Vector3d p_l = dir_l * t;
      LidarPoint p;
      p.x = static_cast<float>(p_l.x());
      p.y = static_cast<float>(p_l.y());
      p.z = static_cast<float>(p_l.z());
      p.ring = static_cast<std::uint16_t>(r);
      p.time_offset_s = static_cast<float>(0.1 * c / columns);
      cloud.points.push_back(p);
    }
  }
  return cloud;
}

/// Evenly spaced beams from lo to hi degrees.
inline std::vector<double> beams(int count, double lo_deg, double hi_deg) {
  std::vector<double> e;
  for (int i = 0; i < count; ++i) e.push_back(lo_deg + (hi_deg - lo_deg) * i / (count - 1));
  return e;
}

/// Rings from elevation for the KITTI HDL-64E sweeps: elevations seen from the upper block's
/// laser origin 0.21 m above the sensor origin (fitted on 000000.bin's scan-order rings), near
/// points left out of the histogram, finer smoothing than the default (beams 0.33° apart).
inline RingFromElevationOptions kittiRingOptions() {
  RingFromElevationOptions options;
  options.origin_height_m = 0.21;
  options.min_range_m = 5.0;
  options.smoothing_deg = 0.02;
  options.max_valley_ratio = 0.5;
  return options;
}

inline std::string sharedData(const std::string& relative) { return std::string(VILOG_SHARED_DATA_DIR) + "/" + relative; }

}  // namespace vilog::lidar::test
