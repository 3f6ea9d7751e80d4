#pragma once
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "vilog/pose.h"

namespace vilog::camera {

/// One ray of a feature: the camera pose T_w_c of the keyframe and the normalised undistorted
/// coordinates (x, y) of the feature there.
struct Ray {
  Pose T_w_c;
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
};

/// What triangulate() found: the point in w, and the largest angle between the first ray and
/// another (the parallax), rad.
struct Triangulated {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  double parallax_rad = 0.0;
};

/// The point closest, in the least-squares sense of the linear (DLT) form, to every ray
/// (each row pair x·P₃ − P₁, y·P₃ − P₂ of the camera's world-to-camera [R | t], rows scaled
/// to unit norm), solved by SVD. Nothing with fewer than two rays, a rank-deficient system, or
/// a point not in front of every camera by `min_depth_m`.
std::optional<Triangulated> triangulate(const std::vector<Ray>& rays, double min_depth_m);

}  // namespace vilog::camera
