// Placeholder until this subcommand's back end lands: says so and exits 3.
#include "app/command.h"

namespace vilog::app {

Command registerEvalCommand(CLI::App& root) {
  CLI::App* sub = root.add_subcommand("eval", "(not built yet)");
  sub->allow_extras();
  return {sub, []() -> int { throw NotBuiltError("'vilog eval' is not built yet"); }};
}

}  // namespace vilog::app
