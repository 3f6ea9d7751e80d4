# Tests of the LiDAR front end (plugins/lidar, the vilog_lidar_frontend objects): rings from
# elevation, voxel filter, the k-d tree, plane points (on any number of threads), the chunked
# parallel loop, plane association, the point-to-plane residual and the registration, a ray's
# depth off a map, on synthetic scenes and on the real scans of ../shared/data/lidar.
vilog_add_test(test_lidar
  SOURCES ring_from_elevation_test.cpp voxel_filter_test.cpp point_index_test.cpp plane_points_test.cpp
          plane_association_test.cpp point_to_plane_residual_test.cpp
          point_to_plane_registration_test.cpp scan_files_test.cpp ray_depth_test.cpp
          parallel_chunks_test.cpp
  LIBRARIES vilog_lidar_frontend)
target_include_directories(test_lidar PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Google Benchmark of the front end per sweep (not a ctest): build target lidar_benchmark, run
# bin/lidar_benchmark --benchmark_repetitions=5.
find_package(benchmark QUIET)
if(benchmark_FOUND AND VILOG_BUILD_BENCHMARKS)
  add_executable(lidar_benchmark lidar_benchmark.cpp)
  target_include_directories(lidar_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(lidar_benchmark PRIVATE vilog_lidar_frontend benchmark::benchmark vilog_compile_options)
  target_compile_definitions(lidar_benchmark PRIVATE ${VILOG_TEST_DEFINITIONS})
endif()

# The PCL-free pieces: test_lidar_factor, test_lidar_deskew.
include(${CMAKE_CURRENT_SOURCE_DIR}/factor_tests.cmake)

# The depth service in a run of `vilog`: a test sensor plugin asks it along a camera's rays. The
# plugin is built into this folder's binary dir (never into the real plugin folder, never
# installed) and loaded by plugin_paths.
set(lidar_test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins)
vilog_add_plugin(vilog_test_depth_probe SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/plugins/depth_probe.cpp
                 OUTPUT_DIRECTORY ${lidar_test_plugin_dir} NO_INSTALL)
vilog_add_test(test_lidar_depth_run SOURCES depth_service_run_test.cpp
  LIBRARIES vilog_plugin_sim_objects LABELS end_to_end)
target_compile_definitions(test_lidar_depth_run PRIVATE VILOG_LIDAR_TEST_PLUGIN_DIR="${lidar_test_plugin_dir}")
target_include_directories(test_lidar_depth_run PRIVATE ${PROJECT_SOURCE_DIR}/tests/end_to_end)
add_dependencies(test_lidar_depth_run vilog_test_depth_probe vilog_plugin_sim vilog_plugin_folder vilog_plugin_imu
                 vilog_plugin_lidar)
