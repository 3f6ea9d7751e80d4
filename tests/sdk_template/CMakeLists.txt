# The SDK as a third party sees it: install vilog into a scratch prefix, build sdk/template out of
# tree against it with find_package(vilog), and check that `vilog plugins` loads the result and
# that its conformance test (the installed vilog::conformance) passes it, and the gnss plugin on
# its fixture.
add_test(NAME sdk_template.builds_out_of_tree_and_loads
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/template_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/sdk/template
          ${CMAKE_CURRENT_BINARY_DIR}/scratch ${CMAKE_COMMAND} ${PROJECT_SOURCE_DIR})
set_tests_properties(sdk_template.builds_out_of_tree_and_loads PROPERTIES
  LABELS "integration" TIMEOUT 300)
