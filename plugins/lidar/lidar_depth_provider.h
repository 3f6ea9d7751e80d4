#pragma once
#include <functional>
#include <optional>

#include <Eigen/Core>

#include "ray_depth.h"
#include "vilog/measurements/point_cloud.h"
#include "vilog/pose.h"
#include "vilog/services/depth_provider.h"

namespace vilog::lidar {

/// The LiDAR plugin's depth service (DepthProvider, DESIGN.md services): depthAlongRay() of a
/// keyframe's de-skewed map, put into its body frame b_k with the current T_b_l (ray_depth.h:
/// the points near the ray, the nearest surface, a PCA plane, the ray-plane intersection, σ).
///
/// Which keyframes: those the plugin holds a map of (`lookup` says), i.e. LiDAR keyframes of the
/// window whose sweep is de-skewed; nothing for any other (unknown, not yet de-skewed, or
/// marginalised), and nothing at all once detach()ed (the plugin going away while a consumer
/// still holds the service).
///
/// Bad input: a non-finite origin or direction, or max_range_m not finite and > 0, gives
/// nothing (such data can arise upstream, e.g. from an undistortion that did not converge). A
/// finite direction whose norm is not 1 (within 1e-6) throws std::invalid_argument naming the
/// keyframe and the norm: depth is measured along a unit direction, and a normalised bearing
/// (x/z, y/z, 1) passed by mistake would otherwise be answered in the wrong unit silently.
///
/// Not thread-safe: it reads the plugin's maps, which the run loop's consume(), emit() and
/// onMarginalize() change; call it from that thread (DepthProvider's contract).
class LidarDepthProvider final : public DepthProvider {
 public:
  /// What the provider reads of a keyframe: its map in its LiDAR frame (nullptr when the plugin
  /// holds none) and the T_b_l to put it into b with.
  struct KeyframeMap {
    const PointCloud* map_l = nullptr;
    Pose T_b_l;
  };
  using Lookup = std::function<KeyframeMap(KeyframeId)>;

  LidarDepthProvider(const RayDepthOptions& options, Lookup lookup);
  ~LidarDepthProvider() override;

  std::optional<DepthEstimate> depthAlongRay(KeyframeId keyframe, const Eigen::Vector3d& origin_k,
                                             const Eigen::Vector3d& direction_k,
                                             double max_range_m) const override;

  /// The same query with why it gave nothing (for tests and statistics). Throws as
  /// depthAlongRay() does.
  RayDepthResult query(KeyframeId keyframe, const Eigen::Vector3d& origin_k, const Eigen::Vector3d& direction_k,
                       double max_range_m) const;

  /// Every later query answers nothing (the plugin is being destroyed).
  void detach() { lookup_ = nullptr; }

  const RayDepthOptions& options() const { return options_; }

 private:
  RayDepthOptions options_;
  Lookup lookup_;
};

}  // namespace vilog::lidar
