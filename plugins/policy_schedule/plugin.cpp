// The one registration of this library: the descriptor record and the factory.
#include "schedule_policy.h"
#include "vilog/register_plugin.h"

VILOG_REGISTER_PLUGIN(vilog::policies::SchedulePolicy, "schedule", "1.0.0",
                      "disables given modalities over given time intervals (loss and recovery)")
