# lidar: the PCL-free estimator pieces (factor.cmake); the front end joins here.
include(${CMAKE_CURRENT_SOURCE_DIR}/factor.cmake)
