#include "lidar_options.h"

#include "vilog/errors.h"
#include "vilog/param_read.h"
#include "vilog/pose_parameter.h"

namespace vilog::lidar {

ParamSchema lidarParameters() {
  return {
      ParamSpec::real("rate_hz", "nominal sweep rate (informational)")
          .withDefault("10.0")
          .greaterThan(0.0)
          .range(0.0, 1000.0)
          .unit("Hz"),
      ParamSpec::any("T_b_l",
                     "LiDAR to body (IMU) extrinsic: {p: [x, y, z], q: [x, y, z, w]} or "
                     "{matrix: 4x4}; the initial guess when estimated")
          .required(),
      ParamSpec::boolean("estimate_extrinsic",
                         "estimate T_b_l online as block calib/<sensor>/extrinsic")
          .withDefault("true"),
      ParamSpec::real("extrinsic_sigma_m", "prior standard deviation of T_b_l's translation")
          .withDefault("0.05")
          .greaterThan(0.0)
          .range(0.0, 10.0)
          .unit("m"),
      ParamSpec::real("extrinsic_sigma_deg", "prior standard deviation of T_b_l's rotation")
          .withDefault("2.0")
          .greaterThan(0.0)
          .range(0.0, 180.0)
          .unit("deg"),
      ParamSpec::map("dt", "LiDAR clock offset, t_true = t_stamp + dt",
                     {ParamSpec::real("init_s", "initial value (the constant when not estimated)")
                          .withDefault("0.0")
                          .range(-1.0, 1.0)
                          .unit("s"),
                      ParamSpec::boolean("estimate", "estimate it as block calib/<sensor>/dt")
                          .withDefault("false")})
          .withDefault("{}"),
      ParamSpec::real("dt_sigma_s", "prior standard deviation of an estimated dt")
          .withDefault("0.02")
          .greaterThan(0.0)
          .range(0.0, 1.0)
          .unit("s"),
      ParamSpec::integer("keyframe_every", "every k-th sweep requests a keyframe at its start")
          .withDefault("1")
          .range(1, 1000),
      ParamSpec::real("keyframe_tolerance_s",
                      "a keyframe within this of a sweep's start is reused, else one is made")
          .withDefault("0.002")
          .range(0.0, 0.1)
          .unit("s"),
      ParamSpec::real("min_range_m", "returns closer than this are dropped (the platform)")
          .withDefault("1.0")
          .range(0.0, 1000.0)
          .unit("m"),
      ParamSpec::real("max_range_m", "returns farther than this are dropped")
          .withDefault("80.0")
          .greaterThan(0.0)
          .range(0.0, 10000.0)
          .unit("m"),
      ParamSpec::real("voxel_m", "voxel of each keyframe's de-skewed map")
          .withDefault("0.4")
          .greaterThan(0.0)
          .range(0.0, 10.0)
          .unit("m"),
      ParamSpec::real("plane_voxel_m", "at most one plane point per voxel of this size")
          .withDefault("1.0")
          .greaterThan(0.0)
          .range(0.0, 100.0)
          .unit("m"),
      ParamSpec::integer("plane_neighbours", "neighbours of a local plane fit (PCA)")
          .withDefault("8")
          .range(3, 100),
      ParamSpec::real("plane_search_m",
                      "neighbours of a plane fit are searched this far (a far surface's rings are "
                      "metres apart)")
          .withDefault("4.0")
          .greaterThan(0.0)
          .range(0.0, 100.0)
          .unit("m"),
      ParamSpec::real("plane_max_distance_m",
                      "largest distance of a neighbour from its fitted plane")
          .withDefault("0.05")
          .greaterThan(0.0)
          .range(0.0, 10.0)
          .unit("m"),
      ParamSpec::real("plane_min_planarity",
                      "smallest (sqrt(l1) - sqrt(l0)) / sqrt(l2) of a plane fit's neighbour scatter "
                      "(eigenvalues l0 <= l1 <= l2): 1 for a flat patch, 0 for a line (a pole's or a "
                      "trunk's neighbours), whose plane is any plane containing it")
          .withDefault("0.5")
          .range(0.0, 1.0),
      ParamSpec::integer("flat_patch_neighbours",
                         "a plane point is used only when this many of its nearest map points (within "
                         "plane_search_m) are flat too (within plane_max_distance_m of one plane): "
                         "a few neighbours of a curved surface such as a tree's crown fit a plane "
                         "within the noise and bias the point-to-plane distance; 0 turns the check off")
          .withDefault("16")
          .range(0, 200),
      ParamSpec::integer("max_points_per_pair",
                         "point-to-plane factors of one keyframe against one earlier keyframe")
          .withDefault("50")
          .range(1, 100000),
      ParamSpec::real("point_sigma_m", "standard deviation of a point-to-plane distance")
          .withDefault("0.05")
          .greaterThan(0.0)
          .range(0.0, 10.0)
          .unit("m"),
      ParamSpec::integer("pairs_back", "earlier LiDAR keyframes each keyframe is matched against")
          .withDefault("2")
          .range(1, 10),
      ParamSpec::real("degenerate_min_eigenvalue",
                      "a keyframe whose point-to-plane information (rotation scaled by "
                      "degenerate_length_m) has a smallest eigenvalue below this is flagged "
                      "degenerate in topology.csv")
          .withDefault("50.0")
          .range(0.0, 1e12),
      ParamSpec::real("degenerate_length_m", "the lever that puts rotation in metres")
          .withDefault("10.0")
          .greaterThan(0.0)
          .range(0.0, 1000.0)
          .unit("m"),
      ParamSpec::string("factor_log",
                        "a CSV file (evaluation): one line a point-to-plane factor as it is made: the "
                        "kernel's factor id (culling.csv's), keyframe i, the stamp (ns) of i's sweep as "
                        "received and the point's index in it, keyframe j and its sweep's stamp; "
                        "empty: none")
          .withDefault("\"\""),
      ParamSpec::integer("threads",
                         "threads finding a sweep's plane points and associating the window's frame "
                         "pairs (0: one a core); the factors are the same for any number")
          .withDefault("0")
          .range(0, 64),
      ParamSpec::map(
          "depth",
          "the depth_provider service (a camera's feature depth): a keyframe's de-skewed map near "
          "a ray, the nearest surface along it, a PCA plane and the ray-plane intersection",
          {ParamSpec::boolean("offer",
                              "offer the service (with two LiDARs the first in the config that "
                              "offers it answers, the others skip)")
               .withDefault("true"),
           ParamSpec::real("radius_m", "a map point is near the ray within radius_m + radius_per_m * range")
               .withDefault("0.3")
               .greaterThan(0.0)
               .range(0.0, 10.0)
               .unit("m"),
           ParamSpec::real("radius_per_m",
                           "the growth of that radius with range (about the beams' spacing: 16 "
                           "beams over 30 deg are 2 deg, 0.035 m/m, apart)")
               .withDefault("0.03")
               .range(0.0, 1.0),
           ParamSpec::integer("min_support", "fewest points of the surface a plane is fitted to")
               .withDefault("6")
               .range(4, 10000),
           ParamSpec::real("gap_m",
                           "points near the ray split into surfaces at a gap along it of more "
                           "than gap_m + gap_per_m * range")
               .withDefault("1.0")
               .greaterThan(0.0)
               .range(0.0, 100.0)
               .unit("m"),
           ParamSpec::real("gap_per_m", "the growth of that gap with range")
               .withDefault("0.05")
               .range(0.0, 1.0),
           ParamSpec::integer("min_rings",
                              "fewest rings the surface's points must come from (one ring's points "
                              "are a line, or an arc on the ground)")
               .withDefault("2")
               .range(1, 1000),
           ParamSpec::real("max_sigma_m", "largest RMS distance of the surface's points from its plane")
               .withDefault("0.05")
               .greaterThan(0.0)
               .range(0.0, 10.0)
               .unit("m"),
           ParamSpec::real("max_eigen_ratio",
                           "largest l0 / l1 of their scatter (eigenvalues l0 <= l1 <= l2): a line "
                           "(one ring) or a blob is not a plane")
               .withDefault("0.05")
               .greaterThan(0.0)
               .range(0.0, 1.0),
           ParamSpec::real("max_incidence_deg",
                           "largest angle between the ray and the plane's normal (grazing beyond)")
               .withDefault("75.0")
               .greaterThan(0.0)
               .range(0.0, 89.0)
               .unit("deg"),
           ParamSpec::real("extrinsic_sigma_m",
                           "T_b_l's translation uncertainty (per axis) the depth's sigma takes in; 0: "
                           "the plane fit's alone")
               .withDefault("0.0")
               .range(0.0, 10.0)
               .unit("m"),
           ParamSpec::real("extrinsic_sigma_deg",
                           "T_b_l's rotation uncertainty (per axis) the depth's sigma takes in (0.5 deg "
                           "is 17 cm at 20 m); 0: the plane fit's alone")
               .withDefault("0.0")
               .range(0.0, 180.0)
               .unit("deg")})
          .withDefault("{}"),
  };
}

std::string lidarExampleParameters() {
  return "{T_b_l: {p: [0.042, -0.018, -0.063], q: [0.0, 0.0, 0.0, 1.0]}, dt: {init_s: 0.0, "
         "estimate: true}, max_points_per_pair: 100}";
}

LidarOptions readLidarOptions(const YAML::Node& params, const std::string& prefix) {
  LidarOptions o;
  o.rate_hz = readParam(params, "rate_hz", o.rate_hz, prefix);
  const YAML::Node T = paramChild(params, "T_b_l");
  if (!T || T.IsNull()) throw ConfigError(joinParamKey(prefix, "T_b_l"), "the LiDAR extrinsic T_b_l");
  o.T_b_l = readPoseParameter(T, joinParamKey(prefix, "T_b_l"));
  o.estimate_extrinsic = readParam(params, "estimate_extrinsic", o.estimate_extrinsic, prefix);
  o.extrinsic_sigma_m = readParam(params, "extrinsic_sigma_m", o.extrinsic_sigma_m, prefix);
  o.extrinsic_sigma_deg = readParam(params, "extrinsic_sigma_deg", o.extrinsic_sigma_deg, prefix);
  const YAML::Node dt = paramChild(params, "dt");
  o.dt_init_s = readParam(dt, "init_s", o.dt_init_s, joinParamKey(prefix, "dt"));
  o.estimate_dt = readParam(dt, "estimate", o.estimate_dt, joinParamKey(prefix, "dt"));
  o.dt_sigma_s = readParam(params, "dt_sigma_s", o.dt_sigma_s, prefix);
  o.keyframe_every = readParam(params, "keyframe_every", o.keyframe_every, prefix);
  o.keyframe_tolerance_s = readParam(params, "keyframe_tolerance_s", o.keyframe_tolerance_s, prefix);
  o.min_range_m = readParam(params, "min_range_m", o.min_range_m, prefix);
  o.max_range_m = readParam(params, "max_range_m", o.max_range_m, prefix);
  if (!(o.min_range_m < o.max_range_m)) {
    throw ConfigError(joinParamKey(prefix, "max_range_m"), "more than min_range_m");
  }
  o.voxel_m = readParam(params, "voxel_m", o.voxel_m, prefix);
  o.plane_voxel_m = readParam(params, "plane_voxel_m", o.plane_voxel_m, prefix);
  o.plane_neighbours = readParam(params, "plane_neighbours", o.plane_neighbours, prefix);
  o.plane_search_m = readParam(params, "plane_search_m", o.plane_search_m, prefix);
  o.plane_max_distance_m = readParam(params, "plane_max_distance_m", o.plane_max_distance_m, prefix);
  o.plane_min_planarity = readParam(params, "plane_min_planarity", o.plane_min_planarity, prefix);
  o.flat_patch_neighbours = readParam(params, "flat_patch_neighbours", o.flat_patch_neighbours, prefix);
  if (o.flat_patch_neighbours > 0 && o.flat_patch_neighbours < 3) {
    throw ConfigError(joinParamKey(prefix, "flat_patch_neighbours"), "0 (no check) or at least 3 (a plane)");
  }
  o.max_points_per_pair = readParam(params, "max_points_per_pair", o.max_points_per_pair, prefix);
  o.point_sigma_m = readParam(params, "point_sigma_m", o.point_sigma_m, prefix);
  o.pairs_back = readParam(params, "pairs_back", o.pairs_back, prefix);
  o.degenerate_min_eigenvalue =
      readParam(params, "degenerate_min_eigenvalue", o.degenerate_min_eigenvalue, prefix);
  o.degenerate_length_m = readParam(params, "degenerate_length_m", o.degenerate_length_m, prefix);
  o.threads = readParam(params, "threads", o.threads, prefix);
  o.factor_log = readParam(params, "factor_log", o.factor_log, prefix);
  const YAML::Node depth = paramChild(params, "depth");
  const std::string depth_prefix = joinParamKey(prefix, "depth");
  o.offer_depth = readParam(depth, "offer", o.offer_depth, depth_prefix);
  RayDepthOptions& d = o.depth;
  d.radius_m = readParam(depth, "radius_m", d.radius_m, depth_prefix);
  d.radius_per_m = readParam(depth, "radius_per_m", d.radius_per_m, depth_prefix);
  d.min_support = readParam(depth, "min_support", d.min_support, depth_prefix);
  d.gap_m = readParam(depth, "gap_m", d.gap_m, depth_prefix);
  d.gap_per_m = readParam(depth, "gap_per_m", d.gap_per_m, depth_prefix);
  d.min_rings = readParam(depth, "min_rings", d.min_rings, depth_prefix);
  d.max_sigma_m = readParam(depth, "max_sigma_m", d.max_sigma_m, depth_prefix);
  d.max_eigen_ratio = readParam(depth, "max_eigen_ratio", d.max_eigen_ratio, depth_prefix);
  d.max_incidence_deg = readParam(depth, "max_incidence_deg", d.max_incidence_deg, depth_prefix);
  d.extrinsic_sigma_m = readParam(depth, "extrinsic_sigma_m", d.extrinsic_sigma_m, depth_prefix);
  d.extrinsic_sigma_deg = readParam(depth, "extrinsic_sigma_deg", d.extrinsic_sigma_deg, depth_prefix);
  return o;
}

}  // namespace vilog::lidar
