// The one registration of this library: the descriptor record and the factory.
#include "chi2_policy.h"
#include "vilog/register_plugin.h"

VILOG_REGISTER_PLUGIN(vilog::policies::ChiSquarePolicy, "chi2", "1.0.0",
                      "chi-square residual consistency culling: per factor, whole frames of V/L")
