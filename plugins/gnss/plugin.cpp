// The one registration of this library: the descriptor record and the factory.
#include "gnss_plugin.h"
#include "vilog/register_plugin.h"

VILOG_REGISTER_PLUGIN(vilog::gnss::GnssPlugin, "gnss", "1.0.0",
                      "GNSS position fixes: ENU conversion, lever-arm factor, heading alignment")
