// The one registration of this library: the descriptor record and the factory.
#include "imu_plugin.h"
#include "vilog/register_plugin.h"

VILOG_REGISTER_PLUGIN(vilog::imu::ImuPlugin, "imu", "1.0.0",
                      "IMU pre-integration factors, static-start initialisation, propagation service")
