# The `sim` source plugin. The street00 speed profile of configs/sim is compiled in, so the
# README's main command needs no file at run time.
set(VILOG_SIM_PROFILE ${PROJECT_SOURCE_DIR}/configs/sim/street00_speed_10hz.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${VILOG_SIM_PROFILE})
file(READ ${VILOG_SIM_PROFILE} VILOG_SPEED_PROFILE_TEXT)
configure_file(speed_profile_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/speed_profile_data.cpp @ONLY)

# Everything but the registration, the generated profile source included, is one object
# library compiled once with the plugin's flags: the plugin links it, and so does tests/source_sim.
set(VILOG_SIM_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/camera_generator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/camera_model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/corridor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fault_log.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fault_setup.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/file_scenario.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gnss_generator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/image_generator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/image_renderer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/imu_generator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/landmark_patches.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/lidar_generator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mav_scenario.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/moving_object.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/random_stream.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ray_caster.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sensor_setup.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim_parameters.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sim_source.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/speed_profile.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/speed_profile_data.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/trajectory.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/urban_scenario.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/world.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/world_builder.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/yaml_read.cpp)
vilog_add_plugin_objects(vilog_plugin_sim_objects
  SOURCES ${VILOG_SIM_SOURCES}
  LIBRARIES yaml-cpp Eigen3::Eigen Threads::Threads ${GeographicLib_LIBRARIES})
target_include_directories(vilog_plugin_sim_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${GeographicLib_INCLUDE_DIRS})

vilog_add_plugin(vilog_plugin_sim SOURCES plugin.cpp OBJECTS vilog_plugin_sim_objects)
