#pragma once
#include <memory>
#include <string>
#include <vector>

#include "vilog/elastic_policy.h"

namespace vilog::kernel {

/// The name the config's `policy.plugin` gives the built-in chain.
inline constexpr const char* kChainPolicyName = "chain";

/// The `chain` policy (DESIGN.md, elastic policy), built into the kernel because a plugin sees
/// only the SDK and cannot load plugins: several policies run in order on one window, e.g.
///   policy: {plugin: chain, stages: [{plugin: schedule, ...}, {plugin: chi2, confidence: 0.99}]}
/// Stage k sees the factors no earlier stage removed, with their frames' tallies brought up to
/// date (a factor an earlier stage removed counts in frame_removed, as a factor culled in an
/// earlier window does: the > 50 % rule sees every removal). The verdict: a factor removed by any
/// stage is removed; the degraded pairs are the union. Removed ids come out sorted without
/// duplicates, degraded pairs sorted ((modality, keyframe, sensor)) without duplicates, so the
/// chain is as deterministic and order-independent as its stages.
///
/// The stages are created and configured by whoever builds the chain (the run assembly, through
/// the plugin host: `policy.stages[i]` is each stage's key path) and are shared with it; a stage's
/// exception leaves decide() (the graph manager then culls nothing in that window, logged).
class ChainPolicy final : public ElasticPolicy {
 public:
  struct Stage {
    std::string name;  // for messages: "policy.stages[0] (schedule)"
    std::shared_ptr<ElasticPolicy> policy;
  };

  /// Throws std::invalid_argument when there is no stage or a stage is null.
  explicit ChainPolicy(std::vector<Stage> stages);

  /// `stages` (required): the list of stage nodes, each with its own `plugin` and parameters
  /// (checked by the stages' own schemas when the chain is assembled).
  ParamSchema parameters() const override;
  std::string exampleParameters() const override;
  /// Nothing of its own to read: the stages were configured when they were loaded.
  void configure(const YAML::Node& params, const PluginContext& context) override;

  PolicyDecision decide(const std::vector<FactorResidual>& factors,
                        const PolicyWindow& window) override;

  const std::vector<Stage>& stages() const { return stages_; }

 private:
  std::vector<Stage> stages_;
};

}  // namespace vilog::kernel
