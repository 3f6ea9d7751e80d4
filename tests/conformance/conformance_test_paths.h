#pragma once
// Where the conformance tests find the plugins they check (tests/conformance/CMakeLists.txt).
#include <filesystem>
#include <string>

namespace vilog::conformance::test {

/// A real plugin of the build: <build>/plugins/libvilog_plugin_<name>.so.
inline std::filesystem::path realPlugin(const std::string& name) {
  return std::filesystem::path(VILOG_TEST_PLUGIN_DIR) / ("libvilog_plugin_" + name + ".so");
}

/// A test plugin of this folder: libvilog_conformance_<suffix>.so.
inline std::filesystem::path brokenPlugin(const std::string& suffix) {
  return std::filesystem::path(VILOG_CONFORMANCE_TEST_PLUGIN_DIR) /
         ("libvilog_conformance_" + suffix + ".so");
}

}  // namespace vilog::conformance::test
