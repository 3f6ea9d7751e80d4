// The registration of the `sim` source plugin (the library's one exported factory).
#include "sim_source.h"
#include "vilog/register_plugin.h"

VILOG_REGISTER_PLUGIN(vilog::sim::SimSource, "sim", "1.0.0",
                      "simulated IMU, camera features, LiDAR and GNSS with known truth (urban, mav, file)")
