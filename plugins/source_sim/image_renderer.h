#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "landmark_patches.h"
#include "ray_caster.h"
#include "sensor_setup.h"
#include "vilog/measurements/image.h"
#include "vilog/pose.h"
#include "world.h"

namespace vilog::sim {

/// Renders 8-bit grayscale images of the textured world through the camera's pinhole-radtan
/// model, pixel by pixel: each pixel's ray comes from undistorting the pixel (not rendering
/// undistorted and remapping): the model's inverse is solved once per pixel corner (Newton,
/// unprojectRadtan) into a lookup table, and a ray anywhere inside a pixel is the bilinear blend
/// of its four corners' (the distortion is smooth: the blend is exact to ~1e-4 px). The ray is
/// cast through the RayCaster's grid (the LiDAR's), so a frame costs one cast per pixel.
///
/// Texture (what a pixel shows at the ray's first hit):
///  - a smooth, low-contrast base: an albedo per surface kind, a fixed sun's Lambert term on the
///    surface normal, and a ±8 % sum of three sinusoids of the 3-D hit point (wavelengths 1.7 to
///    4.3 m: no corners of its own); the sky is a bright gradient in elevation;
///  - the landmarks' corner patches (landmark_patches.h), multiplying the base by 1 ± 0.6 × the
///    pattern, painted as a decal on the patch's tangent plane: the pixel's rays are intersected
///    with that plane (not the scene). A pixel whose centre ray hits a patch and that an edge of
///    the corner crosses (its four corners' a or b differ in sign: the ray-to-plane map is
///    projective, so this is exact) is box-filtered with supersampling × supersampling rays, so
///    the corner's edges are anti-aliased and its saddle point sits at the landmark's
///    projection; a pixel no edge crosses takes the smooth pattern at its centre. Elsewhere one
///    ray a pixel (silhouettes are aliased).
///
/// Exposure: value = 255 · gain · intensity + σ · N(0, 1), rounded and clamped to 0..255; the
/// noise is counter-based per (seed, frame, row), so the image does not depend on the number of
/// threads. Pixels no ray of the model reaches (unprojectRadtan fails) are 0.
class ImageRenderer {
 public:
  /// The World, RayCaster and LandmarkPatches must outlive the renderer.
  ImageRenderer(const CameraSetup& setup, const World& world, const RayCaster& caster,
                const LandmarkPatches& patches);

  /// The image of the scene seen from T_w_c (camera: x right, y down, z forward).
  Image render(const Pose& T_w_c, Timestamp stamp, double gain, double noise_sigma, std::uint64_t noise_seed,
               std::uint64_t frame) const;

  /// The noise-free intensity in [0, 1] of pixel (u, v) (pixel centres at integer coordinates,
  /// as projectRadtan's): what render() writes before exposure (for tests).
  double intensity(const Pose& T_w_c, int u, int v) const;

 private:
  // The normalised undistorted ray at (i + su - 0.5, j + sv - 0.5), su, sv in [0, 1].
  Eigen::Vector2d rayAt(int i, int j, double su, double sv) const;
  bool pixelValid(int i, int j) const;
  double shade(const Eigen::Matrix3d& R_w_c, const Eigen::Vector3d& o, int i, int j) const;
  void renderRows(const Pose& T_w_c, int row0, int row_step, double gain, double noise_sigma,
                  std::uint64_t noise_seed, std::uint64_t frame, Image& image) const;

  CameraSetup setup_;
  const World& world_;
  const RayCaster& caster_;
  const LandmarkPatches& patches_;
  std::vector<Eigen::Vector2d> corner_xy_;  // (width + 1) × (height + 1), row-major
  std::vector<char> corner_valid_;
};

}  // namespace vilog::sim
