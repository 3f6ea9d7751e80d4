// Placeholder until this subcommand's back end lands: says so and exits 3.
#include "app/command.h"

namespace vilog::app {

Command registerCheckPluginCommand(CLI::App& root) {
  CLI::App* sub = root.add_subcommand("check-plugin", "(not built yet)");
  sub->allow_extras();
  return {sub, []() -> int { throw NotBuiltError("'vilog check-plugin' is not built yet"); }};
}

}  // namespace vilog::app
