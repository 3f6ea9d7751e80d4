#include "ring_from_scan_order.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "ring_from_elevation.h"

namespace vilog::lidar {

int assignRingsFromScanOrder(PointCloud& cloud, double start_azimuth_deg, double max_step_deg) {
  if (cloud.points.empty()) return 0;
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  // Azimuth relative to the start, in (−180°, 180°].
  auto relative = [&](const LidarPoint& p) {
    double a = std::atan2(static_cast<double>(p.y), static_cast<double>(p.x)) / kDeg - start_azimuth_deg;
    while (a <= -180) a += 360;
    while (a > 180) a -= 360;
    return a;
  };
  std::vector<int> turn(cloud.points.size(), 0);
  int current = 0;
  double previous = relative(cloud.points[0]);
  for (std::size_t i = 1; i < cloud.points.size(); ++i) {
    const double a = relative(cloud.points[i]);
    if (previous < 0 && a >= 0 && previous > -max_step_deg && a < max_step_deg) ++current;
    turn[i] = current;
    previous = a;
  }
  const int turns = current + 1;
  // Number the turns from the lowest median elevation up.
  std::vector<std::vector<double>> elevations(static_cast<std::size_t>(turns));
  for (std::size_t i = 0; i < cloud.points.size(); ++i) elevations[static_cast<std::size_t>(turn[i])].push_back(elevationDeg(cloud.points[i]));
  std::vector<double> median(static_cast<std::size_t>(turns));
  for (std::size_t t = 0; t < elevations.size(); ++t) {
    auto& v = elevations[t];
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    median[t] = v[v.size() / 2];
  }
  std::vector<int> order(static_cast<std::size_t>(turns));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return median[static_cast<std::size_t>(a)] < median[static_cast<std::size_t>(b)]; });
  std::vector<std::uint16_t> rank(static_cast<std::size_t>(turns));
  for (int r = 0; r < turns; ++r) rank[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])] = static_cast<std::uint16_t>(r);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) cloud.points[i].ring = rank[static_cast<std::size_t>(turn[i])];
  return turns;
}

}  // namespace vilog::lidar
