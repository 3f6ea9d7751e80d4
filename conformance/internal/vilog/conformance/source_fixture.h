#pragma once
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vilog/source_plugin.h"

namespace vilog::conformance {

/// What a source is configured and opened with in the conformance checks: a small
/// run-config-like file
///
///   source: { plugin: sim, scenario: urban, duration_s: 5 }   # `plugin` optional
///   sensors:
///     imu0:  { plugin: imu, topic: /imu }
///     gnss0: { plugin: gnss, topic: /fix }
///
/// (loaded with the kernel's config loader, so `include:` and the duplicate-key checks apply;
/// other top-level keys of a full run config are ignored).
///   params      the source's parameters: `source:` without the kernel's key `plugin`.
///   plugin      `source.plugin` when given, else empty.
///   sensors     `sensors:` in file order (name, plugin, topic, the whole node).
///   config_dir  the folder of the fixture file, for the source's relative paths.
///   origin      "the fixture FILE" or "the built-in fixture", for messages.
struct SourceFixture {
  YAML::Node params;
  std::string plugin;
  std::vector<SensorRequest> sensors;
  std::string config_dir;
  std::string origin;
};

/// Loads a fixture file. Throws ConfigError with the file and line: a file that cannot be read
/// or parsed, no `source:` map, `source.plugin` not a string, `sensors:` missing or not a map, a
/// sensor without a `plugin` string, a `topic` that is not a string.
SourceFixture loadSourceFixture(const std::string& path);

/// The fixture used without --fixture: for the built-in `sim`, a 5 s urban scenario (seed 1);
/// for any other source its `example_parameters`; sensors imu0 (imu, /imu) and gnss0 (gnss, /fix).
SourceFixture defaultSourceFixture(const std::string& plugin_name, const YAML::Node& example_parameters);

}  // namespace vilog::conformance
