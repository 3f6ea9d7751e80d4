#pragma once
#include <string>

#include <yaml-cpp/yaml.h>

#include "vilog/export.h"
#include "vilog/logger.h"
#include "vilog/parameters.h"

namespace vilog {

/// The kinds of plugin. The descriptor of a library says which one it holds; the loader refuses
/// a library of another kind than the config asked for.
enum class PluginKind : unsigned { kSensor = 1, kPolicy = 2, kSource = 3 };

/// "sensor", "policy", "source".
VILOG_API const char* toString(PluginKind kind);

/// What a plugin instance is told when it is configured.
///   instance     the name it has in the config ("imu0", "policy", "source").
///   config_path  the dotted key path of its node ("sensors.imu0"), for ConfigError.
///   config_dir   the folder of the top-level config file, for relative paths in parameters.
///   log          where it logs; valid for the instance's life.
struct PluginContext {
  std::string instance;
  std::string config_path;
  std::string config_dir;
  const Logger* log = nullptr;
};

/// The base of every plugin. A plugin declares its parameters once; the kernel validates the
/// config node against them (filling defaults) and hands the result to configure(), which may
/// check what a schema cannot (cross-field rules) and throws ConfigError with a key path.
class VILOG_API Plugin {
 public:
  virtual ~Plugin();

  /// The parameters of the plugin's config node (not counting the kernel's own keys: `plugin`,
  /// and `topic` for sensors).
  virtual ParamSchema parameters() const = 0;

  /// A YAML map of parameters that configures the plugin successfully, for the conformance kit
  /// and the docs. "{}" when every parameter has a default.
  virtual std::string exampleParameters() const { return "{}"; }

  /// Takes the validated parameters (defaults filled in). Throws ConfigError on a bad value.
  virtual void configure(const YAML::Node& params, const PluginContext& context) = 0;
};

}  // namespace vilog
