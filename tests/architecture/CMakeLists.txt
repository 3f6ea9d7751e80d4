# The architecture, checked: the SDK includes no Ceres, PCL or OpenCV header; plugins include
# nothing of the kernel (framework/src); the kernel includes no plugin's header.
add_test(NAME architecture.include_boundaries
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/include_boundaries.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.include_boundaries PROPERTIES LABELS unit)
