#pragma once
#include <optional>
#include <vector>

#include "vilog/graph_access.h"
#include "vilog/ids.h"
#include "vilog/time.h"

namespace vilog::kernel {

/// The keyframes of the sliding window, kept in time order (a keyframe may be inserted between
/// two others). Ids are handed out 0, 1, 2, ... in creation order and never reused.
class KeyframeSet {
 public:
  /// Adds a keyframe at `stamp` (no other keyframe of the set may have that stamp) and returns it.
  KeyframeInfo add(Timestamp stamp);
  /// Removes the oldest keyframe and returns it; nothing when the set is empty.
  std::optional<KeyframeInfo> popOldest();

  /// The keyframe nearest to `t` within `tolerance` (ties: the older), or nothing.
  std::optional<KeyframeInfo> nearest(Timestamp t, Timestamp tolerance) const;
  /// The keyframe of that id, or nothing.
  std::optional<KeyframeInfo> find(KeyframeId id) const;
  /// The keyframe just before `stamp` in time (strictly), or nothing.
  std::optional<KeyframeInfo> before(Timestamp stamp) const;

  const std::vector<KeyframeInfo>& all() const { return keyframes_; }
  bool empty() const { return keyframes_.empty(); }
  std::size_t size() const { return keyframes_.size(); }
  const KeyframeInfo& oldest() const { return keyframes_.front(); }
  const KeyframeInfo& newest() const { return keyframes_.back(); }
  /// How many keyframes were ever created.
  KeyframeId created() const { return next_id_; }

 private:
  std::vector<KeyframeInfo> keyframes_;
  KeyframeId next_id_ = 0;
};

}  // namespace vilog::kernel
