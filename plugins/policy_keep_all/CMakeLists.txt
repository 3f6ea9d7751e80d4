# keep_all: the policy that culls nothing (the baseline of the culling experiments).
# The class is an object library, linked by the plugin and tests/policies.
vilog_add_plugin_objects(vilog_plugin_keep_all_objects SOURCES keep_all_policy.cpp)
target_include_directories(vilog_plugin_keep_all_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vilog_add_plugin(vilog_plugin_keep_all SOURCES plugin.cpp OBJECTS vilog_plugin_keep_all_objects)
