#include "max_share_policy.h"

#include <algorithm>
#include <cmath>

#include "vilog/ids.h"

namespace my_plugin {

vilog::ParamSchema MaxSharePolicy::parameters() const {
  return {vilog::ParamSpec::real("share", "share of the culled modalities' factors to remove")
              .withDefault("0.05")
              .range(0.0, 1.0)};
}

void MaxSharePolicy::configure(const YAML::Node& params, const vilog::PluginContext&) {
  share_ = params["share"].as<double>();
}

vilog::PolicyDecision MaxSharePolicy::decide(const std::vector<vilog::FactorResidual>& factors,
                                             const vilog::PolicyWindow&) {
  std::vector<vilog::FactorResidual> candidates;
  for (const auto& f : factors) {
    if (f.modality != vilog::modality::kImu && f.modality != vilog::modality::kPrior) {
      candidates.push_back(f);
    }
  }
  // Largest D first; ties by id so that the result does not depend on the input order.
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    return a.d2 != b.d2 ? a.d2 > b.d2 : a.id < b.id;
  });
  std::size_t count = static_cast<std::size_t>(std::ceil(share_ * candidates.size()));
  vilog::PolicyDecision decision;
  for (std::size_t i = 0; i < count && i < candidates.size(); ++i) {
    decision.remove.push_back(candidates[i].id);
  }
  std::sort(decision.remove.begin(), decision.remove.end());
  return decision;
}

}  // namespace my_plugin
