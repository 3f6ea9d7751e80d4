# The gnss plugin: its classes linked in from the plugin's own object library
# (vilog_plugin_gnss_objects, not the plugin's registration), with the conformance kit for the
# factor and parameter checks, and fakes of the graph in the tests.
vilog_add_test(test_gnss
  SOURCES
    enu_converter_test.cpp
    gnss_factor_test.cpp
    heading_alignment_test.cpp
    gnss_plugin_test.cpp
    gnss_sim_data_test.cpp
  LIBRARIES vilog_plugin_gnss_objects vilog_conformance)
target_include_directories(test_gnss PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(test_gnss vilog_plugin_gnss)
# gnss_sim_data_test runs `vilog sim`, which loads the sim source plugin.
if(TARGET vilog_plugin_sim)
  add_dependencies(test_gnss vilog_plugin_sim)
endif()
