// The one registration of this library: the descriptor record and the factory.
#include "max_share_policy.h"
#include "vilog/register_plugin.h"

VILOG_REGISTER_PLUGIN(my_plugin::MaxSharePolicy, "max_share", "0.1.0",
                      "example: removes the largest-residual share of the factors")
