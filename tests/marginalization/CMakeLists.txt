# Marginalisation through the production graph manager on a nonlinear IMU + GNSS problem: the
# imu and gnss plugins' classes linked in from their object libraries, the imu tests' helpers
# (tests/imu/imu_test_util.h) and the graph tests' fakes (tests/graph/graph_test_util.h).
vilog_add_test(test_marginalization
  SOURCES nonlinear_marginalization_test.cpp
  LIBRARIES vilog_plugin_imu_objects vilog_plugin_gnss_objects)
target_include_directories(test_marginalization PRIVATE ${PROJECT_SOURCE_DIR}/tests/imu
                           ${PROJECT_SOURCE_DIR}/tests/graph)
