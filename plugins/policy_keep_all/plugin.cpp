// The one registration of this library: the descriptor record and the factory.
#include "keep_all_policy.h"
#include "vilog/register_plugin.h"

VILOG_REGISTER_PLUGIN(vilog::policies::KeepAllPolicy, "keep_all", "1.0.0",
                      "culls nothing: every factor stays, no modality is degraded")
