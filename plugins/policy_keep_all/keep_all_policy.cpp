#include "keep_all_policy.h"

#include "vilog/errors.h"

namespace vilog::policies {

ParamSchema KeepAllPolicy::parameters() const { return {}; }

void KeepAllPolicy::configure(const YAML::Node& params, const PluginContext& context) {
  if (params.IsDefined() && !params.IsNull() && !params.IsMap()) {
    throw ConfigError(context.config_path, "a map (keep_all has no parameters)");
  }
}

PolicyDecision KeepAllPolicy::decide(const std::vector<FactorResidual>& /*factors*/,
                                     const PolicyWindow& /*window*/) {
  return {};
}

}  // namespace vilog::policies
