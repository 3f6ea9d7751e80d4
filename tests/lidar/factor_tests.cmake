# Tests of the PCL-free LiDAR pieces (plugins/lidar/factor.cmake): the factor against
# synthetic geometry and the conformance kit; the de-skew against the simulator's truth on
# `mav` (its classes linked from vilog_plugin_sim_objects) and through the IMU plugin's
# propagation (vilog_plugin_imu_objects).
vilog_add_test(test_lidar_factor
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/lidar_factor_test.cpp
  LIBRARIES vilog_lidar_factor vilog_conformance)
vilog_add_test(test_lidar_deskew
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/deskew_test.cpp
  LIBRARIES vilog_lidar_factor vilog_plugin_sim_objects vilog_plugin_imu_objects)
