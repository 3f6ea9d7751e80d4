#pragma once
#include <Eigen/Core>

#include "vilog/measurements/point_cloud.h"
#include "vilog/pose.h"

namespace vilog::lidar {

/// How a ray's depth is read off a keyframe's map (sensors.<lidar>.depth: lidarParameters()).
///   radius_m, radius_per_m   a map point is near the ray o + t·d when its distance from the
///                            ray is at most radius_m + radius_per_m · t (a cone: a far surface's
///                            rings are farther apart, ~2° for a 16-beam sensor).
///   min_support              fewer points in the surface the ray meets: nothing.
///   gap_m, gap_per_m         the points near the ray, ordered along it, split into surfaces
///                            where two consecutive ones are more than gap_m + gap_per_m · t apart
///                            along the ray; the ray meets the nearest surface, whatever its size:
///                            a pole or a stray return in front hides what lies behind (nothing
///                            rather than the wall behind a pole).
///   min_rings                the surface's points must come from at least this many rings: one
///                            ring's points are a line or, on the ground near the sensor, an arc
///                            whose curvature alone would tilt the plane.
///   max_sigma_m              the fitted plane's RMS point distance (√λ0) above this: not planar.
///   max_eigen_ratio          λ0 / λ1 of the scatter above this: a line (one ring, spread only
///                            by noise across it) or a blob, not a patch. Not (√λ1 − √λ0) / √λ2:
///                            an oblique patch is long along the ray's footprint and still a plane.
///   max_incidence_deg        the angle between the ray and the plane's normal above this:
///                            grazing, nothing (the depth's σ grows as 1 / cos).
///   extrinsic_sigma_m, extrinsic_sigma_deg   the uncertainty of T_b_l (per axis) that σ takes
///                            in: 0 (the default) for the fit's alone. A rotation error δθ of the
///                            map about the LiDAR moves the plane by δθ · (p × n) at the hit p
///                            (in l), a translation error δp by n · δp.
struct RayDepthOptions {
  double radius_m = 0.3;
  double radius_per_m = 0.03;
  int min_support = 6;
  double gap_m = 1.0;
  double gap_per_m = 0.05;
  int min_rings = 2;
  double max_sigma_m = 0.05;
  double max_eigen_ratio = 0.05;
  double max_incidence_deg = 75.0;
  double extrinsic_sigma_m = 0.0;
  double extrinsic_sigma_deg = 0.0;
};

/// Why a ray got no depth (RayDepthResult::outcome).
enum class RayDepthOutcome {
  kAnswered,
  kBadInput,        // non-finite origin or direction, or max_range_m not > 0
  kUnknownKeyframe, // no map of that keyframe (LidarDepthProvider)
  kTooFewPoints,    // the nearest surface near the ray has fewer than min_support points or
                    // min_rings rings, or there is none within range
  kNotPlanar,       // the surface's points fit no plane (spread, eigenvalue ratio)
  kGrazing,         // incidence beyond max_incidence_deg
  kOutOfRange,      // the intersection behind the origin, beyond max_range_m, or outside the
                    // extent of the points it was fitted to (the plane extrapolated: a ray
                    // past a roof's edge, over the facade's points below it)
};

/// The answer, in the frame the ray was given in (the keyframe's body frame b_k):
///   depth_m, sigma_m, normal (towards the origin), support (points fitted) when kAnswered;
///   the outcome and the points near the ray always.
struct RayDepthResult {
  RayDepthOutcome outcome = RayDepthOutcome::kBadInput;
  double depth_m = 0.0;
  double sigma_m = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  int support = 0;
  int near_ray = 0;
};

/// The depth along the ray o_b + t·d_b (b the body frame, d_b unit length; the caller checks
/// that) of the map `map_l` (a de-skewed sweep in its LiDAR frame l at the keyframe's stamp),
/// with T_b_l the extrinsic the map is put into b with: the map's points near the ray (a cone,
/// brute force over the map: a voxel-filtered sweep is a few thousand points), the nearest
/// surface along it, a plane fitted to that surface by PCA (fitLocalPlane), and the ray-plane
/// intersection within (0, max_range_m] and within the points' extent along the plane's two
/// in-plane axes.
///
/// σ: the plane's offset uncertainty at the intersection, s²·(1/n + u₁²/(n λ₁) + u₂²/(n λ₂))
/// (the fitted plane's offset and tilt errors of a least-squares fit, u the intersection's
/// in-plane offsets from the centroid along the scatter's axes, s² = n λ₀ / (n − 3) the
/// residual variance), plus the extrinsic terms when set (options), divided by the cosine of
/// the incidence angle. Never the keyframe pose's uncertainty (the depth is in b_k). With the
/// extrinsic terms at 0 it is the fit's alone: an error of T_b_l moves the map against b by far
/// more at range (0.5° is 17 cm at 20 m) and the consumer must allow for it.
/// Throws std::invalid_argument when options.min_support < 4 (σ needs n − 3 > 0).
RayDepthResult depthAlongRay(const PointCloud& map_l, const Pose& T_b_l, const Eigen::Vector3d& o_b,
                             const Eigen::Vector3d& d_b, double max_range_m, const RayDepthOptions& options);

}  // namespace vilog::lidar
