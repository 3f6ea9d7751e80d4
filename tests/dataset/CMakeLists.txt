# The data-set folder format (SDK: vilog/dataset/) and the `folder` source plugin, whose class
# is compiled into the test; the built plugin library is loaded once to check its registration.
vilog_add_test(test_dataset
  SOURCES
    dataset_test_util.cpp
    folder_roundtrip_test.cpp
    folder_errors_test.cpp
    folder_source_test.cpp
    ${PROJECT_SOURCE_DIR}/plugins/source_folder/folder_source.cpp
  LIBRARIES ${CMAKE_DL_LIBS})
target_include_directories(test_dataset PRIVATE ${PROJECT_SOURCE_DIR}/plugins/source_folder)
add_dependencies(test_dataset vilog_plugin_folder)
