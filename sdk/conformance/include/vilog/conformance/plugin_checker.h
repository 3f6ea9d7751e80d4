#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "plugin_host/plugin_library.h"
#include "plugin_host/plugin_search_path.h"
#include "vilog/conformance/report.h"

namespace vilog::conformance {

/// How `vilog check-plugin` (and the plugin tests) run the kit on one library.
///   search_path   where the name must be unique; empty = the default search path of a run
///                 (VILOG_PLUGIN_PATH, the build tree's plugins, the install's).
///   fixture_file  a source fixture (see SourceFixture); without it sources use the built-in one.
///   seed          of the generated policy inputs.
///   configure_must_check_values  see ParameterCheckOptions.
struct CheckPluginOptions {
  std::vector<kernel::SearchDir> search_path;
  std::optional<std::string> fixture_file;
  std::uint64_t seed = 1;
  int load_cycles = 3;
  bool configure_must_check_values = false;
};

/// The outcome of checking one library: whether the host could load it at all (when not, the
/// report's library.load FAIL carries the host's message), what its record says, the checks.
struct PluginCheck {
  bool loaded = false;
  std::optional<kernel::PluginInfo> info;
  Report report;
};

/// Runs every applicable check on the plugin library `file`: the library checks, the parameter
/// checks (config path "policy", "source" or "sensors.conformance0" by kind), then by kind the
/// policy checks, the source checks (fixture: `fixture_file` or the built-in one), or for a
/// sensor a SKIP of its factor checks (they need a fixture hook). Throws ConfigError when the
/// fixture file is bad (before the library is touched); everything the plugin does is reported.
PluginCheck checkPlugin(const std::filesystem::path& file, const CheckPluginOptions& options = {});

}  // namespace vilog::conformance
