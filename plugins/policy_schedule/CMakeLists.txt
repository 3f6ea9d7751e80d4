# schedule: disables given modalities over given time intervals (loss-and-recovery experiments).
vilog_add_plugin(vilog_plugin_schedule
  SOURCES schedule_policy.cpp plugin.cpp)
