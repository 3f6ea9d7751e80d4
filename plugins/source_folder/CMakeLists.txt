# The `folder` source: reads back a data-set folder written by `vilog sim --out`
# (docs/dataset_format.md). The format's reader lives in the SDK (vilog/dataset/).
vilog_add_plugin(vilog_plugin_folder
  SOURCES folder_source.cpp plugin.cpp)
