// The `vilog` program: subcommands run, sim, eval, plugins, check-plugin (DESIGN.md).
// Every error reaches the user as one message and an exit code: 2 for bad configuration or
// input, 3 for a capability not built yet, 1 for an internal failure.
#include <exception>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "app/command.h"
#include "plugin_host/plugin_error.h"
#include "vilog/errors.h"
#include "vilog/version.h"

int main(int argc, char** argv) {
  using namespace vilog::app;
  CLI::App root{"vilog: elastic multi-source fusion navigation (IMU, camera, LiDAR, GNSS)"};
  root.set_version_flag("--version", std::string("vilog ") + vilog::kSdkVersion);
  root.require_subcommand(1);
  bool verbose = false;
  bool quiet = false;
  root.add_flag("-v,--verbose", verbose, "log debug messages");
  root.add_flag("-q,--quiet", quiet, "log only warnings and errors");

  std::vector<Command> commands = {registerRunCommand(root), registerSimCommand(root),
                                   registerEvalCommand(root), registerPluginsCommand(root),
                                   registerCheckPluginCommand(root)};
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = root.exit(e);
    // CLI11 returns 0 for --help / --version; a wrong command line is a bad input.
    return code == 0 ? kExitOk : kExitBadInput;
  }

  spdlog::set_level(verbose ? spdlog::level::debug
                            : quiet ? spdlog::level::warn : spdlog::level::info);
  // Logs go to stderr; stdout carries only a command's results.
  spdlog::default_logger()->sinks().clear();
  spdlog::default_logger()->sinks().push_back(
      std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
  spdlog::set_pattern("[%l] %v");

  for (const Command& command : commands) {
    if (!command.app->parsed()) continue;
    try {
      return command.run();
    } catch (const vilog::ConfigError& e) {
      std::cerr << "vilog: configuration error: " << e.what() << '\n';
      return kExitBadInput;
    } catch (const vilog::InputError& e) {
      std::cerr << "vilog: input error: " << e.what() << '\n';
      return kExitBadInput;
    } catch (const vilog::kernel::PluginError& e) {
      std::cerr << "vilog: plugin error: " << e.what() << '\n';
      return kExitBadInput;
    } catch (const vilog::kernel::PluginCallError& e) {
      std::cerr << "vilog: plugin failure: " << e.what() << '\n';
      return kExitInternal;
    } catch (const NotBuiltError& e) {
      std::cerr << "vilog: not built yet: " << e.what() << '\n';
      return kExitNotBuilt;
    } catch (const std::exception& e) {
      std::cerr << "vilog: internal error: " << e.what() << '\n';
      return kExitInternal;
    }
  }
  return kExitInternal;
}
