#pragma once
#include <vector>

#include "vilog/elastic_policy.h"

namespace my_plugin {

/// An example culling policy: in every window, removes the `share` of the non-IMU, non-prior
/// factors with the largest D = ‖e‖² (at least one when share > 0), whatever their values.
/// Not a good policy — a small, complete one to copy: parameters declared once, validated by
/// the kernel, read in configure(), deterministic decide() that never touches I or P factors.
class MaxSharePolicy final : public vilog::ElasticPolicy {
 public:
  vilog::ParamSchema parameters() const override;
  std::string exampleParameters() const override { return "{share: 0.1}"; }
  void configure(const YAML::Node& params, const vilog::PluginContext& context) override;
  vilog::PolicyDecision decide(const std::vector<vilog::FactorResidual>& factors,
                               const vilog::PolicyWindow& window) override;

 private:
  double share_ = 0.05;
};

}  // namespace my_plugin
