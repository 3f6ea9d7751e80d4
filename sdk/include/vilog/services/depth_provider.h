#pragma once
#include <optional>

#include <Eigen/Core>

#include "vilog/ids.h"
#include "vilog/service.h"

namespace vilog {

/// What the depth provider found along a ray: all in the keyframe's body frame b_k.
///   depth_m    distance from the ray's origin along its unit direction to the fitted plane.
///   sigma_m    its standard deviation (the plane fit's residual spread and the ray's incidence).
///   normal_k   the fitted plane's unit normal, pointing towards the ray's origin.
///   support    the number of map points the plane was fitted to.
struct DepthEstimate {
  double depth_m = 0.0;
  double sigma_m = 0.0;
  Eigen::Vector3d normal_k = Eigen::Vector3d::UnitZ();
  int support = 0;
};

/// Offered by the LiDAR plugin: depth from its local de-skewed map near a ray, for visual feature
/// depth (DESIGN.md, services). The camera falls back to triangulation when no one offers it, or
/// when the answer is nothing. Looked up when first needed, not at initialisation (sensors
/// initialise in config order: a camera listed before the LiDAR still finds it later).
/// Thread safety: none (called from the run loop's thread).
class VILOG_API DepthProvider : public Service {
 public:
  ~DepthProvider() override;
  static constexpr const char* kName = "depth_provider";

  /// The local map near the ray (origin_k, unit direction_k), given in keyframe `keyframe`'s body
  /// frame, a plane fitted there and the ray-plane intersection within max_range_m. Nothing when
  /// the keyframe is unknown to the provider, the map has too few points near the ray, no plane
  /// fits them, or the intersection is behind the origin or beyond the range.
  virtual std::optional<DepthEstimate> depthAlongRay(KeyframeId keyframe,
                                                     const Eigen::Vector3d& origin_k,
                                                     const Eigen::Vector3d& direction_k,
                                                     double max_range_m) const = 0;
};

}  // namespace vilog
