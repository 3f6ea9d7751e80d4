#pragma once
#include <Eigen/Core>

#include "vilog/service.h"
#include "vilog/time.h"

namespace vilog {

/// Offered by the LiDAR plugin: depth from its local de-skewed map near a ray, for visual feature
/// depth. The camera falls back to triangulation when no one offers it.
class VILOG_API DepthProvider : public Service {
 public:
  ~DepthProvider() override;
  static constexpr const char* kName = "depth_provider";

  /// Distance along the unit ray (origin_w, direction_w) to the local map surface it meets, at
  /// time t, within max_range_m. False when the map has no support near the ray.
  virtual bool depthAlongRay(Timestamp t, const Eigen::Vector3d& origin_w,
                             const Eigen::Vector3d& direction_w, double max_range_m,
                             double& depth_m) const = 0;
};

}  // namespace vilog
