#include "graph/factor_set.h"

#include <stdexcept>

namespace vilog::kernel {
namespace {

// A frame counts the factors a policy judges: not the IMU's, not priors, and only on a keyframe.
bool isJudged(const Factor& f) {
  return f.keyframe() != kNoKeyframe && f.modality() != modality::kImu &&
         f.modality() != modality::kPrior;
}

}  // namespace

FactorId FactorSet::add(std::shared_ptr<const Factor> factor, std::string owner,
                        ceres::internal::ResidualBlock* residual_block) {
  const FactorId id = next_id_++;
  if (isJudged(*factor)) ++frames_[{factor->keyframe(), owner}].active;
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
  const KeyframeId keyframe = entry.factor->keyframe();
  if (why == FactorExit::kCulled) culled_.emplace(keyframe, entry.factor);
  if (isJudged(*entry.factor)) {
    const auto frame = frames_.find({keyframe, entry.owner});
    if (frame != frames_.end()) {
      --frame->second.active;
      if (why == FactorExit::kCulled) ++frame->second.culled;
    }
  }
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
  frames_.erase(frames_.begin(), frames_.lower_bound({keyframe + 1, std::string()}));
}

FrameTally FactorSet::frame(const std::string& owner, KeyframeId keyframe) const {
  const auto it = frames_.find({keyframe, owner});
  return it == frames_.end() ? FrameTally{} : it->second;
}

}  // namespace vilog::kernel
