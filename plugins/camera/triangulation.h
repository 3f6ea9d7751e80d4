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

/// What triangulateConsistent() found: the point from the consistent rays (parallax against the
/// first of them) and which rays those are.
struct ConsistentTriangulation {
  Triangulated point;
  std::vector<bool> inlier;
};

/// triangulate() on the rays that agree: a track's observations may include a wrong one (a
/// tracker's jump to another corner, a wrong frame), which would put the point anywhere and,
/// through the feature's first inverse depth, make the feature's correct observations look
/// inconsistent to the elastic policy. Each ray's disagreement is
/// D_k = ‖S_k (π(T_c_w p) − xy_k)‖² / 2 (S_k its square-root information; / 2 because the point
/// carries the other rays' noise too: about χ²(2) for a consistent ray); the worst ray above
/// `gate_d2` is dropped and the rest triangulated again, while more than two rays remain. When
/// the rays cannot be triangulated together (a ray puts the point behind a camera), the one
/// whose leaving out gives the best triangulation is dropped. Nothing when two rays remain that
/// disagree or no subset triangulates. `sqrt_information` has one entry per ray.
std::optional<ConsistentTriangulation> triangulateConsistent(const std::vector<Ray>& rays,
                                                             const std::vector<Eigen::Matrix2d>& sqrt_information,
                                                             double min_depth_m, double gate_d2);

}  // namespace vilog::camera
