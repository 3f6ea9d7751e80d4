// CameraPlugin::consume with images: they go through the tracker into the feature-frame path;
// bad images throw InputError naming the sensor and the stamp; the tracker's options and the
// equidistant lens model are read from the plugin's parameters.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include "camera_plugin.h"
#include "graf_sequence.h"
#include "vilog/errors.h"
#include "vilog/parameters.h"

namespace vilog::camera {
namespace {

YAML::Node params(const std::string& extra) {
  const YAML::Node raw = YAML::Load(
      "{intrinsics: {fx: 600, fy: 600, cx: 400, cy: 320, width: 800, height: 640}, "
      "T_b_c: {p: [0, 0, 0], q: [0, 0, 0, 1]}" + extra + "}");
  return validateParameters(raw, cameraParameters(), "sensors.cam0");
}

TEST(CameraImageInput, ReadsTheTrackerOptionsAndTheLensModel) {
  const CameraOptions defaults = readCameraOptions(params(""), "sensors.cam0");
  EXPECT_EQ(defaults.intrinsics.model, DistortionModel::kRadtan);
  EXPECT_EQ(defaults.tracker.max_features, 150);
  const CameraOptions set = readCameraOptions(
      params(", tracker: {max_features: 90, min_distance_px: 12, fb_threshold_px: 0.8, "
             "ransac_threshold_px: 2, pyramid_levels: 4, window_px: 21}"),
      "sensors.cam0");
  EXPECT_EQ(set.tracker.max_features, 90);
  EXPECT_DOUBLE_EQ(set.tracker.min_distance_px, 12.0);
  EXPECT_DOUBLE_EQ(set.tracker.fb_threshold_px, 0.8);
  EXPECT_DOUBLE_EQ(set.tracker.ransac_threshold_px, 2.0);
  EXPECT_EQ(set.tracker.pyramid_levels, 4);
  EXPECT_EQ(set.tracker.window_px, 21);
  EXPECT_THROW(readCameraOptions(params(", tracker: {window_px: 14}"), "sensors.cam0"), ConfigError);

  const YAML::Node fisheye = validateParameters(
      YAML::Load("{intrinsics: {model: equidistant, fx: 190, fy: 190, cx: 256, cy: 256, width: 512, "
                 "height: 512, distortion: [0.0035, 0.0007, -0.002, 0.0002]}, T_b_c: {p: [0, 0, 0], q: [0, 0, 0, 1]}}"),
      cameraParameters(), "sensors.cam0");
  const CameraOptions f = readCameraOptions(fisheye, "sensors.cam0");
  EXPECT_EQ(f.intrinsics.model, DistortionModel::kEquidistant);
  EXPECT_DOUBLE_EQ(f.intrinsics.equidistant.k4, 0.0002);
  EXPECT_EQ(f.intrinsics.width(), 512);
  try {
    readCameraOptions(validateParameters(YAML::Load("{intrinsics: {model: equidistant, fx: 190, fy: 190, cx: 256, "
                                                    "cy: 256, width: 512, height: 512, distortion: [0, 0, 0, 0, 0]}, "
                                                    "T_b_c: {p: [0, 0, 0], q: [0, 0, 0, 1]}}"),
                                         cameraParameters(), "sensors.cam0"),
                      "sensors.cam0");
    ADD_FAILURE() << "5 coefficients accepted for equidistant";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.cam0.intrinsics.distortion"), std::string::npos) << e.what();
  }
}

TEST(CameraImageInput, ImagesAreTrackedAndBadOnesNameTheStamp) {
  CameraPlugin plugin;
  PluginContext context;
  context.instance = "cam0";
  context.config_path = "sensors.cam0";
  plugin.configure(params(""), context);
  const cv::Mat graf = testing::loadGray("graf1.png");
  // Without a graph the frames are only tracked and checked: consume must accept them.
  EXPECT_NO_THROW(plugin.consume(MeasurementData(testing::toImage(graf, fromSeconds(1.0)))));
  EXPECT_NO_THROW(plugin.consume(MeasurementData(testing::toImage(graf, fromSeconds(1.1)))));
  // An out-of-order image is dropped (a warning), as an out-of-order feature frame is.
  EXPECT_NO_THROW(plugin.consume(MeasurementData(testing::toImage(graf, fromSeconds(1.05)))));
  const Timestamp t = fromSeconds(3.5);
  Image small = testing::toImage(graf(cv::Rect(0, 0, 400, 320)).clone(), t);
  try {
    plugin.consume(MeasurementData(small));
    ADD_FAILURE() << "a 400×320 image accepted by an 800×640 camera";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cam0"), std::string::npos) << what;
    EXPECT_NE(what.find(formatSeconds(t)), std::string::npos) << what;
  }
  Image short_step = testing::toImage(graf, t);
  short_step.step = 799;
  EXPECT_THROW(plugin.consume(MeasurementData(short_step)), InputError);
  EXPECT_THROW(plugin.consume(MeasurementData(ImuSample{})), InputError);
}

}  // namespace
}  // namespace vilog::camera
