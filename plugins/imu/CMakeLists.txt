# imu: pre-integration factors (eq. 4-5), initialisation, the ImuPropagation service.
# Everything but the registration is one object library, compiled once with the plugin's flags:
# the plugin links it, and so do the tests (tests/imu, tests/marginalization).
set(VILOG_IMU_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/imu_buffer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/imu_factor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/imu_plugin.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/imu_propagator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/motion_onset.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/preintegration.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/static_initializer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/zero_rotation_factor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/zero_velocity_factor.cpp)
vilog_add_plugin_objects(vilog_plugin_imu_objects
  SOURCES ${VILOG_IMU_SOURCES}
  LIBRARIES yaml-cpp Eigen3::Eigen)
target_include_directories(vilog_plugin_imu_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

vilog_add_plugin(vilog_plugin_imu SOURCES plugin.cpp OBJECTS vilog_plugin_imu_objects)
