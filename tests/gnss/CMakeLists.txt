# The gnss plugin: its classes compiled in directly (not the plugin's registration), with the
# conformance kit for the factor and parameter checks, and fakes of the graph in the tests.
set(VILOG_GNSS_PLUGIN_DIR ${PROJECT_SOURCE_DIR}/plugins/gnss)
vilog_add_test(test_gnss
  SOURCES
    enu_converter_test.cpp
    gnss_factor_test.cpp
    heading_alignment_test.cpp
    gnss_plugin_test.cpp
    gnss_sim_data_test.cpp
    ${VILOG_GNSS_SOURCES}
  LIBRARIES vilog_conformance vilog_sdk yaml-cpp Eigen3::Eigen ${GeographicLib_LIBRARIES})
target_include_directories(test_gnss PRIVATE ${VILOG_GNSS_PLUGIN_DIR} ${CMAKE_CURRENT_SOURCE_DIR}
                           ${GeographicLib_INCLUDE_DIRS})
add_dependencies(test_gnss vilog_plugin_gnss)
# gnss_sim_data_test runs `vilog sim`, which loads the sim source plugin.
if(TARGET vilog_plugin_sim)
  add_dependencies(test_gnss vilog_plugin_sim)
endif()
