#pragma once
// Where the plugin host tests find their test plugins (tests/plugin_host/CMakeLists.txt).
#include <dlfcn.h>

#include <filesystem>
#include <string>

namespace vilog::kernel::test {

inline std::filesystem::path testPluginDir() { return VILOG_HOST_TEST_PLUGIN_DIR; }
inline std::filesystem::path testDupDir() { return VILOG_HOST_TEST_DUP_DIR; }

/// The file of test plugin `suffix` (target vilog_test_<suffix>) in `dir`.
inline std::filesystem::path testPlugin(const std::string& suffix,
                                        const std::filesystem::path& dir = testPluginDir()) {
  return dir / ("libvilog_test_" + suffix + ".so");
}

/// Whether the dynamic linker has `file` loaded: dlopen with RTLD_NOLOAD loads nothing and
/// returns a handle only for a library already in the process (the handle is released again).
inline bool isLoaded(const std::filesystem::path& file) {
  void* handle = dlopen(file.c_str(), RTLD_NOLOAD | RTLD_NOW);
  if (handle == nullptr) return false;
  dlclose(handle);
  return true;
}

}  // namespace vilog::kernel::test
