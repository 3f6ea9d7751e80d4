# lidar: the LiDAR front end (issue 11): rings from elevation for data without them, voxel
# down-sampling, plane points by local PCA, plane association against another frame's cloud, a
# pose-only point-to-plane registration (Ceres, analytic Jacobian) for the real-data tests, and
# a ray's depth off a map (ray_depth, behind the plugin's depth_provider service).
#
# PCL's kdtree component is found for its k-d tree library, FLANN, which point_index.cpp uses
# directly (one query at a time: pcl::KdTreeFLANN's search opens an OpenMP region per call); its
# headers stay out of every header here. These two components need neither VTK nor MPI.
find_package(PCL 1.10 REQUIRED COMPONENTS common kdtree)
# Threads for the per-sweep and per-window loops over independent points and frame pairs
# (parallel_chunks.h: results joined in a fixed order).
find_package(Threads REQUIRED)

set(VILOG_LIDAR_FRONTEND_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/scan_files.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/point_index.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ring_from_elevation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ring_from_scan_order.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/voxel_filter.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/local_plane.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ray_depth.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plane_points.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/plane_association.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/point_to_plane_residual.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/point_to_plane_registration.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/front_end.cpp)
# The classes, compiled once with a plugin's flags: linked by the plugin (when it exists) and by
# the tests and benchmarks (tests/lidar).
vilog_add_plugin_objects(vilog_lidar_frontend
  SOURCES ${VILOG_LIDAR_FRONTEND_SOURCES}
  LIBRARIES Eigen3::Eigen Ceres::ceres Threads::Threads)
target_include_directories(vilog_lidar_frontend PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# PCL (FLANN) only where it is used: point_index.cpp includes it; its libraries reach whoever
# links the objects (PUBLIC), its include folders and definitions stay private.
target_include_directories(vilog_lidar_frontend SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(vilog_lidar_frontend PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(vilog_lidar_frontend PUBLIC ${PCL_LIBRARIES})

# The PCL-free estimator pieces (de-skew, factor, correspondence book): vilog_lidar_factor.
include(${CMAKE_CURRENT_SOURCE_DIR}/factor.cmake)
# The sensor plugin itself: options and the SensorPlugin over the front end and the factor.
vilog_add_plugin_objects(vilog_plugin_lidar_objects
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/lidar_options.cpp ${CMAKE_CURRENT_SOURCE_DIR}/lidar_plugin.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/lidar_depth_provider.cpp
  LIBRARIES vilog_lidar_frontend vilog_lidar_factor yaml-cpp Eigen3::Eigen Threads::Threads)
target_include_directories(vilog_plugin_lidar_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vilog_add_plugin(vilog_plugin_lidar SOURCES plugin.cpp
  OBJECTS vilog_plugin_lidar_objects vilog_lidar_frontend vilog_lidar_factor)
