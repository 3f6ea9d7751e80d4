# Tests of the `imu` sensor plugin: its sources compiled in (not the registration), the
# conformance kit's factor and parameter checks, the kernel's state registry.
set(IMU_DIR ${PROJECT_SOURCE_DIR}/plugins/imu)

add_library(vilog_imu_testlib STATIC ${VILOG_IMU_SOURCES})
target_include_directories(vilog_imu_testlib PUBLIC ${IMU_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vilog_imu_testlib PUBLIC vilog_sdk yaml-cpp Eigen3::Eigen vilog_compile_options)

vilog_add_test(test_imu
  SOURCES preintegration_test.cpp imu_factor_test.cpp euroc_test.cpp imu_plugin_test.cpp
          zero_velocity_test.cpp imu_propagator_test.cpp
  LIBRARIES vilog_imu_testlib vilog_conformance)

# Google Benchmark of the pre-integration (not a ctest): build target imu_benchmark.
find_package(benchmark QUIET)
if(benchmark_FOUND AND VILOG_BUILD_BENCHMARKS)
  add_executable(imu_benchmark imu_benchmark.cpp)
  target_link_libraries(imu_benchmark PRIVATE vilog_imu_testlib benchmark::benchmark)
endif()
