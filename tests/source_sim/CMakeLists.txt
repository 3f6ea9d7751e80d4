# Tests of the `sim` source: its classes linked in from the plugin's own object library
# (vilog_plugin_sim_objects, not the plugin's registration), plus the stream serialisation the
# determinism test compares.
add_library(vilog_sim_stream_bytes STATIC stream_bytes.cpp)
target_include_directories(vilog_sim_stream_bytes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vilog_sim_stream_bytes PUBLIC vilog_sdk PRIVATE vilog_compile_options)

add_executable(sim_stream_dump sim_stream_dump.cpp)
target_link_libraries(sim_stream_dump PRIVATE vilog_plugin_sim_objects vilog_sim_stream_bytes
                      vilog_compile_options)

vilog_add_test(test_source_sim
  SOURCES source_sim_test.cpp sim_faults_test.cpp
  LIBRARIES vilog_plugin_sim_objects vilog_sim_stream_bytes)
target_compile_definitions(test_source_sim PRIVATE SIM_STREAM_DUMP="$<TARGET_FILE:sim_stream_dump>")
add_dependencies(test_source_sim sim_stream_dump)

# The image mode, checked by OpenCV's corner detector (only this test includes OpenCV).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
vilog_add_test(test_sim_images
  SOURCES sim_images_test.cpp
  LIBRARIES vilog_plugin_sim_objects opencv_core opencv_imgproc)
target_include_directories(test_sim_images PRIVATE ${OpenCV_INCLUDE_DIRS})

find_package(benchmark QUIET)
if(benchmark_FOUND AND VILOG_BUILD_BENCHMARKS)
  add_executable(sim_benchmark sim_benchmark.cpp)
  target_link_libraries(sim_benchmark PRIVATE vilog_plugin_sim_objects vilog_sim_stream_bytes
                        benchmark::benchmark vilog_compile_options)
endif()
