#include "lidar_depth_provider.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace vilog::lidar {

LidarDepthProvider::LidarDepthProvider(const RayDepthOptions& options, Lookup lookup)
    : options_(options), lookup_(std::move(lookup)) {}

LidarDepthProvider::~LidarDepthProvider() = default;

RayDepthResult LidarDepthProvider::query(KeyframeId keyframe, const Eigen::Vector3d& origin_k,
                                         const Eigen::Vector3d& direction_k, double max_range_m) const {
  RayDepthResult nothing;  // kBadInput
  if (!origin_k.allFinite() || !direction_k.allFinite() || !std::isfinite(max_range_m) || !(max_range_m > 0.0)) {
    return nothing;
  }
  const double norm = direction_k.norm();
  if (std::abs(norm - 1.0) > 1e-6) {
    std::ostringstream message;
    message.precision(9);
    message << "depth_provider (lidar): keyframe " << keyframe << ": direction_k must be a unit vector, its norm is "
            << norm;
    throw std::invalid_argument(message.str());
  }
  nothing.outcome = RayDepthOutcome::kUnknownKeyframe;
  if (!lookup_) return nothing;
  const KeyframeMap map = lookup_(keyframe);
  if (map.map_l == nullptr) return nothing;
  return lidar::depthAlongRay(*map.map_l, map.T_b_l, origin_k, direction_k, max_range_m, options_);
}

std::optional<DepthEstimate> LidarDepthProvider::depthAlongRay(KeyframeId keyframe, const Eigen::Vector3d& origin_k,
                                                               const Eigen::Vector3d& direction_k,
                                                               double max_range_m) const {
  const RayDepthResult r = query(keyframe, origin_k, direction_k, max_range_m);
  if (r.outcome != RayDepthOutcome::kAnswered) return std::nullopt;
  DepthEstimate e;
  e.depth_m = r.depth_m;
  e.sigma_m = r.sigma_m;
  e.normal_k = r.normal;
  e.support = r.support;
  return e;
}

}  // namespace vilog::lidar
