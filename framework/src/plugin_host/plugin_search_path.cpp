#include "plugin_host/plugin_search_path.h"

#include <cstdlib>
#include <system_error>

namespace vilog::kernel {
namespace fs = std::filesystem;

namespace {

fs::path resolve(const fs::path& dir, const fs::path& base_dir) {
  const fs::path absolute = dir.is_absolute() ? dir : fs::absolute(base_dir) / dir;
  fs::path normal = absolute.lexically_normal();
  // "a/b/" normalises to "a/b/" (an empty last element): drop it so that listings read well.
  if (!normal.has_filename() && normal.has_parent_path() && normal != normal.root_path()) {
    normal = normal.parent_path();
  }
  return normal;
}

// The identity of a folder for de-duplication: symlinks resolved where the folder exists.
fs::path identity(const fs::path& dir) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(dir, ec);
  return ec ? dir : canonical;
}

void append(std::vector<SearchDir>& path, std::vector<fs::path>& seen, fs::path dir,
            SearchOrigin origin) {
  const fs::path id = identity(dir);
  for (const fs::path& other : seen) {
    if (other == id) return;
  }
  seen.push_back(id);
  path.push_back(SearchDir{std::move(dir), origin});
}

}  // namespace

const char* toString(SearchOrigin origin) {
  switch (origin) {
    case SearchOrigin::kConfig: return "plugin_paths";
    case SearchOrigin::kCommandLine: return "--path";
    case SearchOrigin::kEnvironment: return "VILOG_PLUGIN_PATH";
    case SearchOrigin::kBuildTree: return "build tree";
    case SearchOrigin::kInstall: return "install";
  }
  return "unknown";
}

std::vector<SearchDir> pluginSearchPath(const std::vector<std::string>& extra_dirs,
                                        const fs::path& base_dir, SearchOrigin extra_origin,
                                        const char* env_plugin_path) {
  std::vector<SearchDir> path;
  std::vector<fs::path> seen;
  for (const std::string& dir : extra_dirs) {
    if (dir.empty()) continue;
    append(path, seen, resolve(dir, base_dir), extra_origin);
  }
  if (env_plugin_path != nullptr) {
    const std::string value(env_plugin_path);
    std::size_t begin = 0;
    while (begin <= value.size()) {
      std::size_t end = value.find(':', begin);
      if (end == std::string::npos) end = value.size();
      const std::string entry = value.substr(begin, end - begin);
      if (!entry.empty()) {
        append(path, seen, resolve(entry, fs::current_path()), SearchOrigin::kEnvironment);
      }
      begin = end + 1;
    }
  }
  // The program's own plugins: a program in the build tree (bin/ of the build) uses the build's
  // plugin folder; an installed one the folder beside it (<prefix>/lib/vilog/plugins, found
  // relative to the executable so that a relocated install works), then the configured prefix.
  std::error_code ec;
  const fs::path program_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  bool in_build_tree = false;
#if defined(VILOG_BUILD_PLUGIN_DIR) && defined(VILOG_BUILD_BIN_DIR)
  {
    std::error_code ec2;
    const fs::path build_dir(VILOG_BUILD_PLUGIN_DIR);
    in_build_tree = !ec && fs::equivalent(program_dir, fs::path(VILOG_BUILD_BIN_DIR), ec2);
    if (in_build_tree && fs::is_directory(build_dir, ec2)) {
      append(path, seen, resolve(build_dir, fs::current_path()), SearchOrigin::kBuildTree);
    }
  }
#endif
#if defined(VILOG_INSTALL_PLUGIN_DIR) && defined(VILOG_INSTALL_PLUGIN_DIR_FROM_BIN)
  if (!in_build_tree) {
    if (!ec && !program_dir.empty()) {
      append(path, seen, (program_dir / VILOG_INSTALL_PLUGIN_DIR_FROM_BIN).lexically_normal(),
             SearchOrigin::kInstall);
    }
    append(path, seen, resolve(fs::path(VILOG_INSTALL_PLUGIN_DIR), fs::current_path()),
           SearchOrigin::kInstall);
  }
#endif
  return path;
}

std::vector<SearchDir> pluginSearchPath(const std::vector<std::string>& extra_dirs,
                                        const fs::path& base_dir, SearchOrigin extra_origin) {
  return pluginSearchPath(extra_dirs, base_dir, extra_origin, std::getenv("VILOG_PLUGIN_PATH"));
}

}  // namespace vilog::kernel
