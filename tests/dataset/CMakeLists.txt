# The data-set folder format (SDK: vilog/dataset/) and the `folder` source plugin, whose class
# is linked in from the plugin's object library; the built plugin library is loaded once to
# check its registration.
vilog_add_test(test_dataset
  SOURCES
    dataset_test_util.cpp
    folder_roundtrip_test.cpp
    folder_errors_test.cpp
    folder_source_test.cpp
  LIBRARIES vilog_plugin_folder_objects ${CMAKE_DL_LIBS})
add_dependencies(test_dataset vilog_plugin_folder)
