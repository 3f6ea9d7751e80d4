#include "graph/factor_set.h"

#include <stdexcept>

namespace vilog::kernel {

FactorId FactorSet::add(std::shared_ptr<const Factor> factor, std::string owner,
                        ceres::internal::ResidualBlock* residual_block) {
  const FactorId id = next_id_++;
  active_.emplace(id, FactorEntry{id, std::move(factor), std::move(owner), residual_block});
  return id;
}

FactorEntry FactorSet::remove(FactorId id, FactorExit why) {
  const auto it = active_.find(id);
  if (it == active_.end()) {
    throw std::invalid_argument("factor set: factor " + std::to_string(id) + " is not active");
  }
  FactorEntry entry = std::move(it->second);
  active_.erase(it);
  if (why == FactorExit::kCulled) culled_.emplace(entry.factor->keyframe(), entry.factor);
  return entry;
}

const FactorEntry* FactorSet::find(FactorId id) const {
  const auto it = active_.find(id);
  return it == active_.end() ? nullptr : &it->second;
}

bool FactorSet::wasCulled(const Factor* factor) const {
  for (const auto& [keyframe, culled] : culled_) {
    if (culled.get() == factor) return true;
  }
  return false;
}

void FactorSet::forgetCulledUpTo(KeyframeId keyframe) {
  culled_.erase(culled_.begin(), culled_.upper_bound(keyframe));
}

}  // namespace vilog::kernel
