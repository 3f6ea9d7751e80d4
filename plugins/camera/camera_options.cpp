#include "camera_options.h"

#include "vilog/errors.h"
#include "vilog/param_read.h"
#include "vilog/pose_parameter.h"

namespace vilog::camera {
namespace {


template <class T>
T required(const YAML::Node& params, const std::string& key, const std::string& prefix) {
  const YAML::Node node = paramChild(params, key);
  if (!node || node.IsNull()) throw ConfigError(joinParamKey(prefix, key), "a value (required)");
  return readParam<T>(params, key, T{}, prefix);
}

}  // namespace

ParamSchema cameraParameters() {
  return {
      ParamSpec::real("rate_hz", "nominal frame rate (with keyframe_every: how long the camera may go "
                                 "without a factor and stay active)")
          .withDefault("10.0")
          .greaterThan(0.0)
          .range(0.0, 1000.0)
          .unit("Hz"),
      ParamSpec::map("intrinsics", "pinhole camera with a lens model for the distorted pixels",
                     {ParamSpec::string("model", "radtan: radial-tangential (k1 k2 p1 p2 k3); "
                                                 "equidistant: Kannala-Brandt fisheye (k1 k2 k3 k4)")
                          .withDefault("radtan")
                          .oneOf({"radtan", "equidistant"}),
                      ParamSpec::real("fx", "focal length along u").required().greaterThan(0.0).unit("px"),
                      ParamSpec::real("fy", "focal length along v").required().greaterThan(0.0).unit("px"),
                      ParamSpec::real("cx", "principal point u").required().range(-1e5, 1e5).unit("px"),
                      ParamSpec::real("cy", "principal point v").required().range(-1e5, 1e5).unit("px"),
                      ParamSpec::integer("width", "image width").required().range(1, 100000).unit("px"),
                      ParamSpec::integer("height", "image height").required().range(1, 100000).unit("px"),
                      ParamSpec::vector("distortion", -1,
                                        "radtan: 5 numbers k1 k2 p1 p2 k3 (OpenCV's order); "
                                        "equidistant: 4 numbers k1 k2 k3 k4 (cv::fisheye's); "
                                        "absent: no distortion")
                          .range(-10.0, 10.0)})
          .required(),
      ParamSpec::any("T_b_c",
                     "camera to body (IMU) extrinsic: {p: [x, y, z], q: [x, y, z, w]} or "
                     "{matrix: 4x4}; the initial guess when estimated")
          .required(),
      ParamSpec::boolean("estimate_extrinsic",
                         "estimate T_b_c online as block calib/<sensor>/extrinsic")
          .withDefault("true"),
      ParamSpec::real("extrinsic_sigma_m", "prior standard deviation of T_b_c's translation")
          .withDefault("0.05")
          .greaterThan(0.0)
          .range(0.0, 10.0)
          .unit("m"),
      ParamSpec::real("extrinsic_sigma_deg", "prior standard deviation of T_b_c's rotation")
          .withDefault("2.0")
          .greaterThan(0.0)
          .range(0.0, 180.0)
          .unit("deg"),
      ParamSpec::map("dt", "camera clock offset, t_true = t_stamp + dt",
                     {ParamSpec::real("init_s", "initial value (the constant when not estimated)")
                          .withDefault("0.0")
                          .range(-1.0, 1.0)
                          .unit("s"),
                      ParamSpec::boolean("estimate", "estimate it (see dt_mode)")
                          .withDefault("false")})
          .withDefault("{}"),
      ParamSpec::string("dt_mode",
                        "per_keyframe: one offset calib/<sensor>/dt/<kf> a camera keyframe linked "
                        "by a random walk; shared: one offset calib/<sensor>/dt")
          .withDefault("per_keyframe")
          .oneOf({"per_keyframe", "shared"}),
      ParamSpec::real("dt_sigma_s", "prior standard deviation of the first (or the shared) offset")
          .withDefault("0.02")
          .greaterThan(0.0)
          .range(0.0, 1.0)
          .unit("s"),
      ParamSpec::real("dt_random_walk_sigma",
                      "random walk of the per-keyframe offsets: sigma of their difference over "
                      "one second (the choice measured in docs/benchmarks.md)")
          .withDefault("0.0003")
          .greaterThan(0.0)
          .range(0.0, 1.0)
          .unit("s/sqrt(s)"),
      ParamSpec::real("pixel_sigma_px", "standard deviation of a feature's pixel, per axis")
          .withDefault("1.0")
          .greaterThan(0.0)
          .range(0.0, 100.0)
          .unit("px"),
      ParamSpec::boolean("anchor_noise",
                         "whiten each reprojection residual for its anchor's pixel noise as well as "
                         "the observer's (the anchor's ray is held fixed by the inverse depth, so its "
                         "noise reaches every residual of the feature: about twice the variance, "
                         "which the chi2 policy otherwise reads as inconsistency)")
          .withDefault("false"),
      ParamSpec::integer("keyframe_every",
                         "every k-th frame with features requests a keyframe at t_stamp + dt")
          .withDefault("2")
          .range(1, 1000),
      ParamSpec::real("keyframe_tolerance_s",
                      "a keyframe within this of a frame's time is reused, else one is made")
          .withDefault("0.002")
          .range(0.0, 0.1)
          .unit("s"),
      ParamSpec::real("min_depth_m", "a triangulated feature nearer than this is not used")
          .withDefault("0.5")
          .greaterThan(0.0)
          .range(0.0, 1000.0)
          .unit("m"),
      ParamSpec::real("max_depth_m", "a triangulated feature farther than this is not used")
          .withDefault("100.0")
          .greaterThan(0.0)
          .range(0.0, 100000.0)
          .unit("m"),
      ParamSpec::real("min_parallax_deg",
                      "a feature is triangulated once its rays span at least this angle (the "
                      "inverse depth keeps a far feature's bearing useful)")
          .withDefault("0.1")
          .range(0.0, 90.0)
          .unit("deg"),
      ParamSpec::boolean("depth_prior",
                         "when a depth_provider service is offered (a LiDAR): a new feature's "
                         "depth is asked along its anchor ray and, when answered, initialises it "
                         "and enters as a prior on its inverse depth with the service's sigma; "
                         "false: triangulation only (as without the service)")
          .withDefault("true"),
      ParamSpec::real("depth_prior_max_gap_s",
                      "the depth is read off the map of the anchor keyframe or of the keyframes "
                      "nearest to it in time within this, nearest first (the LiDAR's keyframes "
                      "are not the camera's: at 5 Hz each they are ~0.1 s apart), the ray put "
                      "there through the current pose estimates")
          .withDefault("0.15")
          .range(0.0, 1.0)
          .unit("s"),
      ParamSpec::real("depth_prior_bearing_sigma_deg",
                      "the anchor ray's own direction uncertainty (T_b_c's rotation guess, not "
                      "in the service's sigma), taken into the prior's sigma on the surface met: "
                      "Z sigma tan(incidence); 0: the service's sigma alone")
          .withDefault("0.0")
          .range(0.0, 10.0)
          .unit("deg"),
      ParamSpec::string("feature_log",
                        "a CSV file (evaluation): one line a feature as its anchor leaves the "
                        "window: id, anchor stamp, the anchor's compensated x y, inverse depth "
                        "then and at creation, the depth prior's Z, sigma and map keyframe gap "
                        "(0 for an anchor without one); empty: none")
          .withDefault("\"\""),
      ParamSpec::map(
          "tracker",
          "the front end for image input (Shi-Tomasi corners, pyramidal KLT, forward-backward "
          "check, RANSAC F or H); feature-frame input does not use it",
          {ParamSpec::integer("max_features", "tracks kept a frame; new corners fill up to it")
               .withDefault("150")
               .range(1, 10000),
           ParamSpec::real("min_distance_px", "minimum distance between two features")
               .withDefault("30.0")
               .range(1.0, 1000.0)
               .unit("px"),
           ParamSpec::real("quality_level", "Shi-Tomasi: a corner's minimum eigenvalue over the best one's")
               .withDefault("0.01")
               .greaterThan(0.0)
               .range(0.0, 1.0),
           ParamSpec::integer("window_px", "KLT window side (odd)").withDefault("15").range(3, 101).unit("px"),
           ParamSpec::integer("pyramid_levels", "KLT pyramid levels above the image").withDefault("3").range(0, 8),
           ParamSpec::real("fb_threshold_px", "forward-backward check: largest |x - back(forward(x))|")
               .withDefault("0.5")
               .greaterThan(0.0)
               .range(0.0, 100.0)
               .unit("px"),
           ParamSpec::real("max_patch_error",
                           "KLT's mean absolute grey difference of the window at the end (0-255): "
                           "a track above it ends")
               .withDefault("40.0")
               .greaterThan(0.0)
               .range(0.0, 255.0),
           ParamSpec::boolean("ransac", "the geometric check (fundamental matrix or homography)")
               .withDefault("true"),
           ParamSpec::real("ransac_threshold_px",
                           "RANSAC inlier threshold, in pixels of the undistorted pinhole of "
                           "focal (fx + fy) / 2")
               .withDefault("1.0")
               .greaterThan(0.0)
               .range(0.0, 100.0)
               .unit("px"),
           ParamSpec::real("ransac_confidence", "RANSAC confidence").withDefault("0.99").range(0.5, 0.999999),
           ParamSpec::real("homography_min_ratio",
                           "the homography's inliers are kept (planar scene, pure rotation) when "
                           "they number at least this times the fundamental matrix's")
               .withDefault("0.9")
               .range(0.0, 1.0),
           ParamSpec::integer("border_px", "no new corner nearer the image edge than this")
               .withDefault("10")
               .range(0, 1000)
               .unit("px")})
          .withDefault("{}"),
  };
}

std::string cameraExampleParameters() {
  return "{intrinsics: {fx: 1064.895, fy: 1065.2546, cx: 801.4049, cy: 624.6878, width: 1600, "
         "height: 1200, distortion: [-0.1516, 0.0942, 0.000169, -0.000142, -0.0229]}, "
         "T_b_c: {p: [0.09, -0.2, -0.054], q: [0.5, 0.5, 0.5, 0.5]}, dt: {init_s: 0.0, "
         "estimate: true}, pixel_sigma_px: 0.7}";
}

CameraOptions readCameraOptions(const YAML::Node& params, const std::string& prefix) {
  CameraOptions o;
  o.rate_hz = readParam(params, "rate_hz", o.rate_hz, prefix);
  const YAML::Node K = paramChild(params, "intrinsics");
  const std::string k_prefix = joinParamKey(prefix, "intrinsics");
  if (!K || !K.IsMap()) throw ConfigError(k_prefix, "the camera intrinsics (a map)");
  const std::string model = readParam(K, "model", std::string("radtan"), k_prefix);
  const double fx = required<double>(K, "fx", k_prefix), fy = required<double>(K, "fy", k_prefix);
  const double cx = required<double>(K, "cx", k_prefix), cy = required<double>(K, "cy", k_prefix);
  const int width = required<int>(K, "width", k_prefix), height = required<int>(K, "height", k_prefix);
  if (model == "radtan") {
    const std::vector<double> d =
        readParam(K, "distortion", std::vector<double>{0.0, 0.0, 0.0, 0.0, 0.0}, k_prefix);
    if (d.size() != 5) throw ConfigError(joinParamKey(k_prefix, "distortion"), "5 numbers: k1 k2 p1 p2 k3");
    PinholeRadtan r;
    r.fx = fx, r.fy = fy, r.cx = cx, r.cy = cy, r.width = width, r.height = height;
    r.k1 = d[0], r.k2 = d[1], r.p1 = d[2], r.p2 = d[3], r.k3 = d[4];
    o.intrinsics = radtanCamera(r);
  } else if (model == "equidistant") {
    const std::vector<double> d = readParam(K, "distortion", std::vector<double>{0.0, 0.0, 0.0, 0.0}, k_prefix);
    if (d.size() != 4) {
      throw ConfigError(joinParamKey(k_prefix, "distortion"), "4 numbers for model equidistant: k1 k2 k3 k4");
    }
    PinholeEquidistant e;
    e.fx = fx, e.fy = fy, e.cx = cx, e.cy = cy, e.width = width, e.height = height;
    e.k1 = d[0], e.k2 = d[1], e.k3 = d[2], e.k4 = d[3];
    o.intrinsics = equidistantCamera(e);
  } else {
    throw ConfigError(joinParamKey(k_prefix, "model"), "radtan or equidistant");
  }
  const YAML::Node T = paramChild(params, "T_b_c");
  if (!T || T.IsNull()) throw ConfigError(joinParamKey(prefix, "T_b_c"), "the camera extrinsic T_b_c");
  o.T_b_c = readPoseParameter(T, joinParamKey(prefix, "T_b_c"));
  o.estimate_extrinsic = readParam(params, "estimate_extrinsic", o.estimate_extrinsic, prefix);
  o.extrinsic_sigma_m = readParam(params, "extrinsic_sigma_m", o.extrinsic_sigma_m, prefix);
  o.extrinsic_sigma_deg = readParam(params, "extrinsic_sigma_deg", o.extrinsic_sigma_deg, prefix);
  const YAML::Node dt = paramChild(params, "dt");
  o.dt_init_s = readParam(dt, "init_s", o.dt_init_s, joinParamKey(prefix, "dt"));
  o.estimate_dt = readParam(dt, "estimate", o.estimate_dt, joinParamKey(prefix, "dt"));
  const std::string mode = readParam(params, "dt_mode", std::string("per_keyframe"), prefix);
  if (mode == "per_keyframe") {
    o.dt_mode = OffsetEstimation::kPerKeyframe;
  } else if (mode == "shared") {
    o.dt_mode = OffsetEstimation::kShared;
  } else {
    throw ConfigError(joinParamKey(prefix, "dt_mode"), "per_keyframe or shared");
  }
  o.dt_sigma_s = readParam(params, "dt_sigma_s", o.dt_sigma_s, prefix);
  o.dt_random_walk_sigma = readParam(params, "dt_random_walk_sigma", o.dt_random_walk_sigma, prefix);
  o.pixel_sigma_px = readParam(params, "pixel_sigma_px", o.pixel_sigma_px, prefix);
  o.anchor_noise = readParam(params, "anchor_noise", o.anchor_noise, prefix);
  o.keyframe_every = readParam(params, "keyframe_every", o.keyframe_every, prefix);
  o.keyframe_tolerance_s = readParam(params, "keyframe_tolerance_s", o.keyframe_tolerance_s, prefix);
  o.min_depth_m = readParam(params, "min_depth_m", o.min_depth_m, prefix);
  o.max_depth_m = readParam(params, "max_depth_m", o.max_depth_m, prefix);
  if (!(o.min_depth_m < o.max_depth_m)) {
    throw ConfigError(joinParamKey(prefix, "max_depth_m"), "more than min_depth_m");
  }
  o.min_parallax_deg = readParam(params, "min_parallax_deg", o.min_parallax_deg, prefix);
  o.depth_prior = readParam(params, "depth_prior", o.depth_prior, prefix);
  o.depth_prior_max_gap_s = readParam(params, "depth_prior_max_gap_s", o.depth_prior_max_gap_s, prefix);
  o.depth_prior_bearing_sigma_deg =
      readParam(params, "depth_prior_bearing_sigma_deg", o.depth_prior_bearing_sigma_deg, prefix);
  o.feature_log = readParam(params, "feature_log", o.feature_log, prefix);
  const YAML::Node tr = paramChild(params, "tracker");
  const std::string t_prefix = joinParamKey(prefix, "tracker");
  FeatureTrackerOptions& t = o.tracker;
  t.max_features = readParam(tr, "max_features", t.max_features, t_prefix);
  t.min_distance_px = readParam(tr, "min_distance_px", t.min_distance_px, t_prefix);
  t.quality_level = readParam(tr, "quality_level", t.quality_level, t_prefix);
  t.window_px = readParam(tr, "window_px", t.window_px, t_prefix);
  if (t.window_px % 2 == 0) throw ConfigError(joinParamKey(t_prefix, "window_px"), "an odd number");
  t.pyramid_levels = readParam(tr, "pyramid_levels", t.pyramid_levels, t_prefix);
  t.fb_threshold_px = readParam(tr, "fb_threshold_px", t.fb_threshold_px, t_prefix);
  t.max_patch_error = readParam(tr, "max_patch_error", t.max_patch_error, t_prefix);
  t.ransac = readParam(tr, "ransac", t.ransac, t_prefix);
  t.ransac_threshold_px = readParam(tr, "ransac_threshold_px", t.ransac_threshold_px, t_prefix);
  t.ransac_confidence = readParam(tr, "ransac_confidence", t.ransac_confidence, t_prefix);
  t.homography_min_ratio = readParam(tr, "homography_min_ratio", t.homography_min_ratio, t_prefix);
  t.border_px = readParam(tr, "border_px", t.border_px, t_prefix);
  return o;
}

}  // namespace vilog::camera
