# Tests of the `sim` source: its sources compiled in (not the plugin's registration).
set(SIM_DIR ${PROJECT_SOURCE_DIR}/plugins/source_sim)

add_library(vilog_sim_testlib STATIC ${VILOG_SIM_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/stream_bytes.cpp)
target_include_directories(vilog_sim_testlib PUBLIC ${SIM_DIR} ${CMAKE_CURRENT_SOURCE_DIR} ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(vilog_sim_testlib PUBLIC vilog_sdk yaml-cpp Eigen3::Eigen ${GeographicLib_LIBRARIES}
                      vilog_compile_options)

add_executable(sim_stream_dump sim_stream_dump.cpp)
target_link_libraries(sim_stream_dump PRIVATE vilog_sim_testlib)

vilog_add_test(test_source_sim
  SOURCES source_sim_test.cpp
  LIBRARIES vilog_sim_testlib)
target_compile_definitions(test_source_sim PRIVATE SIM_STREAM_DUMP="$<TARGET_FILE:sim_stream_dump>")
add_dependencies(test_source_sim sim_stream_dump)

find_package(benchmark QUIET)
if(benchmark_FOUND AND VILOG_BUILD_BENCHMARKS)
  add_executable(sim_benchmark sim_benchmark.cpp)
  target_link_libraries(sim_benchmark PRIVATE vilog_sim_testlib benchmark::benchmark)
endif()
