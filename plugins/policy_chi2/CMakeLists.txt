# chi2: the residual-consistency culling policy (D > chi2(confidence, dim), frame rule for V/L).
# Boost.Math is header-only. The class is an object library, linked by the plugin and tests/policies.
vilog_add_plugin_objects(vilog_plugin_chi2_objects
  SOURCES chi2_policy.cpp
  LIBRARIES Boost::headers)
target_include_directories(vilog_plugin_chi2_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vilog_add_plugin(vilog_plugin_chi2 SOURCES plugin.cpp OBJECTS vilog_plugin_chi2_objects)
