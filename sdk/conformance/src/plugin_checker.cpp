#include "vilog/conformance/plugin_checker.h"

#include <memory>

#include "plugin_host/plugin_error.h"
#include "vilog/conformance/library_checks.h"
#include "vilog/conformance/parameter_checks.h"
#include "vilog/conformance/policy_checks.h"
#include "vilog/conformance/source_checks.h"
#include "vilog/conformance/source_fixture.h"
#include "vilog/elastic_policy.h"
#include "vilog/errors.h"
#include "vilog/source_plugin.h"

namespace vilog::conformance {
namespace fs = std::filesystem;

namespace {

std::string configPathFor(PluginKind kind) {
  switch (kind) {
    case PluginKind::kPolicy: return "policy";
    case PluginKind::kSource: return "source";
    case PluginKind::kSensor: return "sensors.conformance0";
  }
  return "plugin";
}

std::string instanceFor(PluginKind kind) {
  return kind == PluginKind::kSensor ? "conformance0" : configPathFor(kind);
}

template <class T>
std::shared_ptr<T> typed(const kernel::PluginLibrary& library) {
  std::shared_ptr<T> object = std::dynamic_pointer_cast<T>(library.createInstance());
  if (!object) {
    throw kernel::PluginError(library.info().file.string(),
                              "the object is not of the interface its record's kind says");
  }
  return object;
}

}  // namespace

PluginCheck checkPlugin(const fs::path& file, const CheckPluginOptions& options) {
  PluginCheck result;
  std::optional<SourceFixture> user_fixture;
  if (options.fixture_file) user_fixture = loadSourceFixture(*options.fixture_file);

  LibraryCheckOptions library_options;
  library_options.load_cycles = options.load_cycles;
  library_options.search_path =
      options.search_path.empty()
          ? kernel::pluginSearchPath({}, fs::current_path(), kernel::SearchOrigin::kCommandLine)
          : options.search_path;
  result.info = checkLibrary(file, library_options, result.report);
  if (!result.info) return result;

  std::unique_ptr<kernel::PluginLibrary> library;
  try {
    library = std::make_unique<kernel::PluginLibrary>(kernel::PluginLibrary::open(result.info->file));
  } catch (const std::exception& e) {
    result.report.fail("library.load", std::string("opening it again failed: ") + e.what());
    return result;
  }
  result.loaded = true;
  const kernel::PluginLibrary& lib = *library;
  const PluginKind kind = result.info->kind;

  ParameterCheckOptions parameter_options;
  parameter_options.config_path = configPathFor(kind);
  parameter_options.instance = instanceFor(kind);
  parameter_options.configure_must_check_values = options.configure_must_check_values;
  if (user_fixture) parameter_options.config_dir = user_fixture->config_dir;
  const YAML::Node validated_example =
      checkParameters([&lib] { return lib.createInstance(); }, parameter_options, result.report);

  switch (kind) {
    case PluginKind::kPolicy: {
      if (!validated_example.IsDefined() || validated_example.IsNull()) {
        result.report.skip("policy.decides", "the policy cannot be configured with its example parameters");
        break;
      }
      PolicyCheckOptions policy_options;
      policy_options.seed = options.seed;
      checkPolicy(
          [&lib, &validated_example, &parameter_options] {
            std::shared_ptr<ElasticPolicy> policy = typed<ElasticPolicy>(lib);
            policy->configure(validated_example, kitContext(parameter_options));
            return policy;
          },
          policy_options, result.report);
      break;
    }
    case PluginKind::kSource: {
      YAML::Node example;
      try {
        example = YAML::Load(lib.createInstance()->exampleParameters());
      } catch (const std::exception&) {
      }
      SourceCheckOptions source_options;
      source_options.fixture_given = user_fixture.has_value();
      SourceFixture fixture =
          user_fixture ? *user_fixture : defaultSourceFixture(result.info->name, example);
      if (user_fixture && !fixture.plugin.empty() && fixture.plugin != result.info->name) {
        result.report.fail("source.open", "the fixture is for source plugin '" + fixture.plugin +
                                              "', the library is '" + result.info->name + "'");
        break;
      }
      checkSource([&lib] { return typed<SourcePlugin>(lib); }, fixture, source_options, result.report);
      break;
    }
    case PluginKind::kSensor:
      result.report.skip("sensor.factors", "sensor factor checks need a fixture hook (next issue)");
      break;
  }
  return result;
}

}  // namespace vilog::conformance
