#pragma once
#include <filesystem>
#include <optional>
#include <vector>

#include "plugin_host/plugin_library.h"
#include "plugin_host/plugin_search_path.h"
#include "vilog/conformance/report.h"

namespace vilog::conformance {

/// What the library checks do.
///   load_cycles  how many times load → create → destroy → unload is repeated.
///   search_path  the folders whose plugins the name must be unique among (the default search
///                path of a run: pluginSearchPath({}, working directory)).
struct LibraryCheckOptions {
  int load_cycles = 3;
  std::vector<kernel::SearchDir> search_path;
};

/// Whether the dynamic linker has `file` loaded in this process: dlopen(file, RTLD_NOLOAD |
/// RTLD_NOW) returns a handle only for a library already loaded (the handle is released).
bool isLibraryLoaded(const std::filesystem::path& file);

/// The checks of one plugin file, in this order:
///   library.load        the host accepts the file (PluginLibrary::open: loads, ABI record,
///                       factory); on failure the host's message is the check's message, the
///                       other checks are not run and nullopt is returned;
///   library.abi_record  the descriptor matches the kernel's (the host's descriptorProblem);
///   library.identity    name, kind and version are present (summary recommended);
///   library.unload      `load_cycles` times load → create → destroy → unload, and after each
///                       cycle dlopen(RTLD_NOLOAD) finds the file gone (a library that cannot
///                       be unloaded keeps STB_GNU_UNIQUE symbols, or leaks an object);
///   library.unique_name no other file of the search path provides a plugin of that name (the
///                       message names them).
/// Returns the record's contents when the file was accepted.
std::optional<kernel::PluginInfo> checkLibrary(const std::filesystem::path& file,
                                               const LibraryCheckOptions& options,
                                               Report& report);

}  // namespace vilog::conformance
