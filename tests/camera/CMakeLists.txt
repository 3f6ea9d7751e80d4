# Tests of the camera plugin's pieces (plugins/camera): the pinhole-radtan model, the
# reprojection factor (eq. 6–8) against synthetic geometry and the conformance kit's factor
# checks, the offsets' random walk, the triangulation (with the wrong rays left out), the
# equidistant lens model, the LiDAR depth prior and its ray conversion, the whitening for the
# anchor's pixel noise.
vilog_add_test(test_camera_factor
  SOURCES reprojection_factor_test.cpp camera_intrinsics_test.cpp camera_equidistant_test.cpp
          triangulation_test.cpp depth_prior_factor_test.cpp anchor_noise_test.cpp
  LIBRARIES vilog_camera_factor vilog_conformance)

# The front end (plugins/camera/feature_tracker.*, OpenCV): the graf sequence of
# ../shared/data/images (tracks against the true homographies, injected outliers against the
# forward-backward check and the homography RANSAC), two planes in depth (F-RANSAC), ids,
# the basketball pair against a dense flow (FB), velocities, the spreading, bad images;
# the lens models against OpenCV's; the plugin's image input.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d video)
vilog_add_test(test_camera_tracker
  SOURCES feature_tracker_test.cpp feature_tracker_two_planes_test.cpp feature_tracker_basketball_test.cpp
          lens_models_opencv_test.cpp
          camera_image_input_test.cpp graf_sequence.cpp
  LIBRARIES vilog_plugin_camera_objects vilog_camera_tracker vilog_camera_factor opencv_imgcodecs)
target_include_directories(test_camera_tracker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(test_camera_tracker SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# Google Benchmark of the tracker per frame on the warped graf and on rendered frames (not a ctest): build target camera_tracker_benchmark,
# run bin/camera_tracker_benchmark --benchmark_repetitions=5.
find_package(benchmark QUIET)
if(benchmark_FOUND AND VILOG_BUILD_BENCHMARKS)
  add_executable(camera_tracker_benchmark tracker_benchmark.cpp graf_sequence.cpp rendered_sequence.cpp)
  target_include_directories(camera_tracker_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(camera_tracker_benchmark SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(camera_tracker_benchmark PRIVATE vilog_camera_tracker vilog_camera_factor opencv_imgcodecs
                        vilog_plugin_sim_objects
                        benchmark::benchmark vilog_compile_options)
  target_compile_definitions(camera_tracker_benchmark PRIVATE ${VILOG_TEST_DEFINITIONS})
endif()

# The tracker on the simulator's rendered frames (mav in flight, EuRoC cam0's intrinsics),
# scored against the truth file the simulator writes beside them: the sim source's classes
# linked in from its object library, as test_sim_images does.
vilog_add_test(test_camera_rendered
  SOURCES feature_tracker_rendered_test.cpp rendered_sequence.cpp
  LIBRARIES vilog_plugin_sim_objects vilog_camera_tracker vilog_camera_factor)
target_include_directories(test_camera_rendered PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(test_camera_rendered SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
