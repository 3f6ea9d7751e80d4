# The SDK as a third party sees it: install vilog into a scratch prefix, build sdk/template out of
# tree against it with find_package(vilog), and check that `vilog plugins` loads the result.
add_test(NAME sdk_template.builds_out_of_tree_and_loads
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/template_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/sdk/template
          ${CMAKE_CURRENT_BINARY_DIR}/scratch ${CMAKE_COMMAND})
set_tests_properties(sdk_template.builds_out_of_tree_and_loads PROPERTIES
  LABELS "integration" TIMEOUT 300)
