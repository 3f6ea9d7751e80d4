#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "vilog/conformance/report.h"
#include "vilog/parameters.h"
#include "vilog/plugin.h"

namespace vilog::conformance {

/// Makes a fresh, unconfigured instance of the plugin under test (the kit configures each
/// instance at most once).
using PluginFactory = std::function<std::shared_ptr<Plugin>()>;

/// One auto-generated bad input: the example parameters with one change, and the key path the
/// ConfigError must name.
///   kind          "missing", "unknown_key", "wrong_type", "out_of_range", "not_a_choice".
///   key_path      relative to the plugin's node ("intervals[0].modality"); the error's
///                 keyPath() must be `<config_path>.<key_path>` or a path below it
///                 ("…origin.lat_deg", "…lever_arm[0]").
///   description   one line: what was changed ("'confidence' = 1.000001, declared (0, 1]").
///   apply         makes the change on a deep copy of the parameters (creating maps on the way
///                 when the example lacks them).
///   value_check   the value is well-typed but not allowed (out of range, not a choice): it is
///                 also handed to configure() directly, bypassing validateParameters.
struct BadParameterCase {
  std::string kind;
  std::string key_path;
  std::string description;
  std::function<void(YAML::Node& root)> apply;
  bool value_check = false;
};

/// Every bad input the kit derives from `schema`, recursing into kMap children and the first
/// item of a kList / first entry of a kDict that `example` (the parsed example parameters) has:
/// a missing required key; an unknown extra key in every map; a wrong type for every parameter
/// (a string where a number is declared, a map where a scalar is, a scalar where a map or list
/// is, a real where an integer is, a vector of the wrong length); just outside each finite bound
/// (for an exclusive bound the bound itself); a string not among the choices.
std::vector<BadParameterCase> badParameterCases(const ParamSchema& schema, const YAML::Node& example);

/// What the parameter checks do.
///   config_path   the key path of the plugin's node in a run config ("policy", "source",
///                 "sensors.conformance0"): the prefix of every expected keyPath().
///   instance      the instance name in the PluginContext.
///   config_dir    the PluginContext's config_dir.
///   configure_must_check_values  also hand out-of-range and not-a-choice values to configure()
///                 directly (as validated parameters, without validateParameters) and require a
///                 ConfigError. Off by default: the SDK's contract lets configure() rely on
///                 the validated schema; `vilog check-plugin --strict-configure` turns it on.
struct ParameterCheckOptions {
  std::string config_path = "plugin";
  std::string instance = "plugin";
  std::string config_dir;
  bool configure_must_check_values = false;
};

/// The parameter checks:
///   parameters.declared      parameters() and exampleParameters() run; the example is YAML;
///   parameters.example       validateParameters(example) then configure() succeed;
///   parameters.missing, .unknown_key, .wrong_type, .out_of_range, .not_a_choice
///                            each case of that kind, run as the kernel runs a config
///                            (validateParameters, then configure()), throws a ConfigError
///                            naming its key (SKIP when the schema yields no case of the kind);
///   parameters.configure_checks_values  (when enabled) configure() alone refuses each
///                            value_check case with a ConfigError naming its key.
/// Returns the validated example parameters (null when they could not be validated).
YAML::Node checkParameters(const PluginFactory& factory, const ParameterCheckOptions& options,
                           Report& report);

/// The PluginContext the kit configures an instance with (a silent logger).
PluginContext kitContext(const ParameterCheckOptions& options);

}  // namespace vilog::conformance
