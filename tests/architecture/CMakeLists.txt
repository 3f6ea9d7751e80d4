# The architecture, checked: the SDK includes no Ceres, PCL or OpenCV header, and no header of
# the SDK (public, source), of the conformance kit or of the kernel includes PCL or OpenCV;
# plugins include nothing of the kernel (framework/src); nothing under sdk/ includes the kernel
# (the SDK is the bottom floor; the kit, which runs plugins through the kernel, is beside it),
# nor does the kit's installed public header; the kernel and the kit include no plugin's header.
add_test(NAME architecture.include_boundaries
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/include_boundaries.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.include_boundaries PROPERTIES LABELS unit)

# The build, checked: every plugin source is compiled once, with the plugin settings; tests link
# the plugins' object libraries rather than compiling plugin sources again.
add_test(NAME architecture.plugin_sources_compiled_once
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plugin_sources_compiled_once.sh ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR})
set_tests_properties(architecture.plugin_sources_compiled_once PROPERTIES
  LABELS unit SKIP_RETURN_CODE 77)
