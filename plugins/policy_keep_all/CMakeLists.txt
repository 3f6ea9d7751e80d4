# keep_all: the policy that culls nothing (the baseline of the culling experiments).
vilog_add_plugin(vilog_plugin_keep_all
  SOURCES keep_all_policy.cpp plugin.cpp)
