#pragma once
// The conformance kit's public entry (DESIGN.md, "Conformance kit"): what `vilog check-plugin`
// runs, installed with the SDK so that an out-of-tree plugin's own tests run it too:
//
//   find_package(vilog)                      # gives vilog::sdk and vilog::conformance
//   target_link_libraries(my_plugin_test PRIVATE vilog::conformance)
//
//   const vilog::conformance::PluginCheck check =
//       vilog::conformance::checkPlugin("build/libmy_plugin.so", options);
//   if (!check.report.allPassed()) std::cerr << check.report.format();
//
// This header and report.h are the kit's whole public surface: they include nothing of the
// kernel (the kit runs plugins through its own copy of it).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "vilog/conformance/export.h"
#include "vilog/conformance/report.h"
#include "vilog/plugin.h"

namespace vilog::conformance {

/// What a library's ABI record says of its plugin (`file` as it was opened).
struct PluginIdentity {
  std::filesystem::path file;
  std::string name;
  PluginKind kind = PluginKind::kSensor;
  std::string version;
  std::string summary;
  std::string sdk_version;
};

/// How the kit runs on one library.
///   search_path        the folders, in order, among whose plugins the name must be unique;
///                      empty: the default search path of a run (VILOG_PLUGIN_PATH, then the
///                      build tree's or the install's plugin folder).
///   fixture_file       a source: a source fixture (source: + sensors:) instead of the built-in
///                      one; a sensor: its fixture, a run config (a short noise-free simulated
///                      stream with the in-tree IMU and this plugin, true time offsets 0, see
///                      docs/writing_plugins.md). Without one a sensor's fixture checks are
///                      skipped.
///   fixture_overrides  `KEY=VALUE` texts applied to a sensor's fixture as `vilog run --set`
///                      applies them (e.g. "source.duration_s=20").
///   seed               of the generated policy inputs.
///   load_cycles        load → create → destroy → unload cycles of the library check.
///   configure_must_check_values  also require configure() to refuse out-of-range values by
///                      itself (by default the declared schema doing so is enough).
struct CheckPluginOptions {
  std::vector<std::filesystem::path> search_path;
  std::optional<std::filesystem::path> fixture_file;
  std::vector<std::string> fixture_overrides;
  std::uint64_t seed = 1;
  int load_cycles = 3;
  bool configure_must_check_values = false;
};

/// The outcome of checking one library: whether it could be loaded at all (when not, the
/// report's library.load FAIL carries the loader's message), what its record says, the checks.
struct PluginCheck {
  bool loaded = false;
  std::optional<PluginIdentity> info;
  Report report;
};

/// Runs every applicable check on the plugin library `file`: the library checks (library.*),
/// the parameter checks (parameters.*, at config path "policy", "source" or
/// "sensors.conformance0" by kind), then by kind the policy checks (policy.*), the source checks
/// (source.*, on `fixture_file` or the built-in fixture) or the sensor checks (sensor.*, on
/// `fixture_file`). Throws vilog::ConfigError when the fixture file is bad or the kernel refuses
/// it as a run config; everything the plugin does is reported.
VILOG_CONFORMANCE_API PluginCheck checkPlugin(const std::filesystem::path& file,
                                              const CheckPluginOptions& options = {});

}  // namespace vilog::conformance
