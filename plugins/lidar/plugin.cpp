// The one registration of this library: the descriptor record and the factory.
#include "lidar_plugin.h"
#include "vilog/register_plugin.h"

VILOG_REGISTER_PLUGIN(vilog::lidar::LidarPlugin, "lidar", "0.1.0",
                      "LiDAR point-to-plane factors between keyframes: de-skew, plane points, "
                      "online LiDAR-IMU extrinsic and time offset")
