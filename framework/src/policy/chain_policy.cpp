#include "policy/chain_policy.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "plugin_host/plugin_call.h"
#include "vilog/parameters.h"

namespace vilog::kernel {

ChainPolicy::ChainPolicy(std::vector<Stage> stages) : stages_(std::move(stages)) {
  if (stages_.empty()) throw std::invalid_argument("chain policy: no stage");
  for (const Stage& stage : stages_) {
    if (!stage.policy) throw std::invalid_argument("chain policy: stage '" + stage.name + "' is null");
  }
}

ParamSchema ChainPolicy::parameters() const {
  return {ParamSpec::any("stages",
                         "the policies to run in order, each a map with its own `plugin` and "
                         "parameters; a factor removed by any stage is removed, degraded pairs "
                         "are the union")
              .required()};
}

std::string ChainPolicy::exampleParameters() const {
  return "{stages: [{plugin: keep_all}, {plugin: chi2, confidence: 0.99}]}";
}

void ChainPolicy::configure(const YAML::Node& /*params*/, const PluginContext& /*context*/) {}

PolicyDecision ChainPolicy::decide(const std::vector<FactorResidual>& factors,
                                   const PolicyWindow& window) {
  using FrameKey = std::tuple<Modality, KeyframeId, std::string>;
  std::vector<FactorResidual> remaining = factors;
  std::set<FactorId> removed;
  std::set<DegradedPair> degraded;
  for (const Stage& stage : stages_) {
    const PolicyDecision d =
        callPlugin(stage.name, "decide()", [&] { return stage.policy->decide(remaining, window); });
    degraded.insert(d.degraded.begin(), d.degraded.end());
    const std::set<FactorId> now(d.remove.begin(), d.remove.end());
    if (now.empty()) continue;
    // What this stage removed leaves the next stage's input and counts in its frame's tally.
    std::map<FrameKey, int> removed_from;
    std::vector<FactorResidual> kept;
    kept.reserve(remaining.size());
    for (const FactorResidual& f : remaining) {
      if (now.count(f.id)) {
        removed.insert(f.id);
        ++removed_from[{f.modality, f.keyframe, f.sensor}];
      } else {
        kept.push_back(f);
      }
    }
    for (FactorResidual& f : kept) {
      const auto it = removed_from.find({f.modality, f.keyframe, f.sensor});
      if (it != removed_from.end()) f.frame_removed += it->second;
    }
    // An id the stage named that is not in its input goes on to the kernel, which ignores it
    // (logged) as it would from a single policy.
    for (FactorId id : now) removed.insert(id);
    remaining = std::move(kept);
  }
  PolicyDecision out;
  out.remove.assign(removed.begin(), removed.end());
  out.degraded.assign(degraded.begin(), degraded.end());
  return out;
}

}  // namespace vilog::kernel
