// The parameter schema of the `sim` source (its defaults come from the setup structs).
#include <sstream>

#include "fault_setup.h"
#include "sim_source.h"
#include "yaml_read.h"

namespace vilog::sim {
namespace {

ParamSpec intervals(const std::string& name, const std::string& doc) {
  return ParamSpec::list(name, doc + " ([[t0_s, t1_s], ...], s since the start, true time)",
                         ParamSpec::vector("interval", 2, "[t0_s, t1_s]"))
      .withDefault("[]");
}

}  // namespace

ParamSchema SimSource::parameters() const {
  const ImuSetup imu;
  const CameraSetup cam;
  const LidarSetup lidar;
  const GnssSetup gnss;
  const GeodeticOrigin origin;
  return {
      ParamSpec::string("scenario", "urban (city blocks, ground vehicle), mav (micro air vehicle), file")
          .withDefault("urban")
          .oneOf({"urban", "mav", "file"}),
      ParamSpec::string("trajectory_file", "recorded trajectory for scenario file (relative to the config)")
          .withDefault("\"\""),
      ParamSpec::string("trajectory_format", "format of trajectory_file").withDefault("tum").oneOf({"tum", "euroc", "urbannav"}),
      ParamSpec::real("duration_s", "seconds of data; 0 = the scenario's own (urban 1200, mav 150, file: all)")
          .withDefault("0")
          .range(0, 1e6)
          .unit("s"),
      ParamSpec::integer("seed", "seed of every random stream").withDefault("1").range(0, 9.0e15),
      ParamSpec::real("speed_scale", "urban: factor on the street00 speed profile").withDefault("1").greaterThan(0),
      ParamSpec::string("speed_profile", "urban: 't_s speed_mps' file; empty = built-in street00 (10 Hz)")
          .withDefault("\"\""),
      ParamSpec::real("start_time_s", "stamp of the scenario start (IMU clock)").withDefault("1700000000").unit("s"),
      ParamSpec::real("start_s",
                      "skip the scenario's first seconds: no measurement or ground truth stamped before "
                      "start_time_s + start_s (the data is the same as without it from there on); duration_s "
                      "stays the scenario's length, so the data covers [start_s, duration_s]")
          .withDefault("0")
          .range(0, 1e6)
          .unit("s"),
      ParamSpec::boolean("noise", "false turns off every noise, bias and outlier (for tests)").withDefault("true"),
      ParamSpec::real("start_heading_deg",
                      "urban, mav: the body's forward axis at the start, from east towards north; world and "
                      "trajectory turn together about the start position (file: the recorded heading)")
          .withDefault(numberText(kDefaultStartHeadingDeg))
          .range(-360, 360)
          .unit("deg"),
      ParamSpec::map("mav", "the mav scenario's options",
                     {ParamSpec::real("attitude_sweep_deg",
                                      "roll and pitch sweeps while flying, ± this (e.g. 20: every extrinsic axis "
                                      "excited); 0 = off, the attitude follows the thrust (<= 6 deg)")
                          .withDefault("0")
                          .range(0, 30)
                          .unit("deg")}),
      ParamSpec::map("origin", "geodetic origin of the ENU world frame",
                     {ParamSpec::real("lat_deg", "latitude").withDefault(numberText(origin.lat_deg)).range(-90, 90).unit("deg"),
                      ParamSpec::real("lon_deg", "longitude").withDefault(numberText(origin.lon_deg)).range(-180, 180).unit("deg"),
                      ParamSpec::real("h_m", "ellipsoidal height").withDefault(numberText(origin.h_m)).unit("m")}),
      ParamSpec::dict(
          "truth",
          "the truth of each sensor (by sensor name): what is simulated, never the estimator's "
          "sensors.<name> guesses; a key a sensor of that kind has not is an error",
          ParamSpec::map("sensor", "true calibration, rate and intrinsics",
                         {ParamSpec::real("rate_hz", "every kind: rate (defaults: imu " + numberText(imu.rate_hz) + ", camera " +
                                                         numberText(cam.rate_hz) + ", lidar " + numberText(lidar.rate_hz) + ", gnss " +
                                                         numberText(gnss.rate_hz) + ")")
                              .greaterThan(0)
                              .unit("Hz"),
                          ParamSpec::map("intrinsics", "camera: pinhole + radial-tangential (default the i2Nav-Robot left camera)",
                                         {ParamSpec::real("fx", "").greaterThan(0).required().unit("px"),
                                          ParamSpec::real("fy", "").greaterThan(0).required().unit("px"),
                                          ParamSpec::real("cx", "").required().unit("px"),
                                          ParamSpec::real("cy", "").required().unit("px"),
                                          ParamSpec::integer("width", "").range(1, 100000).required().unit("px"),
                                          ParamSpec::integer("height", "").range(1, 100000).required().unit("px"),
                                          ParamSpec::vector("distortion", -1, "k1, k2, p1, p2[, k3]").required()})
                              .nullable(),
                          ParamSpec::any("T_b_c", "camera to body: {p, q: [x,y,z,w]} or {matrix}"),
                          ParamSpec::any("T_b_l", "LiDAR to body: {p, q: [x,y,z,w]} or {matrix}"),
                          ParamSpec::real("dt_s", "camera, lidar, gnss: time offset, t_true = t_stamp + dt_s").unit("s"),
                          ParamSpec::string("output", "camera: features or images, this camera's own (default: source.camera.output)")
                              .oneOf({"features", "images"}),
                          ParamSpec::vector("lever_arm", 3, "gnss: antenna in b").unit("m")}))
          .withDefault("{}"),
      ParamSpec::map(
          "imu", "IMU model (ADIS16465 datasheet defaults; rate: source.truth.<name>)",
          {ParamSpec::real("gyro_noise_density", "").withDefault(numberText(imu.gyro_noise_density)).range(0, 1).unit("rad/s/sqrt(Hz)"),
           ParamSpec::real("accel_noise_density", "").withDefault(numberText(imu.accel_noise_density)).range(0, 10).unit("m/s^2/sqrt(Hz)"),
           ParamSpec::real("gyro_bias_rw", "").withDefault(numberText(imu.gyro_bias_rw)).range(0, 1).unit("rad/s^2/sqrt(Hz)"),
           ParamSpec::real("accel_bias_rw", "").withDefault(numberText(imu.accel_bias_rw)).range(0, 1).unit("m/s^3/sqrt(Hz)"),
           ParamSpec::real("gyro_bias_sigma", "turn-on bias σ").withDefault(numberText(imu.gyro_bias_sigma)).range(0, 1).unit("rad/s"),
           ParamSpec::real("accel_bias_sigma", "turn-on bias σ").withDefault(numberText(imu.accel_bias_sigma)).range(0, 10).unit("m/s^2"),
           intervals("loss", "no IMU samples")}),
      ParamSpec::map(
          "camera", "camera and tracker model (rate, intrinsics: source.truth.<name>)",
          {ParamSpec::real("pixel_noise_px", "σ per axis").withDefault(numberText(cam.pixel_noise_px)).range(0, 100).unit("px"),
           ParamSpec::real("min_range_m", "").withDefault(numberText(cam.min_range_m)).range(0, 1e3).unit("m"),
           ParamSpec::real("max_range_m", "").withDefault(numberText(cam.max_range_m)).greaterThan(0).unit("m"),
           ParamSpec::integer("max_features", "features a frame at most").withDefault(std::to_string(cam.max_features)).range(1, 100000),
           ParamSpec::real("mean_track_length", "mean KLT track length").withDefault(numberText(cam.mean_track_length)).range(1, 1e6).unit("frames"),
           ParamSpec::real("min_distance_px", "between detections").withDefault(numberText(cam.min_distance_px)).range(0, 1e4).unit("px"),
           intervals("darkness", "frames without features (images: dark, noisy frames)"), intervals("loss", "no frames"),
           ParamSpec::string("output", "features: a KLT tracker's feature frames; images: 8-bit grayscale frames "
                                       "ray-cast from the textured world (truth beside the data: <camera>_image_truth.csv)")
               .withDefault("features")
               .oneOf({"features", "images"}),
           ParamSpec::real("exposure_noise", "images: σ of the Gaussian intensity noise")
               .withDefault(numberText(cam.exposure_noise))
               .range(0, 100)
               .unit("grey levels"),
           ParamSpec::integer("render_threads", "images: threads a frame is rendered with (same image for any)")
               .withDefault(std::to_string(cam.render_threads))
               .range(1, 64),
           ParamSpec::integer("supersampling", "images: n x n rays a pixel inside a landmark's corner patch")
               .withDefault(std::to_string(cam.supersampling))
               .range(1, 16)}),
      ParamSpec::map(
          "lidar", "spinning LiDAR model (rate: source.truth.<name>)",
          {ParamSpec::integer("beams", "rings").withDefault(std::to_string(lidar.beams)).range(1, 256),
           ParamSpec::integer("columns", "firings a revolution").withDefault(std::to_string(lidar.columns)).range(1, 65536),
           ParamSpec::real("fov_up_deg", "").withDefault(numberText(lidar.fov_up_deg)).range(-90, 90).unit("deg"),
           ParamSpec::real("fov_down_deg", "").withDefault(numberText(lidar.fov_down_deg)).range(-90, 90).unit("deg"),
           ParamSpec::real("min_range_m", "").withDefault(numberText(lidar.min_range_m)).range(0, 1e3).unit("m"),
           ParamSpec::real("max_range_m", "").withDefault(numberText(lidar.max_range_m)).greaterThan(0).unit("m"),
           ParamSpec::real("range_noise_m", "σ").withDefault(numberText(lidar.range_noise_m)).range(0, 10).unit("m"),
           intervals("loss", "no sweeps")}),
      ParamSpec::map(
          "gnss", "GNSS receiver model (rate: source.truth.<name>)",
          {ParamSpec::real("phase_s", "fix time after each whole period").withDefault(numberText(gnss.phase_s)).range(0, 100).unit("s"),
           ParamSpec::real("sigma_en_m", "σ east, north").withDefault(numberText(gnss.sigma_en_m)).greaterThan(0).unit("m"),
           ParamSpec::real("sigma_u_m", "σ up").withDefault(numberText(gnss.sigma_u_m)).greaterThan(0).unit("m"),
           ParamSpec::real("outlier_rate", "share of multipath outliers").withDefault(numberText(gnss.outlier_rate)).range(0, 1),
           ParamSpec::real("outlier_min_m", "").withDefault(numberText(gnss.outlier_min_m)).range(0, 1e4).unit("m"),
           ParamSpec::real("outlier_max_m", "").withDefault(numberText(gnss.outlier_max_m)).range(0, 1e4).unit("m"),
           intervals("outages", "no fixes (signal blocked)"), intervals("loss", "no fixes (modality loss)"),
           ParamSpec::string("noise_frame", "horizontal noise and outlier directions drawn in enu, or in the route's "
                                            "frame (turned with start_heading_deg: the same draws relative to the route "
                                            "at every heading, for comparing headings)")
               .withDefault("enu")
               .oneOf({"enu", "route"})}),
      // Issue #10 (faults, corridor): camera and LiDAR faults (fault_setup.cpp), the corridor.
      faultParameters(),
      ParamSpec::boolean("corridor", "urban: a straight 600 m corridor on the route, walls only, nothing else within "
                                     "100 m (LiDAR degeneracy; opt-in: the default world stays as it is)")
          .withDefault("false"),
  };
}

std::string SimSource::exampleParameters() const { return "{scenario: urban, duration_s: 5, seed: 3}"; }

}  // namespace vilog::sim
