# schedule: disables given modalities over given time intervals (loss-and-recovery experiments).
# The class is an object library, linked by the plugin and tests/policies.
vilog_add_plugin_objects(vilog_plugin_schedule_objects SOURCES schedule_policy.cpp)
target_include_directories(vilog_plugin_schedule_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vilog_add_plugin(vilog_plugin_schedule SOURCES plugin.cpp OBJECTS vilog_plugin_schedule_objects)
