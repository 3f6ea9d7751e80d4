// The one registration of this library: the descriptor record and the factory.
#include "folder_source.h"
#include "vilog/register_plugin.h"

VILOG_REGISTER_PLUGIN(vilog::sources::FolderSource, "folder", "1.0.0",
                      "replays a data-set folder written by `vilog sim --out`")
