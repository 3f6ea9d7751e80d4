#pragma once
#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "config/config_document.h"
#include "vilog/parameters.h"

namespace vilog::kernel {

/// The kernel's schema of a run config's top level (DESIGN.md, "Config"):
///   plugin_paths  string list, default []
///   source        the source plugin's node: `plugin` (default "sim") + the plugin's parameters
///   estimator     window, lm_iterations, marginalize, threads, keyframe {...}
///   policy        the policy plugin's node: `plugin` (default "chi2") + its parameters
///   sensors       sensor name → `plugin` (required), `topic` (optional) + the plugin's parameters
///   output        dir (default "out/run")
/// A sensor may also say `stamp_shift_s` (seconds, |s| <= kMaxStampShiftS; see PluginNode).
/// `source`, `policy` and each sensor are kAny here: their kernel keys are checked by
/// validateRunConfig, the rest by the plugin's own schema (validatePluginParams).
ParamSchema runConfigSchema();

/// Validates the kernel's part of a loaded config and returns a new root with its defaults
/// filled in (including `source.plugin` and `policy.plugin`). Beyond the schema it checks that
/// `source`, `policy` and each sensor are maps whose `plugin` is a non-empty string (and a
/// sensor's `topic`, if given, a string), that `estimator.lm_iterations` holds integers, and that
/// `estimator.keyframe.min_interval_s` <= `max_interval_s`. Throws ConfigError located by
/// `document` (file:line, or the `--set` that wrote the key).
YAML::Node validateRunConfig(const ConfigDocument& document);

/// The largest |stamp_shift_s| a sensor may have, s (the run loop's reorder buffer holds
/// what a shift lets overtake).
inline constexpr double kMaxStampShiftS = 1.0;

/// A plugin's node split into the kernel's keys and the plugin's own parameters.
///   plugin    the plugin name (`plugin:`).
///   topic     a sensor's `topic:` ("" when absent: the source decides).
///   stamp_shift_s  a sensor's `stamp_shift_s:` (absent: none), an offset the kernel adds to
///             every stamp of the sensor between the source and the plugin (an injected time
///             offset: with t_true = t_stamp + dt, the plugin has dt_true − s to find).
///   params    every other key (deep copies, in the file's order), for the plugin's schema.
///   path      the node's dotted key path ("sensors.imu0", "source", "policy").
///   instance  the last segment of `path` ("imu0", "source", "policy"), PluginContext::instance.
struct PluginNode {
  std::string plugin;
  std::string topic;
  YAML::Node params;
  std::string path;
  std::string instance;
  std::optional<double> stamp_shift_s;
};

/// Splits `node` (a map) into a PluginNode. `topic` and `stamp_shift_s` are kernel keys only
/// when `is_sensor`; for a source or a policy they stay with the plugin's parameters. Throws
/// ConfigError (without a location) when the node is not a map or `plugin` is missing, empty or
/// not a string; use it on the root validateRunConfig returned, where the defaults of `plugin`
/// are filled in.
PluginNode splitPluginNode(const YAML::Node& node, const std::string& path, bool is_sensor);

/// The plugin nodes of a validated run config: its source, its policy, its sensors in the
/// config's order.
struct RunPluginNodes {
  PluginNode source;
  PluginNode policy;
  std::vector<PluginNode> sensors;
};

/// Splits every plugin node of a root returned by validateRunConfig.
RunPluginNodes splitRunConfig(const YAML::Node& validated_root);

/// Validates a plugin's parameters against the plugin's schema (validateParameters, defaults
/// filled) and returns them; a ConfigError comes back located by `document` (the file and line
/// of the key, or of the map lacking a required one).
YAML::Node validatePluginParams(const ConfigDocument& document, const PluginNode& node,
                                const ParamSchema& schema);

/// The node the effective config shows for a plugin: `plugin`, `topic` (when not empty),
/// `stamp_shift_s` (when given), then the validated parameters.
YAML::Node joinPluginNode(const PluginNode& node, const YAML::Node& validated_params);

}  // namespace vilog::kernel
