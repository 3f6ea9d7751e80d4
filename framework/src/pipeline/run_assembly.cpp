#include "pipeline/run_assembly.h"

#include <filesystem>

#include <spdlog/spdlog.h>

#include "config/config_loader.h"
#include "config/key_path.h"
#include "config/set_override.h"
#include "plugin_host/plugin_call.h"
#include "plugin_host/plugin_search_path.h"
#include "policy/chain_policy.h"
#include "vilog/errors.h"

namespace vilog::kernel {
namespace {

std::vector<std::string> stringList(const YAML::Node& node) {
  std::vector<std::string> out;
  if (node && node.IsSequence()) {
    for (const YAML::Node& item : node) out.push_back(item.as<std::string>());
  }
  return out;
}

// Creates the plugin a node names, or says which key named an unknown or unloadable one.
template <class T>
std::shared_ptr<T> createNamed(const RunAssembly& run, const PluginNode& node) {
  try {
    return run.host->create<T>(node.plugin);
  } catch (const PluginError& e) {
    throw run.document.withLocation(ConfigError(node.path + ".plugin", e.what()));
  }
}

// Validates a plugin's own parameters, configures it, and returns the node the effective config
// shows for it.
YAML::Node configurePlugin(RunAssembly& run, Plugin& plugin, const PluginNode& node) {
  const ParamSchema schema = callPlugin(node.path, "parameters()", [&] {
    return plugin.parameters();
  });
  const YAML::Node params = validatePluginParams(run.document, node, schema);
  run.loggers.push_back(std::make_unique<PluginLogger>(node.instance));
  const PluginContext context{node.instance, node.path, run.document.configDir(),
                              run.loggers.back().get()};
  try {
    callPlugin(node.path, "configure()", [&] { plugin.configure(params, context); });
  } catch (const ConfigError& e) {
    throw run.document.withLocation(e);
  }
  return joinPluginNode(node, params);
}

// The same, with the validated node put into the effective config at parent[slot].
void configureNamed(RunAssembly& run, Plugin& plugin, const PluginNode& node,
                    YAML::Node effective_slot_parent, const std::string& slot) {
  effective_slot_parent[slot] = configurePlugin(run, plugin, node);
}

// `policy: {plugin: chain, stages: [...]}`: the kernel's ChainPolicy over stages loaded by the
// plugin host, each validated and configured under its own key path `policy.stages[i]`.
std::shared_ptr<ElasticPolicy> assembleChain(RunAssembly& run, const PluginNode& node) {
  const std::string stages_path = joinKeyPath(node.path, "stages");
  for (YAML::const_iterator it = node.params.begin(); it != node.params.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key != "stages") {
      throw run.document.withLocation(ConfigError(
          joinKeyPath(node.path, key), "unknown key (the chain policy takes only `stages`)"));
    }
  }
  const YAML::Node stages = node.params["stages"];
  if (!stages.IsDefined()) {
    throw run.document.withLocation(ConfigError(
        stages_path, "missing required key (a list of policies: [{plugin: ...}, ...])"));
  }
  if (!stages.IsSequence() || stages.size() == 0) {
    throw run.document.withLocation(
        ConfigError(stages_path, "expected a non-empty list of policies ({plugin: NAME, ...})"));
  }
  std::vector<ChainPolicy::Stage> built;
  YAML::Node effective_stages(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const std::string path = itemKeyPath(stages_path, i);
    PluginNode stage;
    try {
      stage = splitPluginNode(stages[i], path, false);
    } catch (const ConfigError& e) {
      throw run.document.withLocation(e);
    }
    if (stage.plugin == kChainPolicyName) {
      throw run.document.withLocation(ConfigError(
          joinKeyPath(path, "plugin"), "a chain cannot be a stage of a chain: list its stages"));
    }
    std::shared_ptr<ElasticPolicy> policy = createNamed<ElasticPolicy>(run, stage);
    effective_stages.push_back(configurePlugin(run, *policy, stage));
    built.push_back({path + " (" + stage.plugin + ")", std::move(policy)});
  }
  YAML::Node effective(YAML::NodeType::Map);
  effective["plugin"] = kChainPolicyName;
  effective["stages"] = effective_stages;
  run.effective["policy"] = effective;
  return std::make_shared<ChainPolicy>(std::move(built));
}

// For the source-only scope: whether the plugin a node names is built; when it is not, a
// warning says that its node goes unchecked (the source can still simulate the sensor).
bool isBuilt(const RunAssembly& run, const PluginNode& node) {
  if (run.host->find(node.plugin) != nullptr) return true;
  spdlog::warn("{}: no plugin '{}' is built, so this node is not validated (the data are written "
               "all the same)",
               node.path, node.plugin);
  return false;
}

}  // namespace

RunAssembly assembleRun(const std::string& config_path,
                        const std::vector<std::string>& set_overrides, const std::string& out_dir,
                        AssemblyScope scope) {
  RunAssembly run;
  run.document = loadConfig(config_path, set_overrides);
  if (!out_dir.empty()) {
    applySetOverride(SetOverride{{"output", "dir"}, YAML::Node(out_dir), "--out " + out_dir},
                     run.document);
  }
  run.effective = validateRunConfig(run.document);
  const RunPluginNodes nodes = splitRunConfig(run.effective);
  run.output_dir = run.effective["output"]["dir"].as<std::string>();

  run.host = std::make_unique<PluginHost>(pluginSearchPath(
      stringList(run.effective["plugin_paths"]), run.document.configDir(), SearchOrigin::kConfig));

  run.source = createNamed<SourcePlugin>(run, nodes.source);
  configureNamed(run, *run.source, nodes.source, run.effective, "source");

  // The whole config is checked in either scope; `vilog sim` (kSourceOnly) checks a plugin
  // node only when its plugin is built, and says so when it is not.
  const bool everything = scope == AssemblyScope::kEverything;
  if (nodes.policy.plugin == kChainPolicyName) {
    run.policy = assembleChain(run, nodes.policy);
  } else if (everything || isBuilt(run, nodes.policy)) {
    run.policy = createNamed<ElasticPolicy>(run, nodes.policy);
    configureNamed(run, *run.policy, nodes.policy, run.effective, "policy");
  }

  YAML::Node sensors_node = run.effective["sensors"];
  for (const PluginNode& node : nodes.sensors) {
    SensorInstance instance{node, nullptr};
    if (everything || isBuilt(run, node)) {
      instance.plugin = createNamed<SensorPlugin>(run, node);
      configureNamed(run, *instance.plugin, node, sensors_node, node.instance);
    }
    // The source sees the sensor's node as the estimator is told it (with the plugin's
    // defaults when the plugin is built); a source holds its own truth.
    // A stamp shift is the kernel's, applied after the source: the source does not see it.
    YAML::Node config = YAML::Clone(sensors_node[node.instance]);
    if (config.IsMap()) config.remove("stamp_shift_s");
    run.source_context.sensors.push_back(
        SensorRequest{node.instance, node.plugin, node.topic, config});
    run.sensors.push_back(std::move(instance));
  }
  if (scope == AssemblyScope::kEverything) {
    // IMU factors are the spine of every topology (they are never culled): exactly one sensor
    // must make them.
    int imu_sensors = 0;
    for (const SensorInstance& sensor : run.sensors) {
      if (callPlugin(sensor.node.path, "modality()", [&] { return sensor.plugin->modality(); }) ==
          modality::kImu) {
        ++imu_sensors;
      }
    }
    if (imu_sensors != 1) {
      throw run.document.withLocation(ConfigError(
          "sensors", "exactly one IMU sensor (a plugin of modality I, e.g. `plugin: imu`), found " +
                         std::to_string(imu_sensors)));
    }
  }
  run.source_context.config_dir = run.document.configDir();
  run.source_context.log = run.loggers.front().get();  // the source's, made first
  return run;
}

void openSource(RunAssembly& run) {
  try {
    callPlugin("source", "open()", [&] { run.source->open(run.source_context); });
  } catch (const ConfigError& e) {
    throw run.document.withLocation(e);
  }
}

}  // namespace vilog::kernel
