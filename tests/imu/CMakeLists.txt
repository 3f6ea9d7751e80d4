# Tests of the `imu` sensor plugin: its classes linked in from the plugin's own object library
# (vilog_plugin_imu_objects: the very objects the plugin ships, not a second compile), the
# conformance kit's factor and parameter checks, the kernel's state registry.
vilog_add_test(test_imu
  SOURCES preintegration_test.cpp imu_factor_test.cpp euroc_test.cpp imu_plugin_test.cpp
          zero_velocity_test.cpp imu_propagator_test.cpp
  LIBRARIES vilog_plugin_imu_objects vilog_conformance)
target_include_directories(test_imu PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Google Benchmark of the pre-integration (not a ctest): build target imu_benchmark.
find_package(benchmark QUIET)
if(benchmark_FOUND AND VILOG_BUILD_BENCHMARKS)
  add_executable(imu_benchmark imu_benchmark.cpp)
  target_include_directories(imu_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(imu_benchmark PRIVATE vilog_plugin_imu_objects benchmark::benchmark
                        vilog_compile_options)
endif()
