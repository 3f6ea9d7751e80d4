#pragma once
#include <functional>

#include <CLI/CLI.hpp>

namespace vilog::app {

/// Exit codes of the `vilog` program (DESIGN.md): 0 success, 1 internal failure, 2 bad
/// configuration or input, 3 a capability that is not built yet.
enum ExitCode : int { kExitOk = 0, kExitInternal = 1, kExitBadInput = 2, kExitNotBuilt = 3 };

/// One subcommand: the CLI11 sub-app it parsed into and what to run when it was chosen.
/// `run` returns the exit code; it may throw vilog::ConfigError / vilog::InputError (exit 2),
/// NotBuiltError (exit 3) or anything else (exit 1): main() translates.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

/// Thrown by a subcommand whose back end comes in a later issue; main() prints it and exits 3.
struct NotBuiltError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Each subcommand lives in its own file and registers itself on the root app.
Command registerRunCommand(CLI::App& root);
Command registerSimCommand(CLI::App& root);
Command registerEvalCommand(CLI::App& root);
Command registerPluginsCommand(CLI::App& root);
Command registerCheckPluginCommand(CLI::App& root);

}  // namespace vilog::app
