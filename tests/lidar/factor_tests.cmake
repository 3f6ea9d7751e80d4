# Tests of the PCL-free LiDAR pieces (plugins/lidar/factor.cmake): the factor against
# synthetic geometry and the conformance kit; the correspondence book alone and in the graph
# with the chi2 policy; the de-skew against the simulator's truth on `mav` (its classes linked
# from vilog_plugin_sim_objects) and through the IMU plugin's propagation
# (vilog_plugin_imu_objects).
vilog_add_test(test_lidar_factor
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/lidar_factor_test.cpp
          ${CMAKE_CURRENT_LIST_DIR}/lidar_factor_correspondences_test.cpp
  LIBRARIES vilog_lidar_factor vilog_conformance vilog_plugin_chi2_objects)
# The correspondence test runs the kernel's graph manager with the chi2 policy (its test doubles
# in tests/graph, the policy's header under plugins/).
target_include_directories(test_lidar_factor PRIVATE ${PROJECT_SOURCE_DIR}/tests/graph
                           ${PROJECT_SOURCE_DIR}/plugins)
vilog_add_test(test_lidar_deskew
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/deskew_test.cpp
  LIBRARIES vilog_lidar_factor vilog_plugin_sim_objects vilog_plugin_imu_objects)
# The plugin's depth service (lidar_depth_provider) on simulated urban sweeps made as the plugin
# makes its keyframe maps (the de-skew, the voxel filter; the simulator's classes for the sweeps
# and the truth), and through the plugin itself (it offers the service).
vilog_add_test(test_lidar_depth
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/depth_provider_test.cpp
  LIBRARIES vilog_plugin_lidar_objects vilog_lidar_frontend vilog_lidar_factor vilog_plugin_sim_objects)
