# Tests of the camera plugin's pieces (plugins/camera): the pinhole-radtan model, the
# reprojection factor (eq. 6–8) against synthetic geometry and the conformance kit's factor
# checks, the offsets' random walk, and the triangulation (with the wrong rays
# left out).
vilog_add_test(test_camera_factor
  SOURCES reprojection_factor_test.cpp camera_intrinsics_test.cpp triangulation_test.cpp
  LIBRARIES vilog_camera_factor vilog_conformance)
