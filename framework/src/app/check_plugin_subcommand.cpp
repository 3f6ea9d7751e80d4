// `vilog check-plugin LIBRARY [--fixture YAML] [--set KEY=VALUE ...] [--path DIR ...] [--seed N]
// [--strict-configure]`:
// runs the conformance kit (conformance/, beside the kernel) on one plugin library and prints
// its report.
// Exit 0 when no check fails (skips allowed), 1 when one fails, 2 when the library cannot even
// be loaded (the host's message) or the fixture is bad (a sensor's fixture the kernel refuses as
// a run config included).
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/command.h"
#include "plugin_host/plugin_search_path.h"
#include "vilog/conformance/plugin_checker.h"
#include "vilog/plugin.h"

namespace vilog::app {

Command registerCheckPluginCommand(CLI::App& root) {
  CLI::App* sub = root.add_subcommand(
      "check-plugin", "run the conformance checks on one plugin library");
  struct Options {
    std::string library;
    std::string fixture;
    std::vector<std::string> paths;
    std::vector<std::string> sets;
    std::uint64_t seed = 1;
    bool strict_configure = false;
  };
  auto options = std::make_shared<Options>();
  sub->add_option("LIBRARY", options->library, "the plugin library (.so) to check")->required();
  sub->add_option("--fixture", options->fixture,
                  "a source: a YAML file with `source:` (parameters) and `sensors:` to open it "
                  "with; a sensor: its fixture, a run config of a short noise-free simulated "
                  "stream with the in-tree imu and this plugin (e.g. configs/conformance/gnss.yaml)")
      ->type_name("YAML");
  sub->add_option("--set", options->sets,
                  "KEY=VALUE applied to a sensor's fixture, as `vilog run --set` (repeatable)")
      ->type_name("KEY=VALUE");
  sub->add_option("--path", options->paths,
                  "a folder searched first for plugins of the same name (repeatable)");
  sub->add_option("--seed", options->seed, "seed of the generated policy inputs")
      ->capture_default_str();
  sub->add_flag("--strict-configure", options->strict_configure,
                "also require configure() to refuse out-of-range values by itself (by default "
                "it is enough that the declared schema does, as the SDK's contract says)");
  return {sub, [options]() -> int {
            conformance::CheckPluginOptions check;
            if (!options->fixture.empty()) check.fixture_file = options->fixture;
            check.fixture_overrides = options->sets;
            check.seed = options->seed;
            check.configure_must_check_values = options->strict_configure;
            if (!options->paths.empty()) {
              // --path folders first, then the default search path of a run.
              for (const kernel::SearchDir& dir : kernel::pluginSearchPath(
                       options->paths, std::filesystem::current_path(),
                       kernel::SearchOrigin::kCommandLine)) {
                check.search_path.push_back(dir.dir);
              }
            }
            const conformance::PluginCheck result =
                conformance::checkPlugin(std::filesystem::path(options->library), check);
            std::cout << "vilog check-plugin " << options->library << '\n';
            if (result.info) {
              std::cout << "plugin '" << result.info->name << "' (" << toString(result.info->kind)
                        << ", version " << result.info->version << ")\n";
            }
            std::cout << result.report.format();
            if (!result.loaded) {
              const conformance::CheckResult* load = result.report.find("library.load");
              std::cerr << "vilog: check-plugin: the library cannot be loaded: "
                        << (load != nullptr ? load->message : std::string("unknown reason")) << '\n';
              return kExitBadInput;
            }
            return result.report.allPassed() ? kExitOk : kExitInternal;
          }};
}

}  // namespace vilog::app
