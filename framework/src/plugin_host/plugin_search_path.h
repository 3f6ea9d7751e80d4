#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace vilog::kernel {

/// Where a folder of the plugin search path comes from, for messages and `vilog plugins`.
enum class SearchOrigin { kConfig, kCommandLine, kEnvironment, kBuildTree, kInstall };

/// "plugin_paths", "--path", "VILOG_PLUGIN_PATH", "build tree", "install".
const char* toString(SearchOrigin origin);

/// One folder of the search path (absolute, lexically normal) and where it comes from.
struct SearchDir {
  std::filesystem::path dir;
  SearchOrigin origin = SearchOrigin::kConfig;
};

/// The plugin search path, in the order the host scans it (the first plugin of a name wins):
///   1. `extra_dirs` (the config's `plugin_paths`, or `vilog plugins --path`), relative ones
///      resolved against `base_dir` (the config file's folder, or the working directory),
///      labelled `extra_origin`;
///   2. the entries of `env_plugin_path` (the value of VILOG_PLUGIN_PATH, colon-separated,
///      empty entries skipped, relative ones resolved against the working directory); null
///      means the variable is unset;
///   3. the build tree's plugin folder (VILOG_BUILD_PLUGIN_DIR), when that folder exists;
///   4. the install's plugin folder (VILOG_INSTALL_PLUGIN_DIR).
/// A folder that appears twice (after normalisation, following symlinks) is kept at its first
/// place only. Folders that do not exist are kept (the host reports them as missing).
std::vector<SearchDir> pluginSearchPath(const std::vector<std::string>& extra_dirs,
                                        const std::filesystem::path& base_dir,
                                        SearchOrigin extra_origin, const char* env_plugin_path);

/// The same, with VILOG_PLUGIN_PATH read from the process environment.
std::vector<SearchDir> pluginSearchPath(const std::vector<std::string>& extra_dirs,
                                        const std::filesystem::path& base_dir,
                                        SearchOrigin extra_origin = SearchOrigin::kConfig);

}  // namespace vilog::kernel
