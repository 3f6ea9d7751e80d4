#pragma once
#include <string>
#include <vector>

#include "vilog/elastic_policy.h"
#include "vilog/parameters.h"
#include "vilog/plugin.h"

namespace vilog::policies {

/// The policy that culls nothing: every decision is empty (no factor removed, no modality
/// degraded). The baseline against which the culling policies are measured. No parameters.
class KeepAllPolicy final : public ElasticPolicy {
 public:
  /// No parameters: an empty schema (any key in its config node is an unknown key).
  ParamSchema parameters() const override;

  /// Nothing to read. Throws ConfigError naming `context.config_path` when `params` is neither
  /// null nor a map.
  void configure(const YAML::Node& params, const PluginContext& context) override;

  /// An empty decision, whatever the window holds.
  PolicyDecision decide(const std::vector<FactorResidual>& factors,
                        const PolicyWindow& window) override;
};

}  // namespace vilog::policies
