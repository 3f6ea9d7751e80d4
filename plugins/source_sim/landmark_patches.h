#pragma once
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "world.h"

namespace vilog::sim {

/// The corner patch painted around one landmark in the image mode: an X-corner (checker
/// quadrants sgn(a)·sgn(b)) in the surface's tangent plane at the landmark, so that the corner's
/// saddle point is the landmark itself and a corner detector finds it where the feature mode
/// projects it. (a, b) are the coordinates along e1, e2; the pattern fades out smoothly between
/// 0.6 R and R (no corners at its rim).
///
/// Scale: the pattern is self-similar (an X-corner looks the same at every range) up to its
/// radius R, so R is what sets the range at which it is still detectable: R = 0.45 × the
/// distance to the nearest other landmark (patches never overlap), at most `max_radius_m`, and
/// on a curved surface at most 0.6 × the radius of curvature (a pole's 0.12 m → 7 cm; a crown's
/// 1.5–2.8 m → the cap). With the default 0.6 m cap a facade corner spans ±10 px at 60 m with
/// the i2Nav camera (f ≈ 1065 px), ±5 px with EuRoC's (f ≈ 458 px).
struct LandmarkPatch {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_w = Eigen::Vector3d::UnitZ();  // the surface's outward normal at p_w
  Eigen::Vector3d e1_w = Eigen::Vector3d::UnitX(), e2_w = Eigen::Vector3d::UnitY();  // tangents
  double radius_m = 0.0;
};

/// Every landmark's patch, and a spatial hash to find the patch (if any) that covers a surface
/// point: the renderer asks once per pixel.
class LandmarkPatches {
 public:
  /// Builds the patches of `world.landmarks` (same ids). Each landmark's surface is the world's
  /// primitive it lies on (nearest surface; the tangent frame: e1 horizontal on vertical
  /// surfaces, east on the ground and on caps). The World must outlive this object.
  explicit LandmarkPatches(const World& world, double max_radius_m = 0.6);

  const LandmarkPatch& patch(std::uint32_t landmark) const { return patches_[landmark]; }
  std::size_t size() const { return patches_.size(); }

  /// The landmark whose patch covers the surface point p_w with outward normal n_w (within its
  /// radius, on its surface: the normals within 60°, p_w within 0.3 R of the tangent plane),
  /// or -1.
  std::int64_t find(const Eigen::Vector3d& p_w, const Eigen::Vector3d& n_w) const;

 private:
  std::uint64_t key(const Eigen::Vector3d& p) const;

  std::vector<LandmarkPatch> patches_;
  double cell_ = 1.2;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

/// The pattern value in [-1, 1] at tangent-plane coordinates (a, b) of a patch of radius r.
inline double cornerPattern(double a, double b, double r) {
  const double rho2 = (a * a + b * b) / (r * r);
  if (rho2 >= 1.0) return 0.0;
  const double s = (a >= 0.0) == (b >= 0.0) ? 1.0 : -1.0;
  if (rho2 <= 0.36) return s;
  const double rho = std::sqrt(rho2);
  const double w = 0.5 + 0.5 * std::cos(M_PI * (rho - 0.6) / 0.4);  // 1 at 0.6 R, 0 at R
  return s * w;
}

}  // namespace vilog::sim
