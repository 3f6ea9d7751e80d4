// `vilog plugins [--path DIR ...] [--params NAME]`: the plugin search path, every plugin found
// (name, kind, version, summary, file) and every file refused with the reason; with --params,
// the declared parameters of one plugin and its example parameters.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/command.h"
#include "plugin_host/plugin_call.h"
#include "plugin_host/plugin_host.h"
#include "plugin_host/plugin_search_path.h"
#include "vilog/parameters.h"

namespace vilog::app {
namespace {

using kernel::PluginHost;
using kernel::PluginInfo;

std::string padded(const std::string& text, std::size_t width) {
  return text.size() >= width ? text + " " : text + std::string(width - text.size(), ' ');
}

void printListing(const PluginHost& host, std::ostream& out) {
  out << "Search path (first plugin of a name wins):\n";
  for (const kernel::ScannedDir& dir : host.searchPath()) {
    out << "  " << dir.dir.dir.string() << "  (" << kernel::toString(dir.dir.origin)
        << (dir.exists ? "" : ", missing") << ")\n";
  }

  const std::vector<PluginInfo> plugins = host.plugins();
  std::size_t name_width = 4;
  std::size_t version_width = 7;
  for (const PluginInfo& info : plugins) {
    name_width = std::max(name_width, info.name.size());
    version_width = std::max(version_width, info.version.size());
  }
  out << "\nPlugins found (" << plugins.size() << "):\n";
  if (!plugins.empty()) {
    out << "  " << padded("NAME", name_width + 2) << padded("KIND", 8)
        << padded("VERSION", version_width + 2) << "SUMMARY / FILE\n";
  }
  for (const PluginInfo& info : plugins) {
    out << "  " << padded(info.name, name_width + 2) << padded(toString(info.kind), 8)
        << padded(info.version.empty() ? "?" : info.version, version_width + 2) << info.summary
        << '\n'
        << "  " << std::string(name_width + 2 + 8 + version_width + 2, ' ') << info.file.string()
        << '\n';
  }

  out << "\nFiles refused (" << host.refused().size() << "):\n";
  for (const kernel::RefusedFile& refused : host.refused()) {
    out << "  " << refused.file.string() << "\n      " << refused.reason << '\n';
  }
}

void printParameters(const PluginHost& host, const std::string& name, std::ostream& out) {
  const std::shared_ptr<Plugin> plugin = host.createPlugin(name, std::nullopt);
  const PluginInfo& info = *host.find(name);
  const std::string label = "'" + name + "' (" + info.file.string() + ")";
  const ParamSchema schema = kernel::callPlugin(label, "parameters()", [&] {
    return plugin->parameters();
  });
  const std::string example = kernel::callPlugin(label, "exampleParameters()", [&] {
    return plugin->exampleParameters();
  });
  out << info.name << "  " << toString(info.kind) << "  " << info.version << "  ("
      << info.file.string() << ")\n";
  if (!info.summary.empty()) out << info.summary << '\n';
  out << "\nParameters:\n";
  if (schema.empty()) {
    out << "  (none)\n";
  } else {
    out << formatParameters(schema);
  }
  out << "\nExample parameters:\n" << example << '\n';
}

}  // namespace

Command registerPluginsCommand(CLI::App& root) {
  CLI::App* sub = root.add_subcommand(
      "plugins", "list the plugins found (name, kind, version, file) and the files refused");
  struct Options {
    std::vector<std::string> paths;
    std::string params;
  };
  auto options = std::make_shared<Options>();
  sub->add_option("--path", options->paths,
                  "a folder to search first (repeatable; before VILOG_PLUGIN_PATH)");
  sub->add_option("--params", options->params,
                  "print the declared parameters and example parameters of plugin NAME")
      ->type_name("NAME");
  return {sub, [options]() -> int {
            const PluginHost host(kernel::pluginSearchPath(options->paths,
                                                           std::filesystem::current_path(),
                                                           kernel::SearchOrigin::kCommandLine));
            if (options->params.empty()) {
              printListing(host, std::cout);
              return kExitOk;
            }
            try {
              printParameters(host, options->params, std::cout);
            } catch (const kernel::PluginError& e) {
              std::cerr << "vilog: plugins --params " << options->params << ": " << e.what()
                        << '\n';
              return kExitBadInput;
            }
            return kExitOk;
          }};
}

}  // namespace vilog::app
