# The camera estimator pieces: the lens models (pinhole-radtan, pinhole-equidistant, the
# CameraModel over both), the reprojection factor with the time
# offset compensation (eq. 6–8) and its whitening for the anchor's noise, the offsets' random walk, the triangulation and the LiDAR depth
# prior (depth_prior_factor.*). One object
# library, compiled with the plugin's flags, linked by the plugin and by tests/camera.
vilog_add_plugin_objects(vilog_camera_factor
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/camera_intrinsics.cpp
    ${CMAKE_CURRENT_LIST_DIR}/camera_equidistant.cpp
    ${CMAKE_CURRENT_LIST_DIR}/camera_model.cpp
    ${CMAKE_CURRENT_LIST_DIR}/reprojection_factor.cpp
    ${CMAKE_CURRENT_LIST_DIR}/anchor_noise.cpp
    ${CMAKE_CURRENT_LIST_DIR}/offset_random_walk.cpp
    ${CMAKE_CURRENT_LIST_DIR}/triangulation.cpp
    ${CMAKE_CURRENT_LIST_DIR}/depth_prior_factor.cpp
  LIBRARIES Eigen3::Eigen)
target_include_directories(vilog_camera_factor PUBLIC ${CMAKE_CURRENT_LIST_DIR})
