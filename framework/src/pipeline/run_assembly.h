#pragma once
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "config/config_document.h"
#include "config/run_config_schema.h"
#include "logging/plugin_logger.h"
#include "plugin_host/plugin_host.h"
#include "vilog/elastic_policy.h"
#include "vilog/sensor_plugin.h"
#include "vilog/source_plugin.h"

namespace vilog::kernel {

/// One configured sensor of a run.
struct SensorInstance {
  PluginNode node;
  std::shared_ptr<SensorPlugin> plugin;
};

/// What the assembly needs: everything (`vilog run`), or the source alone (`vilog sim`). Both
/// validate the whole config — the kernel's keys, the source's, the policy's and each sensor's
/// against its plugin's schema — but in the source-only scope a plugin that is not built (a
/// sensor the simulator can generate before its estimator plugin exists) is not an error: its
/// node goes unchecked with a warning, and its SensorInstance has no plugin.
enum class AssemblyScope { kSourceOnly, kEverything };

/// Everything a run is made of, validated and configured, before any data is read.
/// Members are declared in lifetime order: the plugin host first, so that it is destroyed last,
/// after every object its libraries made; the loggers before the plugins that log to them.
struct RunAssembly {
  std::unique_ptr<PluginHost> host;
  ConfigDocument document;
  /// The effective config: merged, overridden, every default filled in (kernel's and plugins').
  YAML::Node effective;
  std::vector<std::unique_ptr<PluginLogger>> loggers;
  std::shared_ptr<SourcePlugin> source;
  SourceContext source_context;
  std::shared_ptr<ElasticPolicy> policy;
  std::vector<SensorInstance> sensors;
  std::string output_dir;
};

/// Loads `config_path` with `set_overrides` (the texts after each --set) and `out_dir` (--out,
/// empty for none), validates the kernel's keys, loads the plugins the config names from the
/// search path (plugin_paths, VILOG_PLUGIN_PATH, the program's own folder), validates each
/// plugin's parameters against its declaration and configures it. Nothing reads data yet:
/// openSource() does that. Throws ConfigError located at the file and line (or --set) of the
/// key at fault — an unknown plugin included — so the program exits 2.
RunAssembly assembleRun(const std::string& config_path,
                        const std::vector<std::string>& set_overrides, const std::string& out_dir,
                        AssemblyScope scope);

/// Opens the source on the run's sensors. A ConfigError it throws is located in the config.
void openSource(RunAssembly& run);

}  // namespace vilog::kernel
