#include "vilog/conformance/plugin_checker.h"

#include <memory>

#include "kit_paths.h"
#include "plugin_host/plugin_error.h"
#include "plugin_host/plugin_library.h"
#include "plugin_host/plugin_search_path.h"
#include "vilog/conformance/library_checks.h"
#include "vilog/conformance/parameter_checks.h"
#include "vilog/conformance/policy_checks.h"
#include "vilog/conformance/sensor_checks.h"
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

// The folders the name must be unique among: the caller's, or the default search path of a run
// (and the install's plugin folder beside the kit's shared library, when it runs from there).
std::vector<kernel::SearchDir> searchPathOf(const CheckPluginOptions& options) {
  std::vector<kernel::SearchDir> path;
  if (!options.search_path.empty()) {
    for (const fs::path& dir : options.search_path) {
      path.push_back(kernel::SearchDir{fs::absolute(dir).lexically_normal(),
                                       kernel::SearchOrigin::kCommandLine});
    }
    return path;
  }
  path = kernel::pluginSearchPath({}, fs::current_path(), kernel::SearchOrigin::kCommandLine);
  if (const std::optional<fs::path> installed = installedPluginDir()) {
    bool listed = false;
    for (const kernel::SearchDir& dir : path) {
      std::error_code ec;
      listed = listed || fs::equivalent(dir.dir, *installed, ec);
    }
    if (!listed) path.push_back(kernel::SearchDir{*installed, kernel::SearchOrigin::kInstall});
  }
  return path;
}

PluginIdentity identityOf(const kernel::PluginInfo& info) {
  return PluginIdentity{info.file, info.name, info.kind, info.version, info.summary, info.sdk_version};
}

}  // namespace

PluginCheck checkPlugin(const fs::path& file, const CheckPluginOptions& options) {
  PluginCheck result;
  std::optional<SourceFixture> user_fixture;
  if (options.fixture_file) user_fixture = loadSourceFixture(options.fixture_file->string());

  LibraryCheckOptions library_options;
  library_options.load_cycles = options.load_cycles;
  library_options.search_path = searchPathOf(options);
  const std::optional<kernel::PluginInfo> info = checkLibrary(file, library_options, result.report);
  if (!info) return result;
  result.info = identityOf(*info);

  std::unique_ptr<kernel::PluginLibrary> library;
  try {
    library = std::make_unique<kernel::PluginLibrary>(kernel::PluginLibrary::open(info->file));
  } catch (const std::exception& e) {
    result.report.fail("library.load", std::string("opening it again failed: ") + e.what());
    return result;
  }
  result.loaded = true;
  const kernel::PluginLibrary& lib = *library;
  const PluginKind kind = info->kind;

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
          user_fixture ? *user_fixture : defaultSourceFixture(info->name, example);
      if (user_fixture && !fixture.plugin.empty() && fixture.plugin != info->name) {
        result.report.fail("source.open", "the fixture is for source plugin '" + fixture.plugin +
                                              "', the library is '" + info->name + "'");
        break;
      }
      checkSource([&lib] { return typed<SourcePlugin>(lib); }, fixture, source_options, result.report);
      break;
    }
    case PluginKind::kSensor: {
      if (!options.fixture_file) {
        result.report.skip("sensor.fixture",
                           "no fixture (--fixture YAML: a short noise-free simulated run of this "
                           "plugin with the in-tree imu; see docs/writing_plugins.md)");
        break;
      }
      // The checked library stays loaded by `library`: the fixture's plugin host opens the same
      // file again (one more reference), so its unload check above is not affected.
      SensorCheckOptions sensor_options;
      sensor_options.fixture_file = *options.fixture_file;
      sensor_options.overrides = options.fixture_overrides;
      sensor_options.plugin_name = info->name;
      sensor_options.library_file = info->file;
      sensor_options.first_dirs = {fs::absolute(info->file).parent_path()};
      if (const std::optional<fs::path> installed = installedPluginDir()) {
        sensor_options.last_dirs = {*installed};
      }
      checkSensor(sensor_options, result.report);
      break;
    }
  }
  return result;
}

}  // namespace vilog::conformance
