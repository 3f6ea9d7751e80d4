# The LiDAR estimator pieces without PCL: the sweep de-skew (eq. 9–10), the frame-to-frame
# point-to-plane factor with time-offset compensation (eq. 11–13) and the correspondence
# bookkeeping across windows. One object library, compiled
# with the plugin's flags, linked by the plugin and by tests/lidar.
vilog_add_plugin_objects(vilog_lidar_factor
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/sweep_deskew.cpp
    ${CMAKE_CURRENT_LIST_DIR}/lidar_factor.cpp
    ${CMAKE_CURRENT_LIST_DIR}/correspondence_book.cpp
  LIBRARIES Eigen3::Eigen)
target_include_directories(vilog_lidar_factor PUBLIC ${CMAKE_CURRENT_LIST_DIR})
