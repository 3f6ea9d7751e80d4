# gnss: GNSS position fixes → local ENU (GeographicLib), the lever-arm position factor (eq. 14),
# exact fix timing through requestNavState, and the one-time closed-form heading alignment.
set(VILOG_GNSS_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/enu_converter.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gnss_factor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/lever_arm_prior.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/heading_alignment.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gnss_plugin.cpp)
# The classes, compiled once with the plugin's flags: linked by the plugin and by the tests
# (tests/gnss, tests/marginalization).
vilog_add_plugin_objects(vilog_plugin_gnss_objects
  SOURCES ${VILOG_GNSS_SOURCES}
  LIBRARIES yaml-cpp Eigen3::Eigen ${GeographicLib_LIBRARIES})
target_include_directories(vilog_plugin_gnss_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${GeographicLib_INCLUDE_DIRS})
vilog_add_plugin(vilog_plugin_gnss SOURCES plugin.cpp OBJECTS vilog_plugin_gnss_objects)
# vilog_add_plugin() exports only the descriptor and the factory (a version script): that
# keeps this library unloadable although it links GeographicLib.
