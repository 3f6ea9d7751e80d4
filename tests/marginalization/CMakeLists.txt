# Marginalisation through the production graph manager on a nonlinear IMU + GNSS problem: the
# imu plugin's classes (vilog_imu_testlib, tests/imu) and the gnss plugin's factor compiled in,
# the graph tests' fakes (tests/graph/graph_test_util.h) for the sensor.
vilog_add_test(test_marginalization
  SOURCES nonlinear_marginalization_test.cpp
          ${PROJECT_SOURCE_DIR}/plugins/gnss/gnss_factor.cpp
  LIBRARIES vilog_imu_testlib)
target_include_directories(test_marginalization PRIVATE ${PROJECT_SOURCE_DIR}/plugins/gnss
                           ${PROJECT_SOURCE_DIR}/tests/graph)
