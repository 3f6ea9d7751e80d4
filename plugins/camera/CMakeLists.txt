# camera: the visual estimation plugin (issue 12) over feature frames (tracks with ids, distorted
# pixels, pixel velocities): inverse-depth features, reprojection factors with per-keyframe time
# offsets, the camera-IMU extrinsic online; and its front end (issue 13), the KLT tracker that
# turns images into those feature frames.
include(${CMAKE_CURRENT_SOURCE_DIR}/factor.cmake)

# The tracker (feature_tracker.cpp) is the only file that includes OpenCV; its header does not,
# so neither the plugin's other files nor the tests that only use the estimator pieces see it.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc video calib3d)
vilog_add_plugin_objects(vilog_camera_tracker
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/feature_tracker.cpp
  LIBRARIES vilog_camera_factor Eigen3::Eigen)
target_include_directories(vilog_camera_tracker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(vilog_camera_tracker SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(vilog_camera_tracker PUBLIC opencv_core opencv_imgproc opencv_video opencv_calib3d)

vilog_add_plugin_objects(vilog_plugin_camera_objects
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/camera_options.cpp ${CMAKE_CURRENT_SOURCE_DIR}/camera_plugin.cpp
  LIBRARIES vilog_camera_factor vilog_camera_tracker yaml-cpp Eigen3::Eigen)
target_include_directories(vilog_plugin_camera_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vilog_add_plugin(vilog_plugin_camera SOURCES plugin.cpp
  OBJECTS vilog_plugin_camera_objects vilog_camera_tracker vilog_camera_factor)
