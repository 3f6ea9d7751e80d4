#include "graph/keyframe_set.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace vilog::kernel {

KeyframeInfo KeyframeSet::add(Timestamp stamp) {
  const auto it = std::lower_bound(
      keyframes_.begin(), keyframes_.end(), stamp,
      [](const KeyframeInfo& k, Timestamp t) { return k.stamp < t; });
  if (it != keyframes_.end() && it->stamp == stamp) {
    throw std::invalid_argument("keyframe set: a keyframe exists at " + formatSeconds(stamp));
  }
  const KeyframeInfo info{next_id_++, stamp};
  keyframes_.insert(it, info);
  return info;
}

std::optional<KeyframeInfo> KeyframeSet::popOldest() {
  if (keyframes_.empty()) return std::nullopt;
  const KeyframeInfo info = keyframes_.front();
  keyframes_.erase(keyframes_.begin());
  return info;
}

std::optional<KeyframeInfo> KeyframeSet::nearest(Timestamp t, Timestamp tolerance) const {
  std::optional<KeyframeInfo> best;
  Timestamp best_gap = 0;
  for (const KeyframeInfo& k : keyframes_) {
    const Timestamp gap = k.stamp > t ? k.stamp - t : t - k.stamp;
    if (gap <= tolerance && (!best || gap < best_gap)) {
      best = k;
      best_gap = gap;
    }
  }
  return best;
}

std::optional<KeyframeInfo> KeyframeSet::find(KeyframeId id) const {
  for (const KeyframeInfo& k : keyframes_) {
    if (k.id == id) return k;
  }
  return std::nullopt;
}

std::optional<KeyframeInfo> KeyframeSet::before(Timestamp stamp) const {
  std::optional<KeyframeInfo> out;
  for (const KeyframeInfo& k : keyframes_) {
    if (k.stamp < stamp) out = k;
  }
  return out;
}

}  // namespace vilog::kernel
