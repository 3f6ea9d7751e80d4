# tests/lidar: the PCL-free pieces (factor_tests.cmake); the front end's tests join here.
include(${CMAKE_CURRENT_SOURCE_DIR}/factor_tests.cmake)
