# imu: pre-integration factors (eq. 4-5), initialisation, the ImuPropagation service.
# Everything but the registration is listed once, shared with tests/imu.
set(VILOG_IMU_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/imu_buffer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/imu_factor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/imu_plugin.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/imu_propagator.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/motion_onset.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/preintegration.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/static_initializer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/zero_rotation_factor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/zero_velocity_factor.cpp
  CACHE INTERNAL "sources of the imu sensor plugin (without its registration)")

vilog_add_plugin(vilog_plugin_imu
  SOURCES ${VILOG_IMU_SOURCES} plugin.cpp
  LIBRARIES yaml-cpp Eigen3::Eigen)
