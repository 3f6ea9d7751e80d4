// The one registration of this library: the descriptor record and the factory.
#include "camera_plugin.h"
#include "vilog/register_plugin.h"

VILOG_REGISTER_PLUGIN(vilog::camera::CameraPlugin, "camera", "0.1.0",
                      "Visual reprojection factors on inverse-depth features from feature frames: "
                      "online camera-IMU extrinsic and per-keyframe time offsets")
