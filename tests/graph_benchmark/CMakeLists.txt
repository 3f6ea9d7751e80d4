# Google Benchmark of one window solve through the production graph manager (not a ctest):
# build target graph_benchmark, run bin/graph_benchmark --benchmark_repetitions=5. It drives the
# plugins of configs/sim/urban_ig.yaml (sim source, imu, gnss, chi2) from the build tree.
find_package(benchmark QUIET)
if(benchmark_FOUND AND VILOG_BUILD_BENCHMARKS)
  add_executable(graph_benchmark graph_benchmark.cpp)
  target_link_libraries(graph_benchmark PRIVATE vilog_kernel benchmark::benchmark
                        vilog_compile_options)
  target_compile_definitions(graph_benchmark PRIVATE ${VILOG_TEST_DEFINITIONS})
  add_dependencies(graph_benchmark vilog_plugin_sim vilog_plugin_imu vilog_plugin_gnss
                   vilog_plugin_chi2)
  # The calibration observability of one synthetic window (features eliminated sparsely).
  add_executable(observability_benchmark observability_benchmark.cpp)
  target_link_libraries(observability_benchmark PRIVATE vilog_kernel benchmark::benchmark
                        vilog_compile_options)
endif()
