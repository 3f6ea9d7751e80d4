# camera: the visual estimation plugin (issue 12) over feature frames (tracks with ids, distorted
# pixels, pixel velocities): inverse-depth features, reprojection factors with per-keyframe time
# offsets, the camera-IMU extrinsic online. No OpenCV: tracking on images is a later issue.
include(${CMAKE_CURRENT_SOURCE_DIR}/factor.cmake)
vilog_add_plugin_objects(vilog_plugin_camera_objects
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/camera_options.cpp ${CMAKE_CURRENT_SOURCE_DIR}/camera_plugin.cpp
  LIBRARIES vilog_camera_factor yaml-cpp Eigen3::Eigen)
target_include_directories(vilog_plugin_camera_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vilog_add_plugin(vilog_plugin_camera SOURCES plugin.cpp
  OBJECTS vilog_plugin_camera_objects vilog_camera_factor)
