# The `folder` source: reads back a data-set folder written by `vilog sim --out`
# (docs/dataset_format.md). The format's reader lives in the SDK (vilog/dataset/).
# The class is an object library, linked by the plugin and tests/dataset.
vilog_add_plugin_objects(vilog_plugin_folder_objects SOURCES folder_source.cpp)
target_include_directories(vilog_plugin_folder_objects PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vilog_add_plugin(vilog_plugin_folder SOURCES plugin.cpp OBJECTS vilog_plugin_folder_objects)
