#include "ring_from_elevation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vilog::lidar {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

}  // namespace

double elevationDeg(const LidarPoint& p, double origin_height_m) {
  const double horizontal = std::hypot(static_cast<double>(p.x), static_cast<double>(p.y));
  return std::atan2(static_cast<double>(p.z) - origin_height_m, horizontal) * kRadToDeg;
}

std::uint16_t BeamModel::ringOf(double elevation_deg) const {
  const auto it = std::upper_bound(upper_bound_deg.begin(), upper_bound_deg.end(), elevation_deg);
  return static_cast<std::uint16_t>(it - upper_bound_deg.begin());
}

BeamModel findBeams(const PointCloud& cloud, const RingFromElevationOptions& options) {
  if (!(options.bin_deg > 0) || !(options.smoothing_deg >= 0) || !(options.max_valley_ratio > 0) ||
      !(options.min_beam_share >= 0))
    throw std::invalid_argument("findBeams: bin_deg, max_valley_ratio must be > 0 and smoothing_deg, min_beam_share >= 0");
  std::vector<double> elevations;
  elevations.reserve(cloud.points.size());
  const double min_range_sq = options.min_range_m * options.min_range_m;
  for (const LidarPoint& p : cloud.points) {
    const double range_sq = static_cast<double>(p.x) * p.x + static_cast<double>(p.y) * p.y +
                            static_cast<double>(p.z) * p.z;
    if (range_sq > min_range_sq && range_sq > 0) elevations.push_back(elevationDeg(p, options.origin_height_m));
  }
  if (elevations.empty())
    throw std::invalid_argument("findBeams: no point of the cloud (" + std::to_string(cloud.points.size()) +
                                " points) is farther than min_range_m = " + std::to_string(options.min_range_m));
  const auto [lo_it, hi_it] = std::minmax_element(elevations.begin(), elevations.end());
  const double pad = 4 * options.smoothing_deg + options.bin_deg;
  const double lo = *lo_it - pad;
  const int bins = static_cast<int>(std::ceil((*hi_it + pad - lo) / options.bin_deg)) + 1;
  std::vector<double> histogram(static_cast<std::size_t>(bins), 0.0);
  for (double e : elevations) histogram[static_cast<std::size_t>((e - lo) / options.bin_deg)] += 1.0;

  // Gaussian smoothing (σ in bins), truncated at 4σ.
  std::vector<double> smooth = histogram;
  const double sigma_bins = options.smoothing_deg / options.bin_deg;
  if (sigma_bins > 0.1) {
    const int half = static_cast<int>(std::ceil(4 * sigma_bins));
    std::vector<double> kernel(static_cast<std::size_t>(2 * half + 1));
    double sum = 0;
    for (int k = -half; k <= half; ++k) sum += kernel[static_cast<std::size_t>(k + half)] = std::exp(-0.5 * k * k / (sigma_bins * sigma_bins));
    for (double& w : kernel) w /= sum;
    for (int i = 0; i < bins; ++i) {
      double s = 0;
      for (int k = -half; k <= half; ++k) {
        const int j = i + k;
        if (j >= 0 && j < bins) s += kernel[static_cast<std::size_t>(k + half)] * histogram[static_cast<std::size_t>(j)];
      }
      smooth[static_cast<std::size_t>(i)] = s;
    }
  }
  auto at = [&](int i) { return smooth[static_cast<std::size_t>(i)]; };

  // Local maxima (a plateau counts once, at its first bin).
  std::vector<int> peaks;
  for (int i = 1; i + 1 < bins; ++i)
    if (at(i) > at(i - 1) && at(i) >= at(i + 1) && at(i) > 0) peaks.push_back(i);
  auto valley = [&](int a, int b) {  // the lowest bin strictly between two peaks
    int v = a + 1;
    for (int i = a + 1; i < b; ++i)
      if (at(i) < at(v)) v = i;
    return v;
  };
  // Merge the least separated neighbours first until every pair is separated by a deep enough
  // valley: the lower peak of such a pair is a shoulder of the higher one, not a beam.
  for (;;) {
    double worst = -1;
    std::size_t worst_index = 0;
    for (std::size_t k = 0; k + 1 < peaks.size(); ++k) {
      const double ratio = at(valley(peaks[k], peaks[k + 1])) / std::min(at(peaks[k]), at(peaks[k + 1]));
      if (ratio > worst) {
        worst = ratio;
        worst_index = k;
      }
    }
    if (peaks.size() < 2 || worst < options.max_valley_ratio) break;
    const std::size_t drop = at(peaks[worst_index]) < at(peaks[worst_index + 1]) ? worst_index : worst_index + 1;
    peaks.erase(peaks.begin() + static_cast<std::ptrdiff_t>(drop));
  }
  // Beams with too few points merge into their less separated neighbour.
  const double min_mass = options.min_beam_share * static_cast<double>(elevations.size());
  for (bool changed = true; changed && peaks.size() > 1;) {
    changed = false;
    for (std::size_t k = 0; k < peaks.size(); ++k) {
      const int from = k == 0 ? 0 : valley(peaks[k - 1], peaks[k]);
      const int to = k + 1 == peaks.size() ? bins : valley(peaks[k], peaks[k + 1]);
      double mass = 0;
      for (int i = from; i < to; ++i) mass += histogram[static_cast<std::size_t>(i)];
      if (mass < min_mass) {
        peaks.erase(peaks.begin() + static_cast<std::ptrdiff_t>(k));
        changed = true;
        break;
      }
    }
  }
  BeamModel model;
  model.origin_height_m = options.origin_height_m;
  for (std::size_t k = 0; k < peaks.size(); ++k) {
    model.elevation_deg.push_back(lo + (peaks[k] + 0.5) * options.bin_deg);
    if (k + 1 < peaks.size()) model.upper_bound_deg.push_back(lo + (valley(peaks[k], peaks[k + 1]) + 0.5) * options.bin_deg);
  }
  return model;
}

BeamModel assignRingsFromElevation(PointCloud& cloud, const RingFromElevationOptions& options) {
  BeamModel model = findBeams(cloud, options);
  for (LidarPoint& p : cloud.points) p.ring = model.ringOf(elevationDeg(p, model.origin_height_m));
  return model;
}

}  // namespace vilog::lidar
