// The plugin through vilog's conformance kit, as `vilog check-plugin` runs it: load and unload
// cycles, the ABI record, the parameters, and the checks of its kind (for this policy: it is
// deterministic, never removes IMU or prior factors, copes with empty and non-finite input).
//   my_policy_conformance build/libmy_policy.so               exit 0 when every check passes
//   my_policy_conformance build/libmy_sensor.so FIXTURE.yaml  a sensor, on its fixture (a short
//       noise-free simulated run with the in-tree imu; see vilog's docs/writing_plugins.md)
#include <filesystem>
#include <iostream>

#include "vilog/conformance/plugin_checker.h"

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::cerr << "usage: " << argv[0] << " PLUGIN_LIBRARY [FIXTURE]\n";
    return 2;
  }
  const std::filesystem::path library(argv[1]);
  vilog::conformance::CheckPluginOptions options;
  // The name must be unique among the plugins of this folder (the default: vilog's search path).
  options.search_path = {library.parent_path()};
  if (argc == 3) options.fixture_file = std::filesystem::path(argv[2]);
  const vilog::conformance::PluginCheck check = vilog::conformance::checkPlugin(library, options);
  std::cout << check.report.format();
  return check.loaded && check.report.allPassed() ? 0 : 1;
}
